// Closest-point queries between the features of sphero-polygons (inline: they are the
// innermost operation of the contact kernel).
#pragma once

#include "common/vec.hpp"

#include <algorithm>
#include <cmath>

namespace thermodem::geometry {

struct PointSegmentResult {
    double distance; ///< |p - closest| (m)
    Vec2 closest;    ///< closest point on the segment
    double s;        ///< segment parameter of the closest point, in [0, 1]
};

/// Squared distance from p to the segment [a, b]; `closest` receives the closest point.
inline double point_segment_squared(const Vec2& p, const Vec2& a, const Vec2& b, Vec2& closest,
                                    double& s) {
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    closest = a + s * ab;
    return (p - closest).squaredNorm();
}

/// Distance from point p to the segment [a, b] with its closest point.
inline PointSegmentResult point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
    PointSegmentResult r;
    r.distance = std::sqrt(point_segment_squared(p, a, b, r.closest, r.s));
    return r;
}

} // namespace thermodem::geometry
