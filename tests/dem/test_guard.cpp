// The numerical guards of World::step(): each failure stops with a RunError that names the
// step, the grain (or pair) and the quantity.
#include "common/errors.hpp"
#include "dem/world_builder.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <string>

using namespace thermodem;

namespace {

/// Two unbonded unit squares side by side (gap 0 between their rounded surfaces).
dem::World pair(double r) {
    return thermodem::testing::make_world(
        {{0, 0}, {1, 0}, {2.1, 0}, {0, 1}, {1, 1}, {2.1, 1}, {1.1, 0}, {1.1, 1}},
        {{0, 1, 4, 3}, {6, 2, 5, 7}}, r);
}

std::string failure_of(dem::World& w, int steps) {
    try {
        for (int i = 0; i < steps; ++i)
            w.step();
    } catch (const RunError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(Guard, NonFiniteStateNamesTheGrainAndTheQuantity) {
    dem::World w = pair(0.01);
    w.grains().velocity[1].x() = std::numeric_limits<double>::quiet_NaN();
    const std::string m = failure_of(w, 10);
    EXPECT_NE(m.find("step 10: grain 1 has a non-finite"), std::string::npos) << m;
}

TEST(Guard, AStepLongerThanAFractionOfTheGrainSizeStopsTheRun) {
    dem::World w = pair(0.01);
    w.grains().velocity[0].x() = -0.2 / w.config().time_step; // 0.2 m per step, size ≈ 0.72 m
    const std::string m = failure_of(w, 10);
    EXPECT_NE(m.find("grain 0 moved"), std::string::npos) << m;
}

TEST(Guard, OverlapBeyondTheSweepRadiiStopsTheRun) {
    dem::World w = pair(0.06);                     // surfaces 0.1 m apart, cores 0.22 m
    thermodem::testing::shift(w, 1, {-0.23, 0.0}); // a vertex 0.01 m inside the other core
    const std::string m = failure_of(w, 10);
    EXPECT_NE(m.find("overlap by"), std::string::npos) << m;
}

// A vertex deeper inside the other core than r_a + r_b is no longer "touching" (its distance
// to the boundary exceeds the sweep radii): the broad phase keeps it and the guard still
// reports it, at the first checked step.
TEST(Guard, AVertexDeepInsideTheOtherCoreStopsTheRun) {
    dem::World w = pair(0.01);                    // cores 0.1 m apart, r_a + r_b = 0.02 m
    thermodem::testing::shift(w, 1, {-0.5, 0.3}); // a vertex of each 0.3 m deep in the other
    const std::string m = failure_of(w, 10);
    EXPECT_NE(m.find("step 10: grains"), std::string::npos) << m;
    EXPECT_NE(m.find("overlap by 0.32"), std::string::npos) << m; // r_a + r_b + depth
}

TEST(Guard, ARestingPairPassesEveryCheck) {
    dem::World w = pair(0.01);
    EXPECT_EQ(failure_of(w, 200), "");
}
