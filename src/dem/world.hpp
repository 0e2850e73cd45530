// The DEM world: grains, bonds, candidate contacts, platens, and the one function that advances
// them by a time step (World::step). Read step() to see the whole algorithm.
#pragma once

#include "common/state_io.hpp"
#include "dem/bonds.hpp"
#include "dem/broad_phase.hpp"
#include "dem/contacts.hpp"
#include "dem/grains.hpp"
#include "dem/guard.hpp"
#include "dem/index_csr.hpp"
#include "dem/laws/law_table.hpp"
#include "dem/material.hpp"
#include "dem/platen.hpp"
#include "specimen/specimen_builder.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace thermodem::dem {

struct WorldConfig {
    double time_step = 1e-7;    ///< Δt (s)
    double thickness = 1.0;     ///< prism thickness t of the 2D grains (m)
    double verlet_skin = 0.0;   ///< broad-phase skin (m); 0 picks a default from the grains
    double local_damping = 0.0; ///< η of local non-viscous damping (0 = none)
    std::string contact_law = "linear_spring";
    std::string bond_law = "strain_threshold";
    GuardSettings guard; ///< numerical guards checked by step() (dem/guard.hpp)
};

enum class CrackMode { tensile, shear };

/// Record left by a broken bond.
struct Crack {
    long step;      ///< DEM step at breakage
    double time;    ///< (s): the DEM clock, or the run's own clock given by set_crack_stage()
    Vec2 position;  ///< face midpoint at breakage (m)
    CrackMode mode; ///< tensile when opening makes at least half of the active law's criterion
                    ///< at the failing Gauss point (the face centre for face-centre laws)
    int grain_a, grain_b;
    int bond;
    double temperature =
        std::numeric_limits<double>::quiet_NaN(); ///< mean of the two grains (°C), coupled runs
    double borehole_temperature =
        std::numeric_limits<double>::quiet_NaN(); ///< heated borehole wall (°C), when there is one
};

class World {
  public:
    /// Grains and bonds from a specimen; `grain_material[i]` indexes `materials`.
    World(const specimen::Specimen& spec, const std::vector<int>& grain_material,
          std::vector<Material> materials, const WorldConfig& config);

    /// Advances the world by one time step.
    void step();

    // --- set-up ---------------------------------------------------------------------------
    /// Makes the masked degrees of freedom of grain g follow the given velocities.
    void prescribe(int g, std::uint8_t mask, const Vec2& velocity, double angular_velocity);
    /// Replaces grain g's prescription: the degrees of freedom in `mask` follow the given
    /// velocities, the others become free (mask 0: a free grain).
    void set_prescription(int g, std::uint8_t mask, const Vec2& velocity, double angular_velocity);
    /// Adds a platen: the contact law makes its Params from the platen's surface and the
    /// given material (its index), stored in Platen::contact (`surface` is read here only).
    int add_platen(Platen platen, int material = 0);
    void set_time_step(double dt) { config_.time_step = dt; }
    /// Moves the given grains rigidly (a quasi-static boundary displacement); the broad phase
    /// notices the motion by itself.
    void displace(const std::vector<int>& grains, const Vec2& displacement);
    /// Gives the cracks from index `first` on the time of the run's own clock (a quasi-static
    /// coupled run: the thermal time of the increment they broke in, not the relaxation's DEM
    /// clock) and the borehole wall temperature then (NaN when there is none).
    void set_crack_stage(std::size_t first, double time, double borehole_temperature);
    /// The grains' current sweep radii and scales.
    GrainShapes shapes() const { return {grains_.radius, grains_.scale}; }
    /// Gives every grain its sweep radius and homothetic scale (thermal expansion). A grain at
    /// scale s is its reference core scaled by s about its mass centre: body-frame vertices
    /// × s, edge lengths × s, bound radius × s, moment of inertia × s² (the mass is kept);
    /// each bond's anchors scale with their own grain. With r = s r0 the whole sphero-polygon
    /// is the reference one scaled by s (homothetic expansion, docs/model.md).
    void set_shapes(const GrainShapes& shapes);
    /// Breaks bond b without a crack record (a damaged state made on purpose: benchmarks,
    /// pre-existing flaws).
    void break_bond(int b);

