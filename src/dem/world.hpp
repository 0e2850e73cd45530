// The 2D DEM world: bonded sphero-polygons, their candidate contacts (core vertex against the
// other core) and platens, on the engine of both dimensions (dem/engine.hpp: Engine::step is the
// whole algorithm; World gives its 2D stages). Its state saves through StateSink/StateSource.
#pragma once

#include "common/state_io.hpp"
#include "dem/bonds.hpp"
#include "dem/broad_phase.hpp"
#include "dem/contacts.hpp"
#include "dem/engine.hpp"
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

struct WorldConfig : EngineConfig {
    double thickness = 1.0; ///< prism thickness t of the 2D grains (m)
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

class World;

/// The 2D world's types on the engine (dem/engine.hpp).
struct WorldTypes2 {
    using Space = Space2;
    using Grains = dem::Grains;
    using Bonds = dem::Bonds;
    using Platen = dem::Platen;
    using Crack = dem::Crack;
    using Config = WorldConfig;
    using Guard = dem::Guard;
};

class World : public Engine<World, WorldTypes2> {
  public:
    /// Grains and bonds from a specimen; `grain_material[i]` indexes `materials`.
    World(const specimen::Specimen& spec, const std::vector<int>& grain_material,
          std::vector<Material> materials, const WorldConfig& config);

    // --- set-up (and Engine's: prescribe, set_time_step, set_platen_velocity) ----------------
    /// Replaces grain g's prescription: the degrees of freedom in `mask` follow the given
    /// velocities, the others become free (mask 0: a free grain).
    void set_prescription(int g, std::uint8_t mask, const Vec2& velocity, double angular_velocity);
    /// Adds a platen: the contact law makes its Params from the platen's surface and the
    /// given material (its index), stored in Platen::contact (`surface` is read here only).
    int add_platen(Platen platen, int material = 0);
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

    /// Platen p's contact Params (the contact law's type) from the next step on.
    void set_platen_contact(int p, LawParameters contact);

    // --- read access (and Engine's: grains, bonds, platens, cracks, materials, laws, clock) --
    const ContactList& contacts() const { return contacts_; }
    const PlatenContactList& platen_contacts() const { return platen_contacts_; }
    int broad_phase_rebuilds() const { return broad_phase_.rebuilds(); }
    /// The lowest contact pair over the guard's overlap limit in the last step the guard
    /// checks (found by the contact kernel), or the pair count when none is.
    int first_overlapping_contact() const { return first_overlapping_contact_; }

  private:
    friend class Engine<World, WorldTypes2>;
    // The 2D stages of Engine::step.
    /// 1. Every core vertex to the world frame (x + R(θ) v), each grain's travel.
    void update_geometry();
    /// 2. The broad phase, when a grain or platen has moved enough (BroadPhase::needs_rebuild).
    void rebuild_candidates_if_needed();
    /// 3.–5. Contacts (with the guard's overlap test on its steps), bonds, platens and the
    /// platens' reactions.
    void interaction_forces();
    /// 6. The bonds broken in this step become cracks.
    void record_breakage();
    const Wrench* contact_wrenches() const { return contacts_.wrench.data(); }
    /// `sum` plus what grain g receives from the platens, in contact order.
    Wrench plus_platen_wrench(Wrench sum, int g) const {
        for (int e = platen_gather_.begin[g]; e < platen_gather_.begin[g + 1]; ++e) {
            const int c = platen_gather_.index[e];
            sum.force += platen_contacts_.force[c];
            sum.torque += platen_contacts_.torque[c];
        }
        return sum;
    }

    /// The gather lists, in a fixed order per grain: its contact halves (by pair index), its
    /// platen contacts, its intact bonds; three index lists, so the gather has no branches.
    void build_gather_lists();

    LawParameters
        platen_params_; ///< the platens' `contact` Params (add_platen, set_platen_contact)
    ContactList contacts_;
    PlatenContactList platen_contacts_;
    BroadPhase broad_phase_;
    IndexCsr platen_gather_; ///< per grain, into platen_contacts_
    bool contacts_dirty_ = true;
    int first_overlapping_contact_ = std::numeric_limits<int>::max();
};

extern template class Engine<World, WorldTypes2>;

} // namespace thermodem::dem
