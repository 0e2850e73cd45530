// The boundary walk of the contact kernel against the exhaustive search, on random convex
// polygons (3 to 12 vertices) and random points outside, inside and near the boundary.
#include "common/random.hpp"
#include "geometry/convex_closest_point.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <vector>

using namespace thermodem;
using namespace thermodem::geometry;

namespace {

/// Vertices on an ellipse at sorted random angles: convex and counter-clockwise.
std::vector<Vec2> random_convex_polygon(SplitMix64& random, int n) {
    std::vector<double> angle(n);
    for (int k = 0; k < n; ++k)
        angle[k] = 2 * M_PI * (k + 0.8 * random.uniform()) / n;
    const double ax = 0.5 + random.uniform(), ay = 0.5 + random.uniform();
    std::vector<Vec2> v;
    for (double a : angle)
        v.emplace_back(ax * std::cos(a), ay * std::sin(a));
    return v;
}

std::vector<double> inverse_lengths(const std::vector<Vec2>& v) {
    std::vector<double> inv;
    for (std::size_t k = 0; k < v.size(); ++k)
        inv.push_back(1.0 / (v[(k + 1) % v.size()] - v[k]).norm());
    return inv;
}

bool inside(const std::vector<Vec2>& v, const Vec2& p) {
    for (std::size_t k = 0; k < v.size(); ++k)
        if (cross(v[(k + 1) % v.size()] - v[k], p - v[k]) < 0.0) return false;
    return true;
}

} // namespace

TEST(ConvexClosestPoint, WalkFindsTheExhaustiveAnswerFromAnyStartEdge) {
    SplitMix64 random{11};
    int certified = 0, outside = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const int n = 3 + trial % 10;
        const std::vector<Vec2> v = random_convex_polygon(random, n);
        const std::vector<double> inv = inverse_lengths(v);
        const Vec2 p(4 * random.uniform() - 2, 4 * random.uniform() - 2);
        const int start = static_cast<int>(random.uniform() * n) % n;
        const ClosestBoundaryPoint exact = closest_point_by_search(v.data(), n, start, p);
        ClosestBoundaryPoint walked;
        const bool ok = walk_to_closest_point(v.data(), inv.data(), n, start, p, walked);
        if (inside(v, p)) {
            EXPECT_FALSE(ok) << "a point inside is never certified (trial " << trial << ")";
            continue;
        }
        ++outside;
        if (!ok) continue; // the walk met an edge with p on its inner side: search instead
        ++certified;
        EXPECT_NEAR(walked.distance, exact.distance, 1e-12) << "trial " << trial;
        EXPECT_NEAR((walked.point - exact.point).norm(), 0.0, 1e-12) << "trial " << trial;
        EXPECT_NEAR((walked.normal - exact.normal).norm(), 0.0, 1e-9) << "trial " << trial;
        EXPECT_NEAR(walked.normal.norm(), 1.0, 1e-14);
        EXPECT_NEAR((p - walked.point).dot(walked.normal), walked.distance, 1e-12);
    }
    // Starting from a random edge, most exterior points are certified by the walk.
    std::printf("certified %d of %d exterior points\n", certified, outside);
    EXPECT_GT(certified, 0.7 * outside);
}

TEST(ConvexClosestPoint, WalkFromTheClosestEdgeIsCertifiedAtOnce) {
    // The unit square; p above its top edge (edge 2 runs from (1,1) to (0,1)).
    const std::vector<Vec2> v{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const std::vector<double> inv = inverse_lengths(v);
    ClosestBoundaryPoint q;
    ASSERT_TRUE(walk_to_closest_point(v.data(), inv.data(), 4, 2, Vec2(0.3, 1.25), q));
    EXPECT_EQ(q.edge, 2);
    EXPECT_DOUBLE_EQ(q.distance, 0.25);
    EXPECT_DOUBLE_EQ(q.normal.y(), 1.0);
    // Beyond the corner (1,1): the vertex itself, whatever edge the walk starts from.
    for (int start = 0; start < 4; ++start) {
        ASSERT_TRUE(walk_to_closest_point(v.data(), inv.data(), 4, start, Vec2(1.3, 1.4), q));
        EXPECT_NEAR(q.distance, 0.5, 1e-15);
        EXPECT_EQ(q.point, Vec2(1, 1));
    }
    // On the boundary: not certified (the search gives the edge normal).
    EXPECT_FALSE(walk_to_closest_point(v.data(), inv.data(), 4, 0, Vec2(0.5, 0.0), q));
    const ClosestBoundaryPoint s = closest_point_by_search(v.data(), 4, 0, Vec2(0.5, 0.0));
    EXPECT_DOUBLE_EQ(s.normal.y(), -1.0);
}
