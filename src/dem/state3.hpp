// The state of a 3D world as flat arrays: grains (sphero-polyhedra), bonds at shared faces and
// the feature-pair contacts of one step (with their tangential springs, the contact history).
// The same split as in 2D (dem/grains.hpp, bonds.hpp, contacts.hpp): hot state apart from
// per-grain constants, the cores of all grains in CSR arrays.
#pragma once

#include "dem/face_bond3.hpp"
#include "dem/polyhedron_contact.hpp"
#include "dem/rigid_bodies.hpp"
#include "dem/space.hpp"
#include "dem/wrench.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <tuple>
#include <vector>

namespace thermodem::dem {

/// The 3D grains: the rigid-body state (dem/rigid_bodies.hpp; orientation the unit quaternion
/// of the principal frame, mass m = ρ V, inertia the principal moments) and the
/// sphero-polyhedron cores.
struct Grains3 : RigidBodies<Space3> {
    std::vector<Mat3> rotation; ///< R(q) of this step (World3::update_geometry)
    /// max distance of a core vertex from x plus r (m): the grain lies inside this sphere
    /// whatever its orientation, so the broad phase follows the mass centres only. The
    /// travels (RigidBodies::travel) are reset at each build of the broad phase.
    std::vector<double> bound_radius;

    // --- cores of all grains, flat: per grain CSR offsets, local indices inside ------------
    std::vector<int> vertex_begin{0};
    std::vector<Vec3> local_vertex;        ///< body frame (m)
    std::vector<Vec3> world_vertex;        ///< updated each step
    std::vector<int> face_begin{0};        ///< per grain, into face_vertex_begin / normals
    std::vector<int> face_vertex_begin{0}; ///< per face (global), into face_vertex
    std::vector<int> face_vertex;          ///< vertex indices local to the grain
    std::vector<Vec3> local_face_normal;
    std::vector<Vec3> world_face_normal;
    std::vector<int> edge_begin{0};
    std::vector<std::array<int, 2>> edge; ///< vertex indices local to the grain
    /// Per edge (a, b): the faces (local) whose loops run a → b and b → a (CoreView3).
    std::vector<std::array<int, 2>> edge_face;
    /// Per vertex: its three neighbours (local), or −1s (CoreView3::vertex_neighbours).
    std::vector<std::array<int, 3>> vertex_neighbours;

    /// Grain g's core in the world frame, as the contact search reads it.
    CoreView3 core(int g) const {
        const int f0 = face_begin[g];
        return {world_vertex.data() + vertex_begin[g],
                vertex_begin[g + 1] - vertex_begin[g],
                face_vertex_begin.data() + f0,
                face_vertex.data(),
                world_face_normal.data() + f0,
                face_begin[g + 1] - f0,
                edge.data() + edge_begin[g],
                edge_begin[g + 1] - edge_begin[g],
                radius[g],
                edge_face.data() + edge_begin[g],
                vertex_neighbours.data() + vertex_begin[g]};
    }
};

/// n groups of four zero vectors (the per-bond arrays' start).
inline std::vector<std::array<Vec3, 4>> zero_quads(std::size_t n) {
    std::array<Vec3, 4> zero;
    zero.fill(Vec3::Zero());
    return std::vector<std::array<Vec3, 4>>(n, zero);
}

/// The contact of the grain pair of each intact bond across its bonded face, sampled at the
/// bond's four quadrature points (kernels3.hpp, bonded_pair_forces): one entry per
/// bond, updated in place each step (the contact history of those points without a list).
struct BondedFaceContacts3 {
    /// The candidate pair (ContactCandidates3) of the bond's grains whose contact this is, or
    /// −1: set after every rebuild of the broad phase (all −1 when
    /// World3Config::bonded_face_contact is off, or when the pair is no candidate).
    std::vector<int> candidate;
    /// Bit q set: quadrature point q touched in the last step (a feature pair of kind
    /// FeaturePair::bonded_face, features q and q).
    std::vector<std::uint8_t> touching;
    std::vector<std::array<Vec3, 4>> spring; ///< tangential spring ξ (m) where touching
    std::vector<std::array<Vec3, 4>> point;  ///< contact point (m) where touching
    std::vector<std::array<Vec3, 4>> force;  ///< weighted force on the candidate's grain_a (N)

