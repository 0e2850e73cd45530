// The 3D guards (dem/guard3.hpp): the overlap of a core vertex with another grain, exact for
// a vertex inside and outside the other core (cubes in closed form), and the checks that stop
// a run: a vertex entering the other core, cores crossing edge through edge, a non-finite
// state, a grain ejected in one step.
#include "dem/guard3.hpp"
#include "dem/world3.hpp"
#include "specimen/specimen_builder3d.hpp"
#include "specimen/square_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

using namespace thermodem;
using namespace thermodem::dem;

namespace {

constexpr double kSide = 1e-3;   // cube side s (m)
constexpr double kRadius = 5e-5; // sweep radius r (m)

/// The world of `spec` (one rock) after one step: its world vertices where the grains are.
World3 stepped_once(const specimen::Specimen3& spec) {
    Material m;
    m.name = "rock";
    m.density = 2650.0;
    m.contact = LinearSpringContact::Params{1e7, 1e7, 0.5, 0.0};
    m.bond = StrainBond::Params{1e10, 1e10, 0.01};
    World3 w(spec, std::vector<int>(spec.grains.size(), 0), {m}, World3Config{});
    w.set_time_step(w.stable_time_step(0.1));
    w.step();
    return w;
}

/// Two unbonded cubes side by side along x, their cores 2r apart (just touching), grain 1
/// moved by `shift` along x and s/4 along y and z (so that its corners facing grain 0 lie
/// inside that core's y and z extent); the world after one step (its world vertices there).
World3 cubes(double shift) {
    specimen::Specimen3 spec =
        specimen::build_specimen3(specimen::cubic_grid(2, 1, 1, kSide), kRadius);
    spec.bonds.clear();
    spec.grains[1].centroid += Vec3(shift, 0.25 * kSide, 0.25 * kSide);
    return stepped_once(spec);
}

/// The largest overlap of a vertex of grain a with grain b.
double largest_overlap(const World3& w, int a, int b) {
    double worst = -std::numeric_limits<double>::infinity();
    for (int v = 0; v < w.grains().vertex_begin[a + 1] - w.grains().vertex_begin[a]; ++v)
        worst = std::max(worst, vertex_overlap(w, a, v, b));
    return worst;
}

} // namespace

// Grain 1 pushed by 3r into grain 0: its nearest corner is r inside grain 0's core (its other
// faces are farther), δ = 2r + r = 3r, and grain 0's corner likewise inside grain 1's; pulled
// apart by r, the facing vertices are 3r from the core, δ = 2r − 3r = −r; touching, δ = 0.
// Exact to rounding (the cores' faces are parallel).
TEST(Guard3, VertexOverlapIsExactInsideAndOutsideTheCore) {
    EXPECT_NEAR(largest_overlap(cubes(-3 * kRadius), 1, 0), 3 * kRadius, 1e-12 * kSide);
    EXPECT_NEAR(largest_overlap(cubes(-3 * kRadius), 0, 1), 3 * kRadius, 1e-12 * kSide);
    EXPECT_NEAR(largest_overlap(cubes(kRadius), 1, 0), -kRadius, 1e-12 * kSide);
    EXPECT_NEAR(largest_overlap(cubes(0.0), 1, 0), 0.0, 1e-12 * kSide);
}

// Grain 1 one side up and beside grain 0: the nearest points of the cores are on their
// facing edges, 2r apart along x and along z, so the overlap is 2r − 2√2 r.
TEST(Guard3, VertexOverlapMeasuresToTheNearestEdgeOfTheOtherCore) {
    specimen::Specimen3 spec =
        specimen::build_specimen3(specimen::cubic_grid(2, 1, 1, kSide), kRadius);
    spec.bonds.clear();
    const double lift = kSide; // grain 1 one side up: its lower x-face vertices face 0's edge
    spec.grains[1].centroid.z() += lift;
    World3 w = stepped_once(spec);
    // cores: [r, s − r]³ and [s + r, 2s − r] × [r, s − r] × [s + r, 2s − r]; the nearest pair
    // of points is an edge pair 2r apart along x and 2r along z: distance 2√2 r
    EXPECT_NEAR(largest_overlap(w, 1, 0), 2 * kRadius - 2 * std::sqrt(2.0) * kRadius,
                1e-12 * kSide);
}

TEST(Guard3, StopsAVertexEnteringTheOtherCore) {
    World3 deep = cubes(-3 * kRadius);
    Guard3 guard;
    try {
        guard.check(deep);
        FAIL() << "no error";
    } catch (const PenetrationError& e) {
        // either cube's corner is 3r = 0.00015 m deep (the larger of the two to rounding)
        EXPECT_NE(std::string(e.what()).find("step 1: grain "), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("by 0.00015 m, more than 1 x (r_a + r_b) = 0.0001 m"),
                  std::string::npos)
            << e.what();
    }
    World3 touching = cubes(0.0);
    EXPECT_NO_THROW(guard.check(touching));
    GuardSettings loose;
    loose.max_overlap = 1.4; // 3r = 1.5 (r_a + r_b): still over
    EXPECT_THROW(Guard3(loose).check(deep), PenetrationError);
    loose.max_overlap = 1.6;
    EXPECT_NO_THROW(Guard3(loose).check(deep));
}

