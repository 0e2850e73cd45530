// Closest-point queries between the features of sphero-polyhedra: a core vertex against a core
// face (a convex polygon), and a core edge against a core edge. Inline: they are the innermost
// operations of the 3D contact kernel.
#pragma once

#include "common/vec.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace thermodem::geometry {

/// Squared distance from p to the segment [a, b]; the closest point is a + s (b − a).
inline double point_segment_squared(const Vec3& p, const Vec3& a, const Vec3& b, Vec3& closest,
                                    double& s) {
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    closest = a + s * ab;
    return (p - closest).squaredNorm();
}

struct PointPolygonResult {
    double distance; ///< |p − closest| (m)
    Vec3 closest;    ///< closest point of the polygon (its interior or boundary)
    bool interior;   ///< the closest point is inside the polygon (p projects onto it)
};

/// Closest point to p of the convex polygon v[0..n) (counter-clockwise about its unit normal
/// `normal`). Inside every edge's half-plane, the projection of p onto the polygon's plane;
/// otherwise the closest point of the nearest boundary edge.
template <class VertexAt>
PointPolygonResult point_convex_polygon(const Vec3& p, std::size_t n, VertexAt vertex,
                                        const Vec3& normal) {
    bool inside = true;
    for (std::size_t i = 0; i < n && inside; ++i) {
        const Vec3& a = vertex(i);
        const Vec3& b = vertex((i + 1) % n);
        inside = (b - a).cross(p - a).dot(normal) >= 0.0;
    }
    PointPolygonResult r;
    if (inside) {
        const double h = (p - vertex(0)).dot(normal);
        r.closest = p - h * normal;
        r.distance = std::abs(h);
        r.interior = true;
        return r;
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 c;
        double s;
        const double d2 = point_segment_squared(p, vertex(i), vertex((i + 1) % n), c, s);
        if (d2 < best) {
            best = d2;
            r.closest = c;
        }
    }
    r.distance = std::sqrt(best);
    r.interior = false;
    return r;
}

struct SegmentSegmentResult {
    double distance; ///< |c1 − c2| (m)
    Vec3 c1, c2;     ///< closest points on [p1, q1] and [p2, q2]
    double s, t;     ///< their parameters, in [0, 1]
};

/// Closest points of the segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision
/// Detection §5.1.9: minimise |p1 + s d1 − p2 − t d2|² over the unit square, clamping s, then
/// t, then s again; parallel segments take s from the clamp of the projection of p2).
inline SegmentSegmentResult segment_segment(const Vec3& p1, const Vec3& q1, const Vec3& p2,
                                            const Vec3& q2) {
    const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    double s = 0.0, t = 0.0;
    if (a <= 0.0 && e <= 0.0) {
        s = t = 0.0;
    } else if (a <= 0.0) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = d1.dot(r);
        if (e <= 0.0) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = d1.dot(d2);
            const double denom = a * e - b * b; // ≥ 0; 0 when parallel
            s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0) {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1.0) {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    SegmentSegmentResult out;
    out.s = s;
    out.t = t;
    out.c1 = p1 + s * d1;
    out.c2 = p2 + t * d2;
    out.distance = (out.c1 - out.c2).norm();
    return out;
}

} // namespace thermodem::geometry
