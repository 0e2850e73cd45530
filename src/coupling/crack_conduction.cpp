#include "coupling/crack_conduction.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace thermodem::coupling {

namespace {

std::uint64_t pair_key(int a, int b) {
    const auto lo = static_cast<std::uint32_t>(std::min(a, b));
    const auto hi = static_cast<std::uint32_t>(std::max(a, b));
    return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

/// A body-frame vector of grain g in the world frame, from its angle now (not
/// Grains::rotation, which the step computed before it integrated the angle: a resumed run,
/// whose rotations are recomputed from the angles, would see other values).
Vec2 to_world(const dem::Grains& grains, int g, const Vec2& v) {
    return rotate(v, std::cos(grains.orientation[g]), std::sin(grains.orientation[g]));
}

/// World position of an anchor (body frame of grain g).
Vec2 anchor_point(const dem::Grains& grains, int g, const Vec2& anchor) {
    return grains.position[g] + to_world(grains, g, anchor);
}

/// The bond's normal from a to b: the mean of the two rotated face normals (as the bond
/// kernel's, dem::bond_normal, with the current angles).
Vec2 normal_of(const dem::Grains& grains, const dem::Bonds& bonds, int k) {
    return (to_world(grains, bonds.grain_a[k], bonds.normal_a[k]) -
            to_world(grains, bonds.grain_b[k], bonds.normal_b[k]))
        .normalized();
}

} // namespace

CrackFaces::CrackFaces(const dem::Bonds& bonds, const std::vector<int>& owner,
                       const Lattice2D& lattice) {
    std::unordered_map<std::uint64_t, int> bond_of_pair;
    for (int k = 0; k < bonds.size(); ++k)
        bond_of_pair.try_emplace(pair_key(bonds.grain_a[k], bonds.grain_b[k]), k);
    std::vector<int> bond_of_face;
    const auto& n = lattice.cells();
    for (int c = 0; c < lattice.cell_count(); ++c) {
        if (owner[c] < 0 || lattice.is_void(c)) continue;
        const int i = c % n[0], j = c / n[0];
        for (int q : {1, 3}) { // +x, +y: each face once
            const int ni = i + lbm::D2Q5::c[q][0], nj = j + lbm::D2Q5::c[q][1];
            if (ni >= n[0] || nj >= n[1]) continue;
            const int other = lattice.cell(ni, nj);
            if (owner[other] < 0 || owner[other] == owner[c] || lattice.is_void(other)) continue;
            const auto it = bond_of_pair.find(pair_key(owner[c], owner[other]));
            if (it == bond_of_pair.end()) continue;
            const auto a = lattice.centre(c), b = lattice.centre(other);
            face_.push_back({c, q, Vec2(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))});
            bond_of_face.push_back(it->second);
        }
    }
    faces_.build(bonds.size(), [&](auto put) {
        for (std::size_t f = 0; f < face_.size(); ++f)
            put(bond_of_face[f], static_cast<int>(f));
    });
}

BondOpening bond_opening(const dem::Grains& grains, const dem::Bonds& bonds, int k) {
    const int ga = bonds.grain_a[k], gb = bonds.grain_b[k];
    BondOpening o;
    o.normal = normal_of(grains, bonds, k);
    const double rest_gap = grains.radius[ga] + grains.radius[gb];
    for (int q = 0; q < 2; ++q) {
        const Vec2 pa = anchor_point(grains, ga, bonds.anchor_a[k][q]);
        const Vec2 pb = anchor_point(grains, gb, bonds.anchor_b[k][q]);
        o.aperture[q] = (pb - pa).dot(o.normal) - rest_gap;
        o.point[q] = 0.5 * (pa + pb);
    }
    return o;
}

std::vector<lbm::InterfaceLink> CrackFaces::interfaces(const dem::Grains& grains,
                                                       const dem::Bonds& bonds,
                                                       const CrackConductance& law) const {
    // The Gauss points lie at ±L/(2√3) from the face's middle: along the segment from the
    // first (s = 0) to the second (s = 1) the face's ends are at s = ½ ∓ √3/2.
    const double half_face = 0.5 * std::sqrt(3.0);
    std::vector<lbm::InterfaceLink> links;
    for (int k = 0; k < bonds.size(); ++k) {
        if (!bonds.broken[k] || faces_of(k) == 0) continue;
        const BondOpening o = bond_opening(grains, bonds, k);
        const Vec2 along = o.point[1] - o.point[0];
        const double length2 = along.squaredNorm();
        for (int f = faces_.begin[k]; f < faces_.begin[k + 1]; ++f) {
            const Face& face = face_[faces_.index[f]];
            const double s = length2 > 0.0
                                 ? std::clamp((face.point - o.point[0]).dot(along) / length2,
                                              0.5 - half_face, 0.5 + half_face)
                                 : 0.5;
            const double h = law.conductance(o.aperture[0] + s * (o.aperture[1] - o.aperture[0]));
            if (std::isinf(h)) continue;
            const double cosine = std::abs(face.q == 1 ? o.normal.x() : o.normal.y());
            links.push_back({face.cell, face.q, h * cosine});
        }
    }
    return links;
}

} // namespace thermodem::coupling
