// Two-grain contact: force per touching vertex–core pair, friction cap, torque, energy.
#include "dem/time_step.hpp"
#include "dem/world.hpp"
#include "world_builder.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <map>

using namespace thermodem;
using namespace thermodem::testing;

namespace {
constexpr double r = 0.01;
constexpr double kn = 1e6;

/// Unit square A = [0,1]² and a square B of side 1 whose lower face is at height 1 and whose
/// left side is at x0; then B is pushed down by `overlap`.
dem::World squares(double x0, double overlap) {
    dem::World w =
        make_world({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {x0, 1}, {x0 + 1, 1}, {x0 + 1, 2}, {x0, 2}},
                   {{0, 1, 2, 3}, {4, 5, 6, 7}}, r);
    shift(w, 1, {0, -overlap});
    return w;
}

int touching(const dem::World& w) {
    int n = 0;
    for (int c = 0; c < w.contacts().size(); ++c)
        n += w.contacts().touching[c];
    return n;
}

/// Pairs that carry a skip bound (found apart since the last rebuild).
int with_skip_bound(const dem::World& w) {
    int n = 0;
    for (double bound : w.contacts().apart_until)
        n += std::isfinite(bound);
    return n;
}
} // namespace

TEST(TwoGrainContact, VertexOnEdgeGivesKnTimesOverlap) {
    // A diamond B whose lowest core vertex is pushed into A's top face by δ.
    const double a = 0.3, delta = 2e-3;
    dem::World w = make_world({{0, 0},
                               {1, 0},
                               {1, 1},
                               {0, 1},
                               {0.5, 1},
                               {0.5 + a, 1 + a},
                               {0.5, 1 + 2 * a},
                               {0.5 - a, 1 + a}},
                              {{0, 1, 2, 3}, {4, 5, 6, 7}}, r);
    // B's core vertex sits at 1 + r√2; it must sit at 1 - r + 2r - δ.
    shift(w, 1, {0, -(r * std::sqrt(2.0) - r + delta)});
    w.step();
    EXPECT_EQ(touching(w), 1);
    EXPECT_NEAR(w.grains().force[1].y(), kn * delta, 1e-9 * kn * delta);
    EXPECT_NEAR(w.grains().force[1].x(), 0.0, 1e-9 * kn * delta);
    EXPECT_NEAR(w.grains().force[0].y(), -kn * delta, 1e-9 * kn * delta);
}

TEST(TwoGrainContact, ParallelEdgesGiveKnTimesOverlapPerTouchingPair) {
    const double delta = 1e-3;
    dem::World offset = squares(0.25, delta);
    offset.step();
    EXPECT_EQ(touching(offset), 2); // B's lower-left core vertex on A, A's upper-right on B
    EXPECT_NEAR(offset.grains().force[1].y(), 2 * kn * delta, 1e-9 * kn * delta);

    dem::World aligned = squares(0.0, delta);
    aligned.step();
    EXPECT_EQ(touching(aligned), 4); // all four face vertices, each against the other core
    EXPECT_NEAR(aligned.grains().force[1].y(), 4 * kn * delta, 1e-9 * kn * delta);
}

TEST(TwoGrainContact, OffCentrePushGivesTheLeverArmTorque) {
    const double a = 0.3, delta = 2e-3, e = 0.2;
    dem::World w = make_world({{0, 0},
                               {1, 0},
                               {1, 1},
                               {0, 1},
                               {0.5 + e, 1},
                               {0.5 + e + a, 1 + a},
                               {0.5 + e, 1 + 2 * a},
                               {0.5 + e - a, 1 + a}},
                              {{0, 1, 2, 3}, {4, 5, 6, 7}}, r);
    shift(w, 1, {0, -(r * std::sqrt(2.0) - r + delta)});
    w.step();
    // Force -K_n δ ŷ on A at x = 0.5 + e: torque about A's centre = -e K_n δ; B is pushed
    // through its centre line, so no torque on B.
    EXPECT_NEAR(w.grains().torque[0], -e * kn * delta, 1e-9 * kn * delta);
    EXPECT_NEAR(w.grains().torque[1], 0.0, 1e-9 * kn * delta);
}

