// Voronoi specimens: the cells tile the outline, are convex and conform to their neighbours,
// their sizes follow the settings, the hole is round, and a seed fixes the specimen.
#include "common/errors.hpp"
#include "geometry/sphero_polygon.hpp"
#include "specimen/specimen_builder.hpp"
#include "specimen/voronoi.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <numbers>

using namespace thermodem;
using namespace thermodem::specimen;

namespace {

std::vector<double> cell_areas(const Tessellation& t) {
    std::vector<double> a;
    for (int c = 0; c < t.cell_count(); ++c)
        a.push_back(std::abs(geometry::signed_area(t.cell_polygon(c))));
    return a;
}

double sum(const std::vector<double>& v) {
    double s = 0;
    for (double x : v)
        s += x;
    return s;
}

/// Every edge of the tessellation with the number of cells that have it.
std::map<std::pair<int, int>, int> edge_use(const Tessellation& t) {
    std::map<std::pair<int, int>, int> use;
    for (int c = 0; c < t.cell_count(); ++c) {
        const int b = t.cell_begin[c], n = t.cell_begin[c + 1] - b;
        for (int k = 0; k < n; ++k) {
            const int u = t.cell_nodes[b + k], v = t.cell_nodes[b + (k + 1) % n];
            ++use[{std::min(u, v), std::max(u, v)}];
        }
    }
    return use;
}

} // namespace

TEST(Voronoi, CellsTileTheRectangleAndConform) {
    const Tessellation t = voronoi_tessellation(rectangle_outline(0.1, 0.2), {0.01, 0.0, 2, 7});
    // N = round(A / (π d²/4)) cells whose areas sum to the rectangle's.
    EXPECT_EQ(t.cell_count(), std::lround(0.02 / (std::numbers::pi * 1e-4 / 4)));
    EXPECT_NEAR(sum(cell_areas(t)), 0.02, 1e-12);
    // Convex cells (the builder's check) and conforming edges: an edge is shared by two cells
    // or lies on the outline, where its two nodes have x or y on the rectangle's sides.
    for (int c = 0; c < t.cell_count(); ++c)
        EXPECT_NO_THROW(geometry::checked_convex_cell(t.cell_polygon(c), "cell"));
    const auto on_side = [&](int n) {
        const Vec2& p = t.nodes[n];
        return std::min({std::abs(p.x()), std::abs(p.x() - 0.1), std::abs(p.y()),
                         std::abs(p.y() - 0.2)}) < 1e-12;
    };
    int shared = 0;
    for (const auto& [edge, count] : edge_use(t)) {
        ASSERT_LE(count, 2);
        if (count == 2)
            ++shared;
        else
            EXPECT_TRUE(on_side(edge.first) && on_side(edge.second));
    }
    const Specimen s = build_specimen(t, 1e-4);
    EXPECT_EQ(static_cast<int>(s.bonds.size()), shared);
    // Voronoi cells of well-spaced seeds have about 6 neighbours: ~3 bonds per cell.
    EXPECT_NEAR(static_cast<double>(shared) / t.cell_count(), 3.0, 0.3);
}

TEST(Voronoi, MeanGrainSizeIsTheTarget) {
    const Tessellation t = voronoi_tessellation(disc_outline(0.1, 0.001), {0.008, 0.0, 3, 1});
    const GrainSizeStatistics g = grain_size_statistics(cell_areas(t));
    // The mean equivalent diameter is a little below the diameter of the mean area (Jensen);
    // for the narrow distribution of relaxed cells within 2%.
    EXPECT_NEAR(g.mean / 0.008, 1.0, 0.02);
    EXPECT_LT(g.stddev / g.mean, 0.12);
    EXPECT_LE(g.min, g.d10);
    EXPECT_LE(g.d10, g.d50);
    EXPECT_LE(g.d50, g.d90);
    EXPECT_LE(g.d90, g.max);
}

