#include "geometry/sphero_polygon.hpp"

#include "common/errors.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace thermodem::geometry {

namespace {

/// Area, first moment and polar second moment about the origin of a polygon (signed by its
/// orientation): A = ½Σc, S = ⅙Σ(p_i+p_{i+1})c, J = 1/12 Σ c (|p_i|²+p_i·p_{i+1}+|p_{i+1}|²),
/// with c = p_i × p_{i+1}.
struct Moments {
    double area = 0.0;
    Vec2 first = Vec2::Zero();
    double polar = 0.0;

    void add(const Moments& o) {
        area += o.area;
        first += o.first;
        polar += o.polar;
    }
};

Moments polygon_moments(const std::vector<Vec2>& p) {
    Moments m;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2& a = p[i];
        const Vec2& b = p[(i + 1) % n];
        const double c = cross(a, b);
        m.area += 0.5 * c;
        m.first += (a + b) * c / 6.0;
        m.polar += c * (a.squaredNorm() + a.dot(b) + b.squaredNorm()) / 12.0;
    }
    return m;
}

Moments oriented_positive(Moments m) {
    if (m.area < 0.0) {
        m.area = -m.area;
        m.first = -m.first;
        m.polar = -m.polar;
    }
    return m;
}

/// Circular sector of radius r, apex v, opening dphi around the unit bisector u.
/// Area r²Δφ/2, centroid at v + u·4r sin(Δφ/2)/(3Δφ), J_apex = r⁴Δφ/4.
Moments sector_moments(const Vec2& v, const Vec2& u, double r, double dphi) {
    Moments m;
    m.area = 0.5 * r * r * dphi;
    const Vec2 offset = u * (4.0 * r * std::sin(0.5 * dphi) / (3.0 * dphi));
    m.first = m.area * (v + offset);
    m.polar = r * r * r * r * dphi / 4.0 + m.area * (v.squaredNorm() + 2.0 * v.dot(offset));
    return m;
}

Vec2 outward_normal(const Vec2& a, const Vec2& b) {
    const Vec2 e = (b - a).normalized();
    return Vec2(e.y(), -e.x());
}

double bounding_size(const std::vector<Vec2>& poly) {
    Vec2 lo = poly.front(), hi = poly.front();
    for (const Vec2& p : poly) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    return (hi - lo).maxCoeff();
}

/// Keeps the part of the convex polygon where (x - a)·n >= offset (Sutherland–Hodgman).
std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& poly, const Vec2& a, const Vec2& n,
                                  double offset) {
    std::vector<Vec2> out;
    const std::size_t count = poly.size();
    for (std::size_t i = 0; i < count; ++i) {
        const Vec2& p = poly[i];
        const Vec2& q = poly[(i + 1) % count];
        const double dp = (p - a).dot(n) - offset;
        const double dq = (q - a).dot(n) - offset;
        if (dp >= 0.0) out.push_back(p);
        if ((dp >= 0.0) != (dq >= 0.0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    return out;
}

std::vector<Vec2> without_near_duplicates(const std::vector<Vec2>& poly, double tol) {
    std::vector<Vec2> out;
    for (const Vec2& p : poly)
        if (out.empty() || (p - out.back()).norm() > tol) out.push_back(p);
    while (out.size() > 1 && (out.front() - out.back()).norm() <= tol)
        out.pop_back();
    return out;
}

} // namespace

double signed_area(const std::vector<Vec2>& poly) {
    return polygon_moments(poly).area;
}

double perimeter(const std::vector<Vec2>& poly) {
    double p = 0.0;
    for (std::size_t i = 0; i < poly.size(); ++i)
        p += (poly[(i + 1) % poly.size()] - poly[i]).norm();
    return p;
}

Vec2 polygon_centroid(const std::vector<Vec2>& poly) {
    const Moments m = polygon_moments(poly);
    return m.first / m.area;
}

std::vector<Vec2> checked_convex_cell(std::vector<Vec2> cell, const std::string& what) {
    if (cell.size() < 3)
        throw InputError(
            fmt::format("{}: a cell needs at least 3 vertices, got {}", what, cell.size()));
    for (const Vec2& p : cell)
        if (!p.allFinite()) throw InputError(fmt::format("{}: vertex is not finite", what));
    const double size = bounding_size(cell);
    if (!(size > 0.0)) throw InputError(fmt::format("{}: degenerate cell (zero size)", what));
    const double area = signed_area(cell);
    if (std::abs(area) <= 1e-12 * size * size)
        throw InputError(fmt::format("{}: degenerate cell (area {:.3g} m², its vertices are "
                                     "collinear)",
                                     what, area));
    if (area < 0.0) std::reverse(cell.begin(), cell.end());
    const std::size_t n = cell.size();
    double turning = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 e0 = cell[i] - cell[(i + n - 1) % n];
        const Vec2 e1 = cell[(i + 1) % n] - cell[i];
        if (e0.norm() <= 1e-12 * size || e1.norm() <= 1e-12 * size)
            throw InputError(fmt::format("{}: repeated vertex {} (degenerate cell)", what, i));
        const double sine = cross(e0, e1) / (e0.norm() * e1.norm());
        if (sine <= 1e-9)
            throw InputError(fmt::format(
                "{}: cell is not strictly convex at vertex {} (turn sine {:.3g}); grains must "
                "be convex polygons without collinear vertices",
                what, i, sine));
        turning += std::atan2(cross(e0, e1), e0.dot(e1));
    }
    if (std::abs(turning - 2.0 * std::numbers::pi) > 1e-6)
        throw InputError(fmt::format("{}: cell boundary crosses itself (not convex)", what));
    return cell;
}

std::vector<Vec2> erode(const std::vector<Vec2>& cell, double r, const std::string& what) {
    if (!(r >= 0.0)) throw InputError(fmt::format("{}: sweep radius must be >= 0", what));
    std::vector<Vec2> core = cell;
    const std::size_t n = cell.size();
    for (std::size_t i = 0; i < n && core.size() >= 3; ++i) {
        const Vec2& a = cell[i];
        const Vec2 inward = -outward_normal(a, cell[(i + 1) % n]);
        core = clip_half_plane(core, a, inward, r);
    }
    const double size = bounding_size(cell);
    core = without_near_duplicates(core, 1e-9 * size);
    const double cell_area = signed_area(cell);
    if (core.size() < 3 || signed_area(core) <= 1e-8 * cell_area)
        throw InputError(fmt::format(
            "{}: sweep radius {:.4g} m leaves no core (cell inradius is smaller); use a "
            "smaller sweep radius or larger cells",
            what, r));
    return core;
}

MassProperties sphero_polygon_mass(const std::vector<Vec2>& core, double r) {
    Moments total = oriented_positive(polygon_moments(core));
    const std::size_t n = core.size();
    if (r > 0.0) {
        for (std::size_t i = 0; i < n; ++i) {
            const Vec2& a = core[i];
            const Vec2& b = core[(i + 1) % n];
            const Vec2 out = outward_normal(a, b);
            total.add(oriented_positive(polygon_moments({a, b, b + r * out, a + r * out})));
            // Sector at vertex b between this edge's normal and the next edge's normal.
            const Vec2 out_next = outward_normal(b, core[(i + 2) % n]);
            const double dphi = std::atan2(cross(out, out_next), out.dot(out_next));
            total.add(sector_moments(b, (out + out_next).normalized(), r, dphi));
        }
    }
    MassProperties mp;
    mp.area = total.area;
    mp.centroid = total.first / total.area;
    mp.polar_moment = total.polar - total.area * mp.centroid.squaredNorm();
    return mp;
}

} // namespace thermodem::geometry