TEST(TwoGrainContact, TangentialForceCapsAtFrictionTimesNormal) {
    const double delta = 1e-3, v = 1.0;
    dem::World w = squares(0.25, delta);
    w.prescribe(0, dem::kPrescribeX | dem::kPrescribeY | dem::kPrescribeRotation, Vec2::Zero(),
                0.0);
    w.prescribe(1, dem::kPrescribeX | dem::kPrescribeY | dem::kPrescribeRotation, Vec2(v, 0), 0.0);
    const double dt = w.config().time_step;
    w.step(); // each of the two springs has stretched by v Δt
    EXPECT_NEAR(w.grains().force[1].x(), -2 * 5e5 * v * dt, 1e-6 * 2 * 5e5 * v * dt);
    for (int i = 0; i < 3000; ++i)
        w.step(); // slides 3 mm: past μ F_n / K_t = 1 mm per spring
    const double fn = w.grains().force[1].y();
    EXPECT_NEAR(fn, 2 * kn * delta, 1e-6 * fn);
    EXPECT_NEAR(w.grains().force[1].x(), -0.5 * fn, 1e-9 * fn);
}

TEST(TwoGrainContact, UndampedElasticCollisionConservesEnergy) {
    // A moves right into B, aligned faces, no friction, no damping.
    dem::Material m = test_material();
    m.contact_params<dem::LinearSpringContact>().friction = 0.0;
    dem::World w =
        make_world({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1.001, 0}, {2.001, 0}, {2.001, 1}, {1.001, 1}},
                   {{0, 1, 2, 3}, {4, 5, 6, 7}}, r, m);
    const double crit = dem::critical_time_step(w).critical;
    w.set_time_step(0.01 * crit);
    w.grains().velocity[0] = {0.5, 0.0};
    const auto energy = [&] {
        double e = 0;
        for (int g = 0; g < 2; ++g)
            e += 0.5 * w.grains().mass[g] * w.grains().velocity[g].squaredNorm() +
                 0.5 * w.grains().inertia[g] * std::pow(w.grains().angular_velocity[g], 2);
        return e;
    };
    const double before = energy();
    bool touched = false;
    for (int i = 0; i < 2000000; ++i) {
        w.step();
        const int t = touching(w);
        touched |= t > 0;
        if (touched && t == 0) break;
    }
    ASSERT_TRUE(touched);
    EXPECT_NEAR(energy(), before, 1e-3 * before);
    // Equal masses, head-on: the velocities are exchanged.
    EXPECT_NEAR(w.grains().velocity[1].x(), 0.5, 1e-3 * 0.5);
    EXPECT_NEAR(w.grains().velocity[0].x(), 0.0, 1e-3 * 0.5);
}

// The contact kernel skips a pair found apart until the two grains have travelled the gap
// (ContactList::apart_until): these check that no contact is missed or late because of it.

TEST(SkippedApartPairs, AnApproachingGrainTouchesAtTheFirstStepItsGapCloses) {
    // B's lower face starts g above A's reach and is driven down by v Δt per step: the kernel
    // of step k sees the gap g − k v Δt, so the first touching step is k = ⌊g/(v Δt)⌋ + 1.
    const double gap = 3.0005e-3, v = 1.0;
    dem::World w = squares(0.25, -gap);
    ASSERT_LT(gap, w.config().verlet_skin); // a candidate pair from the start
    w.prescribe(0, dem::kPrescribeX | dem::kPrescribeY | dem::kPrescribeRotation, Vec2::Zero(),
                0.0);
    w.prescribe(1, dem::kPrescribeX | dem::kPrescribeY | dem::kPrescribeRotation, Vec2(0, -v), 0.0);
    const double dt = w.config().time_step;
    const int first_touch = static_cast<int>(std::floor(gap / (v * dt))) + 1;
    int skippable_steps = 0;
    for (int k = 0; k < first_touch; ++k) {
        w.step();
        ASSERT_EQ(touching(w), 0) << "step " << k;
        skippable_steps += with_skip_bound(w);
    }
    EXPECT_GT(skippable_steps, first_touch); // the pairs were skipped on the way
    w.step();
    EXPECT_EQ(touching(w), 2);
    const double overlap = first_touch * v * dt - gap;
    EXPECT_NEAR(w.grains().force[1].y(), 2 * kn * overlap, 1e-6 * kn * overlap);
}

