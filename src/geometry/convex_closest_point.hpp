// Closest point of a convex polygon's boundary to a point, for the contact kernel: a walk
// along the boundary from the feature found in the previous step (usually zero or one move),
// and the exhaustive search over all edges used when the walk cannot certify its answer.
//
// The polygon is given as n counter-clockwise vertices v[0..n-1]; edge e runs from v[e] to
// v[(e+1) mod n] and its outward normal is the right-hand perpendicular of v[e+1] − v[e].
#pragma once

#include "common/vec.hpp"
#include "geometry/distance.hpp"

#include <cmath>

namespace thermodem::geometry {

struct ClosestBoundaryPoint {
    int edge = 0;               ///< an edge containing the point (local index)
    Vec2 point = Vec2::Zero();  ///< closest boundary point (m)
    Vec2 normal = Vec2::Zero(); ///< unit vector from the boundary point toward p
    double distance = 0.0;      ///< |p − point| (m)
    bool outside = false;       ///< p is certified to lie outside the polygon (by the walk)
};

/// True when p lies inside or on the convex polygon v[0..n-1] (counter-clockwise).
inline bool polygon_contains(const Vec2* v, int n, const Vec2& p) {
    for (int e = 0; e < n; ++e) {
        const Vec2& a = v[e];
        const Vec2& b = v[e + 1 == n ? 0 : e + 1];
        if (cross(b - a, p - a) < 0.0) return false;
    }
    return true;
}

/// Walks from edge `start` toward the feature (edge interior or vertex) closest to p.
/// Certifies the answer by the normal cone of the convex polygon: p − q is an outward normal
/// at q, which makes q the closest point of the whole polygon. `inverse_length[e]` = 1/|edge e|.
/// Returns false when p is inside (or on) the polygon, or the walk meets an edge whose line
/// has p on its inner side: the caller then uses closest_point_by_search.
inline bool walk_to_closest_point(const Vec2* v, const double* inverse_length, int n, int start,
                                  const Vec2& p, ClosestBoundaryPoint& out) {
    int e = start;
    for (int moves = 0; moves < n; ++moves) {
        const int next = e + 1 == n ? 0 : e + 1;
        const Vec2& a = v[e];
        const Vec2& b = v[next];
        const Vec2 ab = b - a;
        const Vec2 ap = p - a;
        if (ap.dot(ab) <= 0.0) { // p projects before a: vertex a, or the previous edge
            const int prev = e == 0 ? n - 1 : e - 1;
            if (ap.dot(a - v[prev]) < 0.0) {
                e = prev;
                continue;
            }
            out.distance = ap.norm();
            if (!(out.distance > 0.0)) return false;
            out.edge = e;
            out.point = a;
            out.normal = ap / out.distance;
            out.outside = true;
            return true;
        }
        const Vec2 bp = p - b;
        if (bp.dot(ab) >= 0.0) { // p projects beyond b: vertex b, or the next edge
            const Vec2& c = v[next + 1 == n ? 0 : next + 1];
            if (bp.dot(c - b) > 0.0) {
                e = next;
                continue;
            }
            out.distance = bp.norm();
            if (!(out.distance > 0.0)) return false;
            out.edge = e;
            out.point = b;
            out.normal = bp / out.distance;
            out.outside = true;
            return true;
        }
        const double side = cross(ab, ap); // < 0: p on the outer side of edge e
        if (!(side < 0.0)) return false;
        out.edge = e;
        out.normal = Vec2(ab.y(), -ab.x()) * inverse_length[e];
        out.distance = -side * inverse_length[e];
        out.point = p - out.distance * out.normal;
        out.outside = true;
        return true;
    }
    return false;
}

/// Closest boundary point by testing every edge (ties go to the lowest distance found first,
/// starting with edge `start`). Valid for any p, also inside the polygon; a point on the
/// boundary takes the outward normal of its edge.
inline ClosestBoundaryPoint closest_point_by_search(const Vec2* v, int n, int start,
                                                    const Vec2& p) {
    ClosestBoundaryPoint out;
    double s = 0.0;
    const auto next = [n](int e) { return e + 1 == n ? 0 : e + 1; };
    double best2 = point_segment_squared(p, v[start], v[next(start)], out.point, s);
    out.edge = start;
    for (int e = 0; e < n; ++e) {
        if (e == start) continue;
        Vec2 q;
        const double d2 = point_segment_squared(p, v[e], v[next(e)], q, s);
        if (d2 < best2) {
            best2 = d2;
            out.point = q;
            out.edge = e;
        }
    }
    out.distance = std::sqrt(best2);
    const Vec2 edge = v[next(out.edge)] - v[out.edge];
    const double scale = std::abs(edge.x()) + std::abs(edge.y());
    if (out.distance > 1e-14 * scale) {
        out.normal = (p - out.point) / out.distance;
    } else {
        out.normal = Vec2(edge.y(), -edge.x()).normalized();
    }
    return out;
}

} // namespace thermodem::geometry
