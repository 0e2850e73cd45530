// Crack clusters, macro-cracks and the critical borehole temperature on hand-made crack
// records whose answers are known by construction.
#include "measure/crack_analysis.hpp"

#include <gtest/gtest.h>

using namespace thermodem;
using measure::BoreholeGeometry;

namespace {

dem::Crack crack_at(double x, double y, double borehole_temperature = 100.0) {
    dem::Crack c{};
    c.position = Vec2(x, y);
    c.mode = dem::CrackMode::tensile;
    c.borehole_temperature = borehole_temperature;
    return c;
}

/// A 30 cm square with a 1.575 cm borehole at the origin and 1 cm grains.
BoreholeGeometry square_specimen() {
    BoreholeGeometry g;
    g.centre = Vec2(0.0, 0.0);
    g.radius = 0.01575;
    g.half_width = Vec2(0.15, 0.15);
    g.grain_size = 0.01;
    return g;
}

} // namespace

TEST(CrackClusters, NeighboursWithinTheLinkDistanceJoinFartherOnesDoNot) {
    // two chains of cracks 1 cm apart, the chains 5 cm apart; one lone crack
    std::vector<dem::Crack> cracks;
    for (int k = 0; k < 5; ++k)
        cracks.push_back(crack_at(0.01 * k, 0.0));
    cracks.push_back(crack_at(0.5, 0.5)); // lone
    for (int k = 0; k < 4; ++k)
        cracks.push_back(crack_at(0.01 * k, 0.05));
    const auto clusters = measure::cluster_cracks(cracks, 0.015);
    ASSERT_EQ(clusters.size(), 3u);
    EXPECT_EQ(clusters[0], (std::vector<int>{0, 1, 2, 3, 4}));
    EXPECT_EQ(clusters[1], (std::vector<int>{5}));
    EXPECT_EQ(clusters[2], (std::vector<int>{6, 7, 8, 9}));
    EXPECT_NEAR(measure::cluster_span(cracks, clusters[0]), 0.04, 1e-12);
    // a chain that bends back joins through any member, in breakage order
    cracks.push_back(crack_at(0.0, 0.025)); // 2.5 cm from both chains: still apart at 1.5 cm
    EXPECT_EQ(measure::cluster_cracks(cracks, 0.015).size(), 4u);
    EXPECT_EQ(measure::cluster_cracks(cracks, 0.026).size(), 2u);
}

TEST(MacroCracks, AnEdgeCrackRunningInwardStartsInTheOuterFifthAndReachesTheBorehole) {
    const BoreholeGeometry g = square_specimen();
    EXPECT_NEAR(g.edge_fraction(Vec2(0.12, -0.03)), 0.8, 1e-12);
    std::vector<dem::Crack> cracks;
    // first: from the right edge (x = 14.5 cm) inward to the wall (x = 2 cm), at 200 °C
    for (double x = 0.145; x > 0.019; x -= 0.008)
        cracks.push_back(crack_at(x, 0.001, 200.0));
    cracks.push_back(crack_at(-0.08, 0.08, 210.0)); // an isolated micro-crack
    // second: from the wall (x = -2 cm) outward to the left edge, at 250 °C
    for (double x = -0.02; x > -0.146; x -= 0.008)
        cracks.push_back(crack_at(x, -0.001, 250.0));
    const auto macro = measure::macro_cracks(cracks, g);
    ASSERT_EQ(macro.size(), 2u);
    EXPECT_NEAR(macro[0].initiation_edge_fraction, 0.145 / 0.15, 1e-12);
    EXPECT_EQ(macro[0].direction, "inward");
    EXPECT_TRUE(macro[0].reaches_borehole);
    EXPECT_TRUE(macro[0].reaches_outer_edge);
    EXPECT_DOUBLE_EQ(macro[0].initiation_borehole_temperature, 200.0);
    EXPECT_LT(macro[1].initiation_edge_fraction, 0.2);
    EXPECT_EQ(macro[1].direction, "outward");
    EXPECT_TRUE(macro[1].reaches_outer_edge);
    EXPECT_DOUBLE_EQ(macro[1].initiation_borehole_temperature, 250.0);
    // a short cluster (under a fifth of the half-width, 3 cm) is no macro-crack
    std::vector<dem::Crack> short_one = {crack_at(0.1, 0.0), crack_at(0.11, 0.0),
                                         crack_at(0.12, 0.0)};
    EXPECT_TRUE(measure::macro_cracks(short_one, g).empty());
}

TEST(CriticalBoreholeTemperature, IsWhereTheCrackRateFirstReachesTheThreshold) {
    // 10 000 bonds, threshold 1e-4 per °C: 1 bond per °C, 5 per 5 °C increment (of 10 s)
    const measure::CrackHistory h{{0, 10, 20, 30, 40, 50, 60},
                                  {20, 25, 30, 35, 40, 45, 50},
                                  {0, 1, 2, 6, 11, 40, 90}}; // rates 0.2 0.2 0.8 1.0 5.8 10
    const auto tc = measure::critical_borehole_temperature(h, 10000, 1e-4, 10.0, 0.1);
    ASSERT_TRUE(tc.has_value());
    EXPECT_DOUBLE_EQ(*tc, 40.0);
    measure::CrackHistory slow = h;
    slow.cracks = {0, 1, 2, 3, 4, 5, 6};
    EXPECT_FALSE(measure::critical_borehole_temperature(slow, 10000, 1e-4, 10.0, 0.1));
    // a tenfold threshold moves it to the steep part
    EXPECT_DOUBLE_EQ(*measure::critical_borehole_temperature(h, 10000, 1e-3, 10.0, 0.1), 50.0);
}

// Adaptive increments: the 5 °C (10 s) increments that broke bonds were halved twice (1.25 °C
// parts). The rate is taken over a base increment, so the 4 bonds of the part ending at
// 36.25 °C are not yet the take-off (over their own part they would be: 3.2 per °C).
TEST(CriticalBoreholeTemperature, TakesTheRateOverABaseIncrementWhenIncrementsWereHalved) {
    const measure::CrackHistory h{{0, 10, 12.5, 15, 17.5, 20, 30, 32.5, 35, 37.5, 40},
                                  {20, 25, 26.25, 27.5, 28.75, 30, 35, 36.25, 37.5, 38.75, 40},
                                  {0, 0, 1, 1, 1, 1, 1, 5, 7, 8, 12}};
    // over base increments (10 s): at 36.25 °C, 5 - 1 = 4 bonds over 36.25 - 30 = 6.25 °C: 0.64
    // per °C; at 37.5 °C 6 over 7.5 °C = 0.8; at 38.75 °C 7 over 8.75 = 0.8; at 40 °C
    // 11 over 5 = 2.2 per °C >= 1: the take-off
    EXPECT_DOUBLE_EQ(*measure::critical_borehole_temperature(h, 10000, 1e-4, 10.0, 0.1), 40.0);
    // over each part alone the crack at 36.25 °C (4 per 1.25 °C) would already count
    EXPECT_DOUBLE_EQ(*measure::critical_borehole_temperature(h, 10000, 1e-4, 2.5, 0.1), 36.25);
}
