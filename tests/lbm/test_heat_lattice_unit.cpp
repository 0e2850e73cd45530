// Fast lattice checks that also run under ASan+UBSan (the analytic validations are in
// test_heat_lattice.cpp, release build only).
#include "lbm/heat_lattice.hpp"
#include "random_box.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace thermodem;
using namespace thermodem::lbm;

TEST(HeatLatticeUnit, HeterogeneousBoxConservesHeat) {
    HeatLattice<D3Q7> lat({8, 7, 6}, 0.01, {0, 0, 0}, 1.0, 20.0);
    thermodem::testing::randomise(lat, 5);
    const double before = lat.heat_content();
    for (int s = 0; s < 300; ++s)
        lat.step();
    EXPECT_NEAR(lat.heat_content(), before, 1e-12 * before);
}

TEST(HeatLatticeUnit, HeaterCellsHoldTheirRampAndVoidIsInsulated) {
    HeatLattice<D2Q5> lat({20, 20, 1}, 0.01, {0, 0, 0}, 1.0, 20.0);
    lat.set_uniform_material(1e-5, 2e6);
    const int ramp = lat.add_condition(
        {BoundaryKind::fixed_temperature, TimeFunction::ramp(20.0, 0.5), "heater"});
    lat.set_fixed(lat.cell(10, 10), ramp);
    const int hole =
        lat.add_condition({BoundaryKind::insulated, TimeFunction::constant(0.0), "hole"});
    lat.set_void(lat.cell(2, 2), hole);
    const double before = lat.heat_content();
    for (int s = 0; s < 100; ++s)
        lat.step();
    EXPECT_NEAR(lat.temperature(lat.cell(10, 10)), 20.0 + 0.5 * 100.0, 1e-12);
    EXPECT_TRUE(std::isnan(lat.temperature(lat.cell(2, 2))));
    EXPECT_GT(lat.heat_content(), before); // the heater put heat in; nothing leaked at the void
}