namespace {

/// A cube (grain 0, core [r, s − r]³) and a bar over it (grain 1: a cube's core stretched to
/// three times its length along y, turned 45° about y), the bar's lowest core edge (along y,
/// over the cube's centre) at `depth` below the cube's upper core face (negative: above it).
/// For 0 < depth < h = s/2 − r the cores cross edge through edge: the bar's edge passes
/// through the cube's core, its end points 2h beyond the cube's sides, and the cube's upper
/// corners lie outside the bar (by (h − depth)/√2 from its lower faces): no core vertex of
/// either grain inside the other.
World3 bar_across_cube(double depth) {
    specimen::Specimen3 spec =
        specimen::build_specimen3(specimen::cubic_grid(2, 1, 1, kSide), kRadius);
    spec.bonds.clear();
    specimen::GrainShape3& bar = spec.grains[1];
    for (Vec3& v : bar.core.vertices) {
        v = bar.orientation * v; // the cube's core about its centre, world axes
        v.y() *= 3.0;
    }
    bar.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitY()));
    const double h = 0.5 * kSide - kRadius;
    bar.centroid = spec.grains[0].centroid + Vec3(0.0, 0.0, h - depth + std::sqrt(2.0) * h);
    return stepped_once(spec);
}

} // namespace

// The bar's edge dipping 0.2 h into the cube's core, no vertex of either inside the other: the
// vertex check alone would pass it; the edge check stops it and names an edge. Its edge 0.5 r
// above the cube's core (the surfaces overlapping by 1.5 r = 0.75 (r_a + r_b)): allowed by
// max_overlap 1 and 0.8, stopped by 0.7 (through the distance between the two cores' edges).
TEST(Guard3, StopsCoresCrossingEdgeThroughEdge) {
    const double h = 0.5 * kSide - kRadius;
    World3 crossing = bar_across_cube(0.2 * h);
    EXPECT_LT(std::max(largest_overlap(crossing, 0, 1), largest_overlap(crossing, 1, 0)),
              2 * kRadius); // no core vertex inside the other core
    try {
        Guard3().check(crossing);
        FAIL() << "no error";
    } catch (const PenetrationError& e) {
        // the bar's lowest edge crosses the cube's core and the cube's upper edges along x
        // cross the bar's: either grain's edge may be named
        EXPECT_NE(std::string(e.what()).find("step 1: grain "), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("(its core edge from vertex"), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("by more than 1 x (r_a + r_b) = 0.0001 m"),
                  std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("the cores cross edge through edge"),
                  std::string::npos)
            << e.what();
    }
    // The edge's deepest points are 0.2 h = 1.8 r inside the cube's core (δ = 2r + 1.8 r =
    // 1.9 (r_a + r_b)): stopped by max_overlap 1.8, allowed by 2.
    GuardSettings deep;
    deep.max_overlap = 1.8;
    EXPECT_THROW(Guard3(deep).check(crossing), PenetrationError);
    deep.max_overlap = 2.0;
    EXPECT_NO_THROW(Guard3(deep).check(crossing));
    World3 above = bar_across_cube(-0.5 * kRadius);
    EXPECT_NO_THROW(Guard3().check(above));
    GuardSettings settings;
    settings.max_overlap = 0.8;
    EXPECT_NO_THROW(Guard3(settings).check(above));
    settings.max_overlap = 0.7;
    EXPECT_THROW(Guard3(settings).check(above), PenetrationError);
}

TEST(Guard3, StopsANonFiniteStateAndAnEjectedGrain) {
    World3 w = cubes(kRadius);
    w.grains().angular_velocity[1].y() = std::numeric_limits<double>::quiet_NaN();
    try {
        Guard3().check(w);
        FAIL() << "no error";
    } catch (const RunError& e) {
        EXPECT_NE(std::string(e.what()).find("grain 1 has a non-finite angular velocity"),
                  std::string::npos)
            << e.what();
    }
    World3 fast = cubes(kRadius);
    fast.grains().velocity[0].z() = 0.2 * kSide / fast.config().time_step; // 0.2 s per step
    try {
        Guard3().check(fast);
        FAIL() << "no error";
    } catch (const RunError& e) {
        EXPECT_NE(std::string(e.what()).find("grain 0 moved 0.0002 m in one step"),
                  std::string::npos)
            << e.what();
    }
}