    // --- checkpoints ------------------------------------------------------------------------
    /// Writes everything the next steps depend on (state, contact history, broad-phase
    /// references, cracks, counters); per-step results are recomputed by the next step.
    void save(StateSink& sink) const;
    /// Restores a state saved from a world built from the same scenario.
    void restore(StateSource& source);
    /// Takes the specimen of a saved world as the start of a new run (a later stage, or
    /// [specimen] from_checkpoint): positions, angles, shapes, temperatures, broken bonds,
    /// cracks and the contacts' tangential springs. The new run keeps its own set-up
    /// (materials' masses, prescribed degrees of freedom, platens, time step) and starts at
    /// rest, at step 0 and time 0. Throws InputError when the saved specimen is not this one
    /// (grain, vertex or bond count, or a grain's material, differ); `what` names the source.
    void inherit(StateSource& source, const std::string& what);

    // --- read access ------------------------------------------------------------------------
    const Grains& grains() const { return grains_; }
    Grains& grains() { return grains_; }
    const Bonds& bonds() const { return bonds_; }
    const ContactList& contacts() const { return contacts_; }
    const PlatenContactList& platen_contacts() const { return platen_contacts_; }
    const std::vector<Platen>& platens() const { return platens_; }
    /// Platen p moves at `velocity` from the next step on (m/s).
    void set_platen_velocity(int p, const Vec2& velocity) { platens_.at(p).velocity = velocity; }
    /// Platen p's contact Params (the contact law's type) from the next step on.
    void set_platen_contact(int p, LawParameters contact);
    const std::vector<Crack>& cracks() const { return cracks_; }
    const std::vector<Material>& materials() const { return materials_; }
    const ContactLawEntry& contact_law() const { return *contact_law_; }
    const BondLawEntry& bond_law() const { return *bond_law_; }
    /// The bond law's Params per material pair, as its type (Bonds::pair_params indexes it).
    template <class Law> const std::vector<typename Law::Params>& bond_pair_params() const {
        return bond_pairs_.get<std::vector<typename Law::Params>>();
    }
    /// M_n (Pa) of bond b's material pair: its normal stiffness is M_n A / L0.
    double bond_normal_modulus(int b) const {
        return bond_law_->normal_modulus(bond_pairs_, bonds_.pair_params[b]);
    }
    const WorldConfig& config() const { return config_; }
    long step_count() const { return step_; }
    double time() const { return time_; }
    int broad_phase_rebuilds() const { return broad_phase_.rebuilds(); }
    int bonds_intact() const { return bonds_intact_; }
    /// The lowest contact pair over the guard's overlap limit in the last step the guard
    /// checks (found by the contact kernel), or the pair count when none is.
    int first_overlapping_contact() const { return first_overlapping_contact_; }

  private:
    void update_world_vertices();
    void rebuild_contacts_if_needed();
    void gather_and_integrate();
    Wrench gathered_wrench(int g) const;
    void move_platens();
    void record_breakage();
    void build_gather_lists();
    int contact_pair_params(int a, int b) const;
    /// InputError naming a material whose Params are not those of the world's laws.
    void check_law_parameters() const;

    WorldConfig config_;
    std::vector<Material> materials_;
    const ContactLawEntry* contact_law_;
    const BondLawEntry* bond_law_;
    LawParameters contact_pairs_; ///< the contact law's Params per material pair (a·n + b)
    LawParameters bond_pairs_;    ///< the bond law's Params per material pair
    LawParameters
        platen_params_; ///< the platens' `contact` Params (add_platen, set_platen_contact)

    Grains grains_;
    Bonds bonds_;
    ContactList contacts_;
    PlatenContactList platen_contacts_;
    std::vector<Platen> platens_;
    BroadPhase broad_phase_;
    std::vector<std::uint8_t> just_broken_;
    std::vector<Crack> cracks_;
    int bonds_intact_ = 0;

    /// Per grain, the wrenches it receives (World::build_gather_lists).
    struct GatherList {
        IndexCsr contact; ///< into contacts_.wrench
        IndexCsr platen;  ///< into platen_contacts_
        IndexCsr bond;    ///< into bonds_.wrench
    };
    GatherList gather_;

    long step_ = 0;
    double time_ = 0.0;
    bool contacts_dirty_ = true;
    Guard guard_;
    int first_overlapping_contact_ = std::numeric_limits<int>::max();
};

} // namespace thermodem::dem
