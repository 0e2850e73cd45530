// The 3D DEM world: bonded sphero-polyhedra, their candidate contacts and platens, on the engine
// of both dimensions (dem/engine.hpp: Engine::step, the same stages as in 2D; World3 gives its 3D
// stages). The laws are those of the 2D world (dem/laws/, through the same table), the motion
// that of dem/rigid_motion.hpp. Its state saves and restores through StateSink/StateSource
// (io/checkpoint.hpp: HDF5 files).
#pragma once

#include "common/state_io.hpp"
#include "dem/broad_phase3.hpp"
#include "dem/engine.hpp"
#include "dem/guard3.hpp"
#include "dem/index_csr.hpp"
#include "dem/kernels3.hpp"
#include "dem/laws/law_table.hpp"
#include "dem/material.hpp"
#include "dem/platen3.hpp"
#include "dem/state3.hpp"
#include "dem/world.hpp"
#include "specimen/specimen_builder3d.hpp"

#include <string>
#include <vector>

namespace thermodem::dem {

struct World3Config : EngineConfig {
    /// Two grains whose bond is intact touch across their bonded face only, at the bond's four
    /// quadrature points (dem/kernels3.hpp, bonded_pair_forces); false: they are searched for
    /// touching feature pairs as every other pair is (as after the bond breaks).
    bool bonded_face_contact = true;
};

/// Record left by a broken 3D bond.
struct Crack3 {
    long step;
    double time;               ///< (s) the DEM clock
    Vec3 position;             ///< centroid of the bond's four points at breakage (m)
    Vec3 normal;               ///< bond normal at breakage, from grain_a to grain_b
    double area;               ///< of the bonded face (m²)
    std::vector<Vec3> polygon; ///< the bonded face at breakage, moving with grain a (m)
    CrackMode mode; ///< tensile when opening made at least half the criterion where it failed
    int grain_a, grain_b;
    int bond;
};

class World3;

/// The 3D world's types on the engine (dem/engine.hpp).
struct WorldTypes3 {
    using Space = Space3;
    using Grains = Grains3;
    using Bonds = Bonds3;
    using Platen = Platen3;
    using Crack = Crack3;
    using Config = World3Config;
    using Guard = Guard3;
};

class World3 : public Engine<World3, WorldTypes3> {
  public:
    /// Grains and bonds from a specimen; `grain_material[i]` indexes `materials`.
    World3(const specimen::Specimen3& spec, const std::vector<int>& grain_material,
           std::vector<Material> materials, const World3Config& config);

    // --- set-up (and Engine's: prescribe, set_time_step, set_platen_velocity) ----------------
    /// Adds a platen; the contact law makes its Params from its surface and the material.
    int add_platen(Platen3 platen, int material = 0);
    /// Breaks bond b without a crack record (a damaged state made on purpose).
    void break_bond(int b);
    /// Δt = fraction · min over grains of √(m/k), k the largest contact stiffness plus the
    /// normal stiffnesses M A/L0 of the grain's bonds: the critical step of the stiffest grain.
    double stable_time_step(double fraction = 0.1) const;

    // --- read access (and Engine's: grains, bonds, platens, cracks, materials, laws, clock) --
    const ContactCandidates3& candidates() const { return candidates_; }
    /// The touching feature pairs of the last step, sorted by key: the searched pairs' and
    /// those at the points of intact bonds (Bonds3::contact), merged (a list made on each call).
    FeatureContacts3 contacts() const;
    /// The searched pairs' part of contacts(): the pairs without an intact bond.
    const FeatureContacts3& searched_contacts() const { return searched_contacts_; }
    const FeatureContacts3& platen_contacts() const { return platen_contacts_; }
    int broad_phase_rebuilds() const { return broad_phase_.rebuilds(); }

    // --- checkpoints ------------------------------------------------------------------------
    /// Everything the next steps read, and the last step's results the accessors show: a world
    /// built from the same specimen, materials and config (platens added, in the same order)
    /// that restores this state steps on bitwise as this one does. Names "grains3/...",
    /// "bonds3/...", "candidates3/...", "contacts3/...", "platens3/...", "cracks3/...",
    /// "broad_phase3/...", "world3/..."; quaternions as (w, x, y, z).
    void save(StateSink& sink) const;
    /// Restores a state saved by save(). Throws InputError, leaving this world as it was, for
    /// a state of another specimen (grain, vertex, face, edge, bond or platen counts, grain
    /// materials or masses that differ) or inconsistent lists; the source's own errors (a
    /// missing name, a length mismatch) pass through. The saved Verlet skin replaces the
    /// config's (the saved feature lists were built for it), as the saved time step does.
    void restore(StateSource& source);

  private:
    friend class Engine<World3, WorldTypes3>;
    void add_grains(const specimen::Specimen3& spec, const std::vector<int>& grain_material);
    void add_bonds(const specimen::Specimen3& spec);
    // The 3D stages of Engine::step.
    /// 1. Rotations, world vertices and face normals, each grain's travel.
    void update_geometry();
    /// 2. The broad phase and feature lists, when a grain's travel exceeds half the skin.
    void rebuild_candidates_if_needed();
    /// 3.–5. Bonds (before the contacts, which read their world-frame anchors), contacts,
    /// platens.
    void interaction_forces();
    /// 6. The bonds broken in this step become cracks (in the configuration the bonds saw).
    void record_breakage();
    const Wrench3* contact_wrenches() const { return candidates_.wrench.data(); }
    Wrench3 plus_platen_wrench(Wrench3 sum, int g) const {
        sum.force += platen_wrench_[g].force;
        sum.torque += platen_wrench_[g].torque;
        return sum;
    }
    /// The bond of grains a < b that the contacts read (the first in bond_of_pair_), or −1.
    int bond_between(int a, int b) const;
    /// ContactCandidates3::bond of every candidate, from bond_of_pair_, and the candidate of
    /// every bond that is its pair's (BondedFaceContacts3::candidate).
    void attach_bonds_to_candidates();
    /// Lists the candidate features of the grain pair of bond k, just broken, if they are
    /// candidates whose features the broad phase left unlisted (see the definition).
    void list_features_of_broken_bond(int k);
    void build_contact_gather_list();

    ContactCandidates3 candidates_;
    FeatureContacts3 searched_contacts_, previous_searched_contacts_;
    FeatureContacts3 platen_contacts_, previous_platen_contacts_;
    std::vector<Wrench3> platen_wrench_; ///< per grain
    BroadPhase3 broad_phase_;
    /// The threads' working lists of the contact kernel and of the platen kernel, one set each:
    /// at one thread a kernel's list is swapped with its scratch (ordered_chunks), so each
    /// kernel's lists go round its own three buffers.
    std::vector<FeatureScratch3> contact_scratch_, platen_scratch_;

    /// (lower grain, higher grain, bond) of every bond, sorted: the bond of a grain pair.
    std::vector<std::array<int, 3>> bond_of_pair_;
};

extern template class Engine<World3, WorldTypes3>;

} // namespace thermodem::dem
