// The DEM engine of both dimensions: what every world holds (its configuration, the materials
// and their laws, the grains, bonds, platens and cracks, the gather lists and the clock) and the
// time step, Engine::step, the whole algorithm. A world gives the stages that depend on the
// shape of its grains: dem::World (sphero-polygons, 2D) and dem::World3 (sphero-polyhedra, 3D)
// derive from Engine<World, Types>, Types naming the dimension's space (dem/space.hpp) and its
// state types. The stages' definitions are in dem/engine_impl.hpp, instantiated once per world
// (world.cpp, world3.cpp), where the world's own stages are defined too, so they inline.
#pragma once

#include "dem/guard.hpp"
#include "dem/index_csr.hpp"
#include "dem/laws/law_table.hpp"
#include "dem/material.hpp"
#include "dem/wrench.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace thermodem::dem {

/// What configures a world of either dimension (WorldConfig and World3Config add their own).
struct EngineConfig {
    double time_step = 1e-7;    ///< Δt (s)
    double verlet_skin = 0.0;   ///< broad-phase skin (m); 0 picks a default from the grains
    double local_damping = 0.0; ///< η of local non-viscous damping (0 = none)
    std::string contact_law = "linear_spring";
    std::string bond_law = "strain_threshold";
    GuardSettings
        guard; ///< the numerical guards (dem/guard.hpp, dem/guard3.hpp), checked by step()
};

/// The engine of a world (CRTP: `World` derives from Engine<World, Types>). Types names
///   Space   the space (Space2, Space3)        Grains, Bonds  the state arrays
///   Platen  a rigid platen                    Crack          a broken bond's record
///   Config  the world's configuration         Guard          its numerical guards
/// World gives its stages (Engine is its friend): update_geometry, rebuild_candidates_if_needed,
/// interaction_forces, record_breakage, contact_wrenches and plus_platen_wrench (see step()).
template <class World, class Types> class Engine {
  public:
    using Space = typename Types::Space;
    using Vector = typename Space::Vector;
    using Angular = typename Space::Angular;
    using Grains = typename Types::Grains;
    using Bonds = typename Types::Bonds;
    using Platen = typename Types::Platen;
    using Crack = typename Types::Crack;
    using Config = typename Types::Config;

    /// Advances the world by one time step.
    void step();

    // --- set-up ---------------------------------------------------------------------------
    /// Makes the masked degrees of freedom of grain g (translation_bit(d), kRotationBit) follow
    /// the given velocities (RigidBodies::prescribe).
    void prescribe(int g, std::uint8_t mask, const Vector& velocity, const Angular& angular) {
        grains_.prescribe(g, mask, velocity, angular);
    }
    void set_time_step(double dt) { config_.time_step = dt; }
    /// Platen p moves at `velocity` from the next step on (m/s).
    void set_platen_velocity(int p, const Vector& velocity) { platens_.at(p).velocity = velocity; }

    // --- read access ------------------------------------------------------------------------
    const Grains& grains() const { return grains_; }
    Grains& grains() { return grains_; }
    const Bonds& bonds() const { return bonds_; }
    const std::vector<Platen>& platens() const { return platens_; }
    const std::vector<Crack>& cracks() const { return cracks_; }
    const std::vector<Material>& materials() const { return materials_; }
    const ContactLawEntry& contact_law() const { return *contact_law_; }
    const BondLawEntry& bond_law() const { return *bond_law_; }
    /// The bond law's Params per material pair, as its type (the bonds' pair_params index it).
    template <class Law> const std::vector<typename Law::Params>& bond_pair_params() const {
        return bond_pairs_.get<std::vector<typename Law::Params>>();
    }
    /// M_n (Pa) of bond b's material pair: its normal stiffness is M_n A / L0.
    double bond_normal_modulus(int b) const {
        return bond_law_->normal_modulus(bond_pairs_, bonds_.pair_params[b]);
    }
    const Config& config() const { return config_; }
    long step_count() const { return step_; }
    double time() const { return time_; }
    int bonds_intact() const { return bonds_intact_; }
    /// Translational plus rotational kinetic energy (J).
    double kinetic_energy() const;

  protected:
    /// The laws of `config` and the materials' pair tables. Throws InputError, naming `source`
    /// (the specimen), when there is no material, when the grain count and that of
    /// `grain_material` differ or a grain's material is none of them, or when a material's
    /// parameters are not those of the laws.
    Engine(const std::string& source, std::size_t grain_count,
           const std::vector<int>& grain_material, std::vector<Material> materials,
           const Config& config);

    /// The configured Verlet skin, or when none (<= 0) the default: 1% of the grain size, at
    /// least half the sweep radius (a larger skin means fewer rebuilds but more candidate
    /// pairs to test every step; docs/performance.md: the step cost follows their count). Kept
    /// in the configuration.
    double choose_verlet_skin(double mean_bound_radius, double mean_sweep_radius);
    /// The index a·n + b of grains a and b's material pair in the pair tables (n materials).
    int material_pair(int a, int b) const {
        return grains_.material[a] * static_cast<int>(materials_.size()) + grains_.material[b];
    }
    /// bond_gather_ from the intact bonds: each bond's two wrenches to its two grains.
    void build_bond_gather_list();

    Config config_;
    std::vector<Material> materials_;
    const ContactLawEntry* contact_law_;
    const BondLawEntry* bond_law_;
    LawParameters contact_pairs_; ///< the contact law's Params per material pair (a·n + b)
    LawParameters bond_pairs_;    ///< the bond law's Params per material pair

    Grains grains_;
    Bonds bonds_;
    std::vector<Platen> platens_;
    std::vector<std::uint8_t> just_broken_; ///< per bond: set by the bond kernel of this step
    std::vector<Crack> cracks_;
    int bonds_intact_ = 0;

    /// Per grain, the wrenches it receives from contacts (into World::contact_wrenches(), built
    /// by the world at each broad-phase rebuild) and from intact bonds (into bonds_.wrench).
    IndexCsr contact_gather_, bond_gather_;

    long step_ = 0;
    double time_ = 0.0;
    typename Types::Guard guard_;

  private:
    World& world() { return static_cast<World&>(*this); }
    /// Material index checks and law-parameter checks of the constructor.
    void check_materials(const std::string& source, std::size_t grain_count,
                         const std::vector<int>& grain_material) const;
    void gather_and_integrate();
    void move_platens();
};

} // namespace thermodem::dem