    void resize(std::size_t bonds) {
        candidate.assign(bonds, -1);
        touching.assign(bonds, 0);
        spring = point = force = zero_quads(bonds);
    }
};

struct Bonds3 {
    std::vector<int> grain_a, grain_b;
    std::vector<std::array<Vec3, 4>> anchor_a; ///< quadrature points on a's core, a's body frame
    std::vector<std::array<Vec3, 4>> anchor_b;
    std::vector<Vec3> normal_a; ///< face normal toward b, a's body frame
    std::vector<Vec3> normal_b; ///< face normal toward a, b's body frame
    std::vector<double> area;   ///< A (m²)
    /// The shared face's polygon (CSR per bond), in a's body frame: where a crack is drawn.
    std::vector<int> face_begin{0};
    std::vector<Vec3> face_point;
    std::vector<double> inverse_length0; ///< 1/L0, L0 = r_a0 + r_b0 (1/m)
    std::vector<int> pair_params;
    std::vector<std::uint8_t> broken;

    // per-step results
    /// Each intact bond in the world frame this step (its anchors, normal, rest gap: written
    /// by the bond kernel, which runs first, and read by the bonded-face contact of its
    /// grains, kernels3.hpp). Not saved: valid for the intact bonds from the bond kernel to the
    /// end of the step (a restored world's holds stale values until its next step).
    std::vector<FaceBondState3> world;
    std::vector<std::array<Vec3, 4>> point;
    std::vector<std::array<Vec3, 4>> force; ///< on b (N)
    std::vector<double> criterion;
    std::vector<std::uint8_t> tensile; ///< of a bond that broke this step: opening made at
                                       ///< least half the criterion at its failing point
    std::vector<Wrench3> wrench;       ///< [2b] on a, [2b+1] on b
    /// The contact across each bonded face (its wrenches go to its candidate's slots).
    BondedFaceContacts3 contact;

    int size() const { return static_cast<int>(grain_a.size()); }
};

/// The candidate grain pairs of the broad phase (a < b, sorted), stable between its rebuilds,
/// each with its candidate features and the wrenches its contact applies this step (zero
/// when the pair is apart).
struct ContactCandidates3 {
    std::vector<int> grain_a, grain_b;
    std::vector<int> pair_params;      ///< material pair a·n + b
    std::vector<CandidateRange> range; ///< its part of `features`
    /// The bond between its grains (broken or not), or −1: a pair whose bond is intact touches
    /// at the bond's quadrature points (kernels3.hpp, bonded_pair_forces, which writes
    /// its wrenches). Set by World3 after every rebuild (all −1 when
    /// World3Config::bonded_face_contact is off).
    std::vector<int> bond;
    FeatureCandidates3 features;
    std::vector<Wrench3> wrench; ///< [2c] on grain_a, [2c+1] on grain_b

    int size() const { return static_cast<int>(grain_a.size()); }
};

/// The touching feature pairs of one step, each with its tangential spring: the contact
/// history, found again next step by its key. The list is sorted by key (grain pairs in
/// candidate order, their features sorted within), so the kernels find the springs by a
/// forward walk (kernels3.hpp, SpringCursor). The searched pairs' list holds no pair with an
/// intact bond (those touch at its points: BondedFaceContacts3); World3::contacts() merges the
/// two in key order. Platen contacts use the same list type with grain_b the platen and
/// feature_a the vertex.
struct FeatureContacts3 {
    struct Key {
        int grain_a, grain_b;
        FeaturePair kind;
        int feature_a, feature_b;
        auto tie() const { return std::tie(grain_a, grain_b, kind, feature_a, feature_b); }
        bool operator<(const Key& o) const { return tie() < o.tie(); }
        bool operator==(const Key& o) const { return tie() == o.tie(); }
    };
    std::vector<Key> key;
    std::vector<Vec3> spring; ///< tangential spring ξ (m)
    std::vector<Vec3> point;  ///< contact point (m)
    std::vector<Vec3> force;  ///< weighted force on grain_a (N)

    int size() const { return static_cast<int>(key.size()); }
    void clear() {
        key.clear();
        spring.clear();
        point.clear();
        force.clear();
    }
    void resize(int n) {
        key.resize(n);
        spring.resize(n);
        point.resize(n);
        force.resize(n);
    }
    /// Copies `o` over the entries from `at` on (which must exist).
    void copy_in(const FeatureContacts3& o, int at) {
        std::copy(o.key.begin(), o.key.end(), key.begin() + at);
        std::copy(o.spring.begin(), o.spring.end(), spring.begin() + at);
        std::copy(o.point.begin(), o.point.end(), point.begin() + at);
        std::copy(o.force.begin(), o.force.end(), force.begin() + at);
    }
};

} // namespace thermodem::dem
