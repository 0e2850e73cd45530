// Test helper: a World from explicit cells (cells listed with shared node indices are bonded).
#pragma once

#include "dem/laws/tension_shear_bond.hpp"
#include "dem/world.hpp"
#include "specimen/specimen_builder.hpp"

#include <string>
#include <vector>

namespace thermodem::testing {

inline dem::Material test_material() {
    dem::Material m;
    m.name = "test";
    m.density = 2000.0;
    m.contact = dem::LinearSpringContact::Params{1e6, 5e5, 0.5, 0.0};
    m.bond = dem::StrainBond::Params{1e8, 5e7, 0.01};
    return m;
}

/// The material with its StrainBond parameters handed to another bond law (tension_shear:
/// the shear threshold equal to the tensile one, as a scenario's default).
inline dem::Material for_bond_law(dem::Material m, const std::string& bond_law) {
    if (bond_law != dem::TensionShearBond::keyword) return m; // mechsys: StrainBond's Params
    const auto& e = m.bond.get<dem::StrainBond::Params>();
    m.bond = dem::TensionShearBond::Params{e.normal_modulus, e.tangential_modulus,
                                           e.strain_threshold, e.strain_threshold};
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
    return dem::World(s, std::vector<int>(s.grains.size(), 0), {for_bond_law(m, bond_law)}, config);
}

/// Moves grain g rigidly by d (and its vertices, for the next step).
inline void shift(dem::World& w, int g, const Vec2& d) {
    w.grains().position[g] += d;
}

} // namespace thermodem::testing
