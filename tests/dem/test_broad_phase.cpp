// The broad phase finds every pair a brute-force search finds, and rebuilds only when needed.
#include "dem/world.hpp"
#include "specimen/gmsh_mesher.hpp"
#include "specimen/specimen_builder.hpp"

#include <gtest/gtest.h>
#include <random>

using namespace thermodem;

namespace {
dem::World jostled_disc(double jitter, unsigned seed) {
    const specimen::Specimen s = specimen::build_specimen(specimen::mesh_disc(0.05, 0.005), 1e-4);
    const dem::Material m{.name = "m"}; // (assigning the name trips GCC 12's -Wrestrict, PR 105329)
    dem::WorldConfig c;
    c.thickness = 0.01;
    c.time_step = 1e-9;
    dem::World w(s, std::vector<int>(s.grains.size(), 0), {m}, c);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-jitter, jitter);
    for (int g = 0; g < w.grains().size(); ++g) {
        w.grains().position[g] += Vec2(u(rng), u(rng));
        w.grains().orientation[g] += u(rng) / 0.005;
    }
    return w;
}
} // namespace

TEST(BroadPhase, FindsEveryTouchingPairABruteForceSearchFinds) {
    dem::World w = jostled_disc(3e-4, 7); // overlaps up to a few sweep radii
    w.step();
    const dem::Grains& g = w.grains();
    // Brute force over all grain pairs and all vertices.
    int expected = 0;
    for (int a = 0; a < g.size(); ++a)
        for (int b = 0; b < g.size(); ++b) {
            if (a == b) continue;
            for (int v = g.vertex_begin[a]; v < g.vertex_begin[a + 1]; ++v) {
                const auto [dist, edge] = dem::distance_to_core(g, b, g.world_vertex[v]);
                (void)edge;
                if (dist < g.radius[a] + g.radius[b]) ++expected;
            }
        }
    int found = 0;
    for (int c = 0; c < w.contacts().size(); ++c)
        found += w.contacts().touching[c];
    EXPECT_GT(expected, 100);
    EXPECT_EQ(found, expected);
}

TEST(BroadPhase, RebuildsOnlyWhenDisplacementsExceedTheSkin) {
    dem::World w = jostled_disc(0.0, 1);
    w.step();
    EXPECT_EQ(w.broad_phase_rebuilds(), 1);
    const double skin = w.config().verlet_skin;
    w.grains().position[5] += Vec2(0.4 * skin, 0.0); // less than half the skin: no rebuild
    w.step();
    EXPECT_EQ(w.broad_phase_rebuilds(), 1);
    w.grains().position[5] += Vec2(0.2 * skin, 0.0); // now more than half: rebuild
    w.step();
    EXPECT_EQ(w.broad_phase_rebuilds(), 2);
}
