// The definitions of dem/engine.hpp's Engine, included by the two worlds' sources (world.cpp,
// world3.cpp) that instantiate it, after their own stages.
#pragma once

#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "dem/laws/law_parameters.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace thermodem::dem {

template <class World, class Types>
Engine<World, Types>::Engine(const std::string& source, std::size_t grain_count,
                             const std::vector<int>& grain_material,
                             std::vector<Material> materials, const Config& config)
    : config_(config), materials_(std::move(materials)),
      contact_law_(&dem::contact_law(config.contact_law)),
      bond_law_(&dem::bond_law(config.bond_law)), guard_(config.guard) {
    check_materials(source, grain_count, grain_material);
    contact_pairs_ = contact_law_->pair_table(materials_);
    bond_pairs_ = bond_law_->pair_table(materials_);
}

template <class World, class Types>
void Engine<World, Types>::check_materials(const std::string& source, std::size_t grain_count,
                                           const std::vector<int>& grain_material) const {
    if (materials_.empty()) throw InputError("no material defined");
    if (grain_material.size() != grain_count)
        throw InputError(fmt::format("{}: {} grains but {} grain materials", source, grain_count,
                                     grain_material.size()));
    for (int m : grain_material)
        if (m < 0 || m >= static_cast<int>(materials_.size()))
            throw InputError(fmt::format("{}: grain material {} is not one of the {} materials",
                                         source, m, materials_.size()));
    for (const Material& m : materials_) {
        const auto law_of = [&](auto check, const char* kind, const char* law) {
            try {
                check();
            } catch (const LawParametersError&) {
                throw InputError(fmt::format(
                    "material '{}': its {} parameters are not those of the {} law \"{}\" (a "
                    "material is read for the laws of its scenario's [mechanics]; read the "
                    "scenario again after changing them)",
                    m.name, kind, kind, law));
            }
        };
        law_of([&] { contact_law_->stiffness_bound(m.contact); }, "contact", contact_law_->keyword);
        law_of([&] { bond_law_->modulus_bound(m.bond); }, "bond", bond_law_->keyword);
    }
}

template <class World, class Types>
double Engine<World, Types>::choose_verlet_skin(double mean_bound_radius,
                                                double mean_sweep_radius) {
    if (!(config_.verlet_skin > 0.0))
        config_.verlet_skin = std::max(0.01 * mean_bound_radius, 0.5 * mean_sweep_radius);
    return config_.verlet_skin;
}

// Out of line (one definition, in the world's source): the sum's bits do not depend on where
// it is called from (inlined, the compiler may fuse its products and sums differently).
template <class World, class Types> double Engine<World, Types>::kinetic_energy() const {
    return grains_.kinetic_energy();
}

template <class World, class Types> void Engine<World, Types>::build_bond_gather_list() {
    bond_gather_.build(grains_.size(), [&](auto&& put) {
        for (int b = 0; b < bonds_.size(); ++b)
            if (!bonds_.broken[b]) {
                put(bonds_.grain_a[b], 2 * b);
                put(bonds_.grain_b[b], 2 * b + 1);
            }
    });
}

// ---------------------------------------------------------------------------------------------
// One time step, the same stages in both dimensions:
//   1. geometry: each grain's rotation, its core's world vertices (3D: and face normals), and
//      its travel, which grows by its largest vertex displacement;
//   2. broad phase: only when a grain has travelled more than half the Verlet skin (or a platen
//      moved by more than the skin), the candidate pairs are rebuilt, their contact history
//      kept, and the world builds contact_gather_;
//   3.–5. interaction forces: bonds (strains at their points, the bond law, the breakage
//      test), contacts (2D vertex–core pairs, 3D feature pairs and the contacts at intact
//      bonds' points) and platens, each interaction writing the wrenches of its two grains
//      into its own slots (the world's order: 3D bonds first, their world-frame anchors read
//      by the contacts at bonded faces);
//   6. breakage: the bonds broken in this step become crack records;
//   7. gather: each grain sums the wrenches it receives in a fixed order (its contacts, its
//      platens, its intact bonds), so any thread count gives the same bits, and in the same
//      pass 8. local damping and integration (RigidBodies::advance, dem/rigid_motion.hpp;
//      prescribed degrees of freedom follow their velocity);
//   9. platens move; 10. numerical guards, every check_interval steps.
// A coupled run changes the grains' shapes between steps (World::set_shapes).
// ---------------------------------------------------------------------------------------------
template <class World, class Types> void Engine<World, Types>::step() {
    World& w = world();
    w.update_geometry();
    w.rebuild_candidates_if_needed();
    w.interaction_forces();
    w.record_breakage();
    gather_and_integrate();
    move_platens();
    ++step_;
    time_ += config_.time_step;
    if (step_ % guard_.settings().check_interval == 0) guard_.check(w);
}

template <class World, class Types> void Engine<World, Types>::gather_and_integrate() {
    const World& w = world();
    const int n = grains_.size();
    const double dt = config_.time_step;
    const double eta = config_.local_damping;
    const WrenchIn<Space>* contact = w.contact_wrenches();
    const WrenchIn<Space>* bond = bonds_.wrench.data();
#pragma omp parallel for schedule(static)
    for (int g = 0; g < n; ++g) {
        WrenchIn<Space> sum;
        sum = plus_listed_wrenches(sum, contact_gather_, g, contact);
        sum = w.plus_platen_wrench(sum, g);
        sum = plus_listed_wrenches(sum, bond_gather_, g, bond);
        grains_.advance(g, sum, dt, eta);
    }
}

template <class World, class Types> void Engine<World, Types>::move_platens() {
    for (Platen& p : platens_)
        p.point += config_.time_step * p.velocity;
}

} // namespace thermodem::dem