TEST(Voronoi, SpreadWidensAndLloydNarrowsTheDistribution) {
    const auto cv = [](const VoronoiSettings& s) {
        const GrainSizeStatistics g =
            grain_size_statistics(cell_areas(voronoi_tessellation(rectangle_outline(0.2, 0.2), s)));
        return g.stddev / g.mean;
    };
    const double raw = cv({0.01, 0.0, 0, 3});
    const double relaxed = cv({0.01, 0.0, 5, 3});
    const double spread = cv({0.01, 0.6, 0, 3});
    EXPECT_LT(relaxed, 0.7 * raw);
    EXPECT_GT(spread, 1.3 * raw);
}

TEST(Voronoi, HoleIsRoundAndEmpty) {
    const double radius = 0.01575, d = 0.006;
    const Tessellation t =
        voronoi_tessellation(square_with_hole_outline(0.3, radius), {d, 0, 3, 1});
    // Nodes on the hole's surface: the ends of unshared edges not on the square's sides.
    double lo = 1e9, hi = 0;
    for (const auto& [edge, count] : edge_use(t)) {
        if (count != 1) continue;
        for (int n : {edge.first, edge.second}) {
            const double r = t.nodes[n].norm();
            if (r > 0.1) continue; // the square's sides
            lo = std::min(lo, r), hi = std::max(hi, r);
        }
    }
    // The surface is a polygon of edges about one grain long around the circle: its corners lie
    // outside by up to the sagitta-like R (1/cos(d/2R) − 1) ≈ 0.05 d here (measured 0.07 d),
    // none inside by more than 0.05 d; the hole's area is within 2% of πR².
    EXPECT_GT(lo, radius - 0.05 * d);
    EXPECT_LT(hi, radius + 0.1 * d);
    const double hole = std::numbers::pi * radius * radius;
    EXPECT_NEAR(sum(cell_areas(t)), 0.09 - hole, 0.02 * hole);
    for (int c = 0; c < t.cell_count(); ++c)
        EXPECT_NO_THROW(geometry::checked_convex_cell(t.cell_polygon(c), "cell"));
}

TEST(Voronoi, SeedFixesTheSpecimen) {
    const VoronoiSettings s{0.01, 0.3, 1, 11};
    const Tessellation a = voronoi_tessellation(rectangle_outline(0.1, 0.1), s);
    const Tessellation b = voronoi_tessellation(rectangle_outline(0.1, 0.1), s);
    ASSERT_EQ(a.nodes.size(), b.nodes.size());
    for (std::size_t i = 0; i < a.nodes.size(); ++i)
        EXPECT_EQ(a.nodes[i], b.nodes[i]); // bitwise
    VoronoiSettings other = s;
    other.seed = 12;
    EXPECT_NE(voronoi_tessellation(rectangle_outline(0.1, 0.1), other).nodes[0], a.nodes[0]);
}

TEST(Voronoi, RefusesSizesThatDoNotFit) {
    EXPECT_THROW(voronoi_tessellation(rectangle_outline(0.01, 0.01), {0.02, 0, 0, 1}), InputError);
    EXPECT_THROW(voronoi_tessellation(rectangle_outline(0.1, 0.1), {0.01, 0.95, 0, 1}), InputError);
}

TEST(GrainSizeStatistics, KnownAreas) {
    // Discs of diameters 1, 2, 3, 4 m.
    std::vector<double> areas;
    for (double dd : {1.0, 2.0, 3.0, 4.0})
        areas.push_back(std::numbers::pi * dd * dd / 4);
    const GrainSizeStatistics g = grain_size_statistics(areas);
    EXPECT_EQ(g.count, 4);
    EXPECT_NEAR(g.mean, 2.5, 1e-12);
    EXPECT_NEAR(g.stddev, std::sqrt(1.25), 1e-12);
    EXPECT_NEAR(g.min, 1.0, 1e-12);
    EXPECT_NEAR(g.max, 4.0, 1e-12);
}
