// Test helper: a lattice with random k, ρ c_p and temperature in every cell (same draws as
// before the helper existed: materials first, then temperatures).
#pragma once

#include "lbm/heat_lattice.hpp"

#include <random>

namespace thermodem::testing {

template <class Desc> void randomise(lbm::HeatLattice<Desc>& lat, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.5, 2.0);
    for (int c = 0; c < lat.cell_count(); ++c)
        lat.set_cell_material(c, 1e-5 * u(rng), 2e6 * u(rng));
    for (int c = 0; c < lat.cell_count(); ++c)
        lat.set_temperature(c, 20.0 + 100.0 * u(rng));
}

} // namespace thermodem::testing
