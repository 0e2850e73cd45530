// Test helper: a World from explicit cells (cells listed with shared node indices are bonded).
#pragma once

#include "dem/world.hpp"
#include "specimen/specimen_builder.hpp"

#include <string>
#include <vector>

namespace thermodem::testing {

inline dem::Material test_material() {
    dem::Material m;
    m.name = "test";
    m.density = 2000.0;
    m.contact_normal_stiffness = 1e6;
    m.contact_tangential_stiffness = 5e5;
    m.friction_coefficient = 0.5;
    m.bond_normal_modulus = 1e8;
    m.bond_tangential_modulus = 5e7;
    m.bond_strain_threshold = 0.01;
    return m;
}

/// Builds a world of the tessellation `nodes`/`cells` eroded by r.
inline dem::World make_world(const std::vector<Vec2>& nodes,
                             const std::vector<std::vector<int>>& cells, double r,
                             const dem::Material& m = test_material(), double damping = 0.0,
                             double dt = 1e-6, const std::string& bond_law = "strain_threshold") {
    specimen::Tessellation t;
    t.source = "test cells";
    t.nodes = nodes;
    for (const auto& c : cells)
        t.add_cell(c);
    const specimen::Specimen s = specimen::build_specimen(t, r);
    dem::WorldConfig config;
    config.thickness = 0.1;
    config.local_damping = damping;
    config.time_step = dt;
    config.bond_law = bond_law;
    return dem::World(s, std::vector<int>(s.grains.size(), 0), {m}, config);
}

/// Moves grain g rigidly by d (and its vertices, for the next step).
inline void shift(dem::World& w, int g, const Vec2& d) {
    w.grains().position[g] += d;
}

} // namespace thermodem::testing
