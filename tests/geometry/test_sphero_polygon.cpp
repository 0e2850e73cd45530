// Exact mass properties and erosion of sphero-polygons against closed-form formulas.
#include "common/errors.hpp"
#include "geometry/distance.hpp"
#include "geometry/sphero_polygon.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numbers>

using namespace thermodem;
using namespace thermodem::geometry;
constexpr double pi = std::numbers::pi;

namespace {
std::vector<Vec2> square(double s) {
    return {{-s / 2, -s / 2}, {s / 2, -s / 2}, {s / 2, s / 2}, {-s / 2, s / 2}};
}
std::vector<Vec2> equilateral(double s) {
    const double h = s * std::sqrt(3.0) / 2;
    return {{-s / 2, -h / 3}, {s / 2, -h / 3}, {0, 2 * h / 3}};
}
} // namespace

TEST(SpheroPolygonMass, SquareMatchesClosedForm) {
    const double s = 0.3, r = 0.05;
    const MassProperties mp = sphero_polygon_mass(square(s), r);
    // Area: core + four s×r strips + four quarter discs.
    const double area = s * s + 4 * s * r + pi * r * r;
    // Polar moment about the centre, piece by piece:
    //   core s⁴/6; strip s·r at distance (s+r)/2: sr(s²+r²)/12 + sr((s+r)/2)²;
    //   quarter disc at corner (s/2, s/2): πr⁴/8 + (πr²/4)(s²/2) + 2 s r³/3.
    const double j =
        s * s * s * s / 6 + 4 * (s * r * (s * s + r * r) / 12 + s * r * std::pow((s + r) / 2, 2)) +
        4 * (pi * std::pow(r, 4) / 8 + pi * r * r / 4 * s * s / 2 + 2 * s * r * r * r / 3);
    EXPECT_NEAR(mp.area, area, 1e-12 * area);
    EXPECT_NEAR(mp.polar_moment, j, 1e-12 * j);
    EXPECT_NEAR(mp.centroid.norm(), 0.0, 1e-14);
}

TEST(SpheroPolygonMass, EquilateralTriangleMatchesClosedForm) {
    const double s = 0.2, r = 0.01;
    const double inradius = s / (2 * std::sqrt(3.0)), circumradius = s / std::sqrt(3.0);
    const MassProperties mp = sphero_polygon_mass(equilateral(s), r);
    const double area = std::sqrt(3.0) / 4 * s * s + 3 * s * r + pi * r * r;
    // core √3 s⁴/48; strips at inradius; 120° sectors at the circumradius, centroid offset √3 r/π.
    const double j =
        std::sqrt(3.0) * std::pow(s, 4) / 48 +
        3 * (s * r * (s * s + r * r) / 12 + s * r * std::pow(inradius + r / 2, 2)) +
        3 * (pi * std::pow(r, 4) / 6 +
             pi * r * r / 3 *
                 (circumradius * circumradius + 2 * circumradius * std::sqrt(3.0) * r / pi));
    EXPECT_NEAR(mp.area, area, 1e-12 * area);
    EXPECT_NEAR(mp.polar_moment, j, 1e-12 * j);
}

TEST(SpheroPolygonMass, ZeroRadiusIsThePolygon) {
    const MassProperties mp = sphero_polygon_mass(square(2.0), 0.0);
    EXPECT_NEAR(mp.area, 4.0, 1e-14);
    EXPECT_NEAR(mp.polar_moment, 16.0 / 6.0, 1e-13);
}

TEST(Erosion, SquareShrinksByTwiceTheRadius) {
    const auto core = erode(square(1.0), 0.1, "test");
    ASSERT_EQ(core.size(), 4u);
    EXPECT_NEAR(signed_area(core), 0.8 * 0.8, 1e-14);
    // The sphero-square core ⊕ r has the cell's faces: its area is the cell less the corner
    // rounding.
    const double rounded = sphero_polygon_mass(core, 0.1).area;
    EXPECT_NEAR(rounded, 1.0 - (4 - pi) * 0.01, 1e-13);
}

TEST(Erosion, TriangleInradiusShrinksByTheRadius) {
    const double s = 1.0, r = 0.05;
    const auto core = erode(equilateral(s), r, "test");
    const double inradius_core = 2 * signed_area(core) / perimeter(core);
    EXPECT_NEAR(inradius_core, s / (2 * std::sqrt(3.0)) - r, 1e-13);
}

TEST(Erosion, ShortVoronoiEdgeVanishes) {
    // A pentagon whose short edge (length 0.02) disappears when eroded by 0.2.
    std::vector<Vec2> cell = {{0, 0}, {1, 0}, {1, 0.99}, {0.99, 1.0}, {0, 1}};
    const auto core = erode(checked_convex_cell(cell, "test"), 0.2, "test");
    // The cut x + y <= 1.99 - 0.2√2 misses the eroded square [0.2, 0.8]² (x + y <= 1.6).
    EXPECT_EQ(core.size(), 4u);
    EXPECT_NEAR(signed_area(core), 0.36, 1e-12);
}

TEST(Erosion, RadiusLargerThanInradiusIsAnError) {
    try {
        erode(square(1.0), 0.6, "cell 7");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cell 7"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("sweep radius"), std::string::npos);
    }
}

TEST(ConvexCell, ClockwiseIsReoriented) {
    auto cw = square(1.0);
    std::reverse(cw.begin(), cw.end());
    EXPECT_GT(signed_area(checked_convex_cell(cw, "t")), 0.0);
}

TEST(ConvexCell, NonConvexDegenerateAndCollinearAreRejected) {
    EXPECT_THROW(checked_convex_cell({{0, 0}, {2, 0}, {1, 0.2}, {2, 2}, {0, 2}}, "t"), InputError);
    EXPECT_THROW(checked_convex_cell({{0, 0}, {1, 0}, {1, 0}, {0, 1}}, "t"), InputError);
    EXPECT_THROW(checked_convex_cell({{0, 0}, {1, 0}, {2, 0}, {0, 1}}, "t"), InputError);
    EXPECT_THROW(checked_convex_cell({{0, 0}, {1, 0}}, "t"), InputError);
    // A self-crossing "bow tie" turns the wrong way at some vertex.
    EXPECT_THROW(checked_convex_cell({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, "t"), InputError);
}

TEST(PointSegment, ClosestPointInsideAndAtTheEnds) {
    const auto mid = point_segment({0.5, 2.0}, {0, 0}, {1, 0});
    EXPECT_DOUBLE_EQ(mid.distance, 2.0);
    EXPECT_DOUBLE_EQ(mid.s, 0.5);
    const auto end = point_segment({4.0, 4.0}, {0, 0}, {1, 0});
    EXPECT_DOUBLE_EQ(end.distance, 5.0);
    EXPECT_DOUBLE_EQ(end.s, 1.0);
}
