// The 3D DEM world: bonded sphero-polyhedra, their candidate contacts, platens, and the step
// that advances them (World3::step, the same stages as the 2D World::step). The laws are those
// of the 2D engine (dem/laws/, through the same table), the motion that of dem/rigid_motion.hpp.
// Its state saves and restores through StateSink/StateSource (io/checkpoint.hpp: HDF5 files).
#pragma once

#include "common/state_io.hpp"
#include "dem/broad_phase3.hpp"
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

struct World3Config {
    double time_step = 1e-7;    ///< Δt (s)
    double verlet_skin = 0.0;   ///< broad-phase skin (m); 0 picks a default from the grains
    double local_damping = 0.0; ///< η of local non-viscous damping (0 = none)
    std::string contact_law = "linear_spring";
    std::string bond_law = "strain_threshold";
    GuardSettings guard; ///< the numerical guards (dem/guard3.hpp), checked by step()
    /// Two grains whose bond is intact touch across their bonded face only, at the bond's four
    /// quadrature points (dem/kernels3.hpp, bonded_face_features); false: they are searched for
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

class World3 {
  public:
    /// Grains and bonds from a specimen; `grain_material[i]` indexes `materials`.
    World3(const specimen::Specimen3& spec, const std::vector<int>& grain_material,
           std::vector<Material> materials, const World3Config& config);

    /// Advances the world by one time step.
    void step();

    // --- set-up ---------------------------------------------------------------------------
    /// Makes the masked degrees of freedom of grain g (translation_bit(d), kRotationBit) follow
    /// the given velocities.
    void prescribe(int g, std::uint8_t mask, const Vec3& velocity, const Vec3& angular_velocity);
    /// Adds a platen; the contact law makes its Params from its surface and the material.
    int add_platen(Platen3 platen, int material = 0);
    void set_platen_velocity(int p, const Vec3& velocity) { platens_.at(p).velocity = velocity; }
    void set_time_step(double dt) { config_.time_step = dt; }
    /// Breaks bond b without a crack record (a damaged state made on purpose).
    void break_bond(int b);
    /// Δt = fraction · min over grains of √(m/k), k the largest contact stiffness plus the
    /// normal stiffnesses M A/L0 of the grain's bonds: the critical step of the stiffest grain.
    double stable_time_step(double fraction = 0.1) const;

    // --- read access ------------------------------------------------------------------------
    const Grains3& grains() const { return grains_; }
    Grains3& grains() { return grains_; }
    const Bonds3& bonds() const { return bonds_; }
    const ContactCandidates3& candidates() const { return candidates_; }
    /// The touching feature pairs of the last step, sorted by key: the searched pairs' and
    /// those at the points of intact bonds (Bonds3::contact), merged (a list made on each call).
    FeatureContacts3 contacts() const;
    /// The searched pairs' part of contacts(): the pairs without an intact bond.
    const FeatureContacts3& searched_contacts() const { return searched_contacts_; }
    const FeatureContacts3& platen_contacts() const { return platen_contacts_; }
    const std::vector<Platen3>& platens() const { return platens_; }
    const std::vector<Crack3>& cracks() const { return cracks_; }
    const std::vector<Material>& materials() const { return materials_; }
    const World3Config& config() const { return config_; }
    long step_count() const { return step_; }
    double time() const { return time_; }
    int broad_phase_rebuilds() const { return broad_phase_.rebuilds(); }
    int bonds_intact() const { return bonds_intact_; }
    /// M_n (Pa) of bond b's material pair: its normal stiffness is M_n A / L0.
    double bond_normal_modulus(int b) const {
        return bond_law_->normal_modulus(bond_pairs_, bonds_.pair_params[b]);
    }
    /// Translational plus rotational kinetic energy (J).
    double kinetic_energy() const;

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
    void add_grains(const specimen::Specimen3& spec, const std::vector<int>& grain_material);
    void add_bonds(const specimen::Specimen3& spec);
    void update_geometry();
    void rebuild_candidates_if_needed();
    /// The bond of grains a < b that the contacts read (the first in bond_of_pair_), or −1.
    int bond_between(int a, int b) const;
    /// ContactCandidates3::bond of every candidate, from bond_of_pair_, and the candidate of
    /// every bond that is its pair's (BondedFaceContacts3::candidate).
    void attach_bonds_to_candidates();
    /// Lists the candidate features of the grain pair of bond k, just broken, if they are
    /// candidates whose features the broad phase left unlisted (see the definition).
    void list_features_of_broken_bond(int k);
    void build_contact_gather_list();
    void build_bond_gather_list();
    void gather_and_integrate();
    void record_breakage();

    World3Config config_;
    std::vector<Material> materials_;
    const ContactLawEntry* contact_law_;
    const BondLawEntry* bond_law_;
    LawParameters contact_pairs_;
    LawParameters bond_pairs_;

    Grains3 grains_;
    Bonds3 bonds_;
    ContactCandidates3 candidates_;
    FeatureContacts3 searched_contacts_, previous_searched_contacts_;
    FeatureContacts3 platen_contacts_, previous_platen_contacts_;
    std::vector<Wrench3> platen_wrench_; ///< per grain
    std::vector<Platen3> platens_;
    BroadPhase3 broad_phase_;
    Guard3 guard_;
    /// The threads' working lists of the contact kernel and of the platen kernel, one set each:
    /// at one thread a kernel's list is swapped with its scratch (ordered_chunks), so each
    /// kernel's lists go round its own three buffers.
    std::vector<FeatureScratch3> contact_scratch_, platen_scratch_;
    std::vector<std::uint8_t> just_broken_;
    std::vector<Crack3> cracks_;
    int bonds_intact_ = 0;

    /// (lower grain, higher grain, bond) of every bond, sorted: the bond of a grain pair.
    std::vector<std::array<int, 3>> bond_of_pair_;
    IndexCsr contact_gather_; ///< per grain, into candidates_.wrench (rebuilt with them)
    IndexCsr bond_gather_;    ///< per grain, into bonds_.wrench (intact bonds)

    long step_ = 0;
    double time_ = 0.0;
};

} // namespace thermodem::dem