TEST(SkippedApartPairs, AJumpAnAngleOrAGrowthOutsideTheIntegratorIsSeen) {
    // Apart by g, skipped; then brought into overlap δ in one go, without the integrator, and
    // by less than half the Verlet skin (no rebuild, which would reset the skip bounds).
    const double gap = 1e-3, delta = 5e-4;
    const auto skipped_squares = [&] {
        dem::World w = squares(0.25, -gap);
        w.step();
        w.step();
        EXPECT_EQ(touching(w), 0);
        EXPECT_GT(with_skip_bound(w), 0);
        return w;
    };
    const auto step_without_rebuild = [](dem::World& w) {
        const int rebuilds = w.broad_phase_rebuilds();
        w.step();
        EXPECT_EQ(w.broad_phase_rebuilds(), rebuilds);
    };
    dem::World jumped = skipped_squares();
    shift(jumped, 1, {0, -(gap + delta)});
    step_without_rebuild(jumped);
    EXPECT_EQ(touching(jumped), 2);
    EXPECT_NEAR(jumped.grains().force[1].y(), 2 * kn * delta, 1e-6 * kn * delta);

    dem::World grown = skipped_squares(); // thermal expansion: both sweep radii grow
    for (double& radius : grown.grains().radius)
        radius += 0.5 * (gap + delta);
    step_without_rebuild(grown);
    EXPECT_EQ(touching(grown), 2);
    EXPECT_NEAR(grown.grains().force[1].y(), 2 * kn * delta, 1e-6 * kn * delta);

    // B turned about its centre: its lower-left corner dips by (sin θ + cos θ − 1)/2 ≈ g + δ.
    dem::World turned = skipped_squares();
    turned.grains().orientation[1] = 0.00302;
    step_without_rebuild(turned);
    EXPECT_EQ(touching(turned), 1);
    EXPECT_GT(turned.grains().force[1].y(), 0.0);
}

namespace {
/// A state store in memory, for a checkpoint round trip without a file.
struct MemoryState : StateSink, StateSource {
    std::map<std::string, std::vector<double>> reals;
    std::map<std::string, std::vector<std::int64_t>> integer_arrays;
    void put(const std::string& name, const std::vector<double>& v) override { reals[name] = v; }
    void put(const std::string& name, const std::vector<std::int64_t>& v) override {
        integer_arrays[name] = v;
    }
    std::vector<double> doubles(const std::string& name, long) override { return reals.at(name); }
    std::vector<std::int64_t> integers(const std::string& name, long) override {
        return integer_arrays.at(name);
    }
};
} // namespace

TEST(SkippedApartPairs, ARestoredWorldSkipsTheSamePairs) {
    // B sinks onto A; saved half-way, while its pairs are skipped. The restored copy must go on
    // exactly as the original: same skip bounds, same closest edges, same forces.
    const auto sinking = [] {
        dem::World w = squares(0.25, -3e-3);
        w.prescribe(1, dem::kPrescribeX | dem::kPrescribeY | dem::kPrescribeRotation,
                    Vec2(0.02, -1.0), 0.3);
        return w;
    };
    dem::World original = sinking();
    for (int k = 0; k < 1500; ++k)
        original.step();
    MemoryState checkpoint;
    original.save(checkpoint);
    dem::World restored = sinking();
    restored.restore(checkpoint);
    for (int k = 0; k < 3000; ++k) {
        original.step();
        restored.step();
        const dem::ContactList &a = original.contacts(), &b = restored.contacts();
        ASSERT_EQ(a.apart_until, b.apart_until) << "step " << k;
        ASSERT_EQ(a.edge, b.edge) << "step " << k;
        ASSERT_EQ(original.grains().force, restored.grains().force) << "step " << k;
    }
    EXPECT_GT(touching(original), 0); // it got there
}
