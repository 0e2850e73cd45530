#include "specimen/voronoi.hpp"

#include "common/errors.hpp"
#include "geometry/sphero_polygon.hpp"
#include "specimen/seed_placement.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace thermodem::specimen {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Delaunay =
    CGAL::Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<VertexBase>>;

double polygon_area(const std::vector<Vec2>& poly) {
    return poly.size() < 3 ? 0.0 : geometry::signed_area(poly);
}

/// Sutherland–Hodgman step: the part of a convex polygon where (x − p)·n <= 0.
std::vector<Vec2> clip(const std::vector<Vec2>& poly, const Vec2& p, const Vec2& n) {
    std::vector<Vec2> out;
    const std::size_t m = poly.size();
    for (std::size_t i = 0; i < m; ++i) {
        const Vec2& a = poly[i];
        const Vec2& b = poly[(i + 1) % m];
        const double da = (a - p).dot(n), db = (b - p).dot(n);
        if (da <= 0.0) out.push_back(a);
        if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0))
            out.push_back(a + (da / (da - db)) * (b - a));
    }
    return out;
}

/// Distance from a point inside a convex polygon to its boundary.
double distance_to_boundary(const std::vector<Vec2>& poly, const Vec2& x) {
    double d = 1e300;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec2& a = poly[i];
        const Vec2 e = poly[(i + 1) % poly.size()] - a;
        d = std::min(d, cross(e, x - a) / e.norm()); // positive inside (counter-clockwise)
    }
    return d;
}

double outline_area(const Outline& o) {
    const double hole = o.hole ? std::numbers::pi * o.hole->radius * o.hole->radius : 0.0;
    return polygon_area(o.boundary) - hole;
}

/// Seeds by random sequential addition (seed_placement.hpp) in the outline's bounding box, half
/// a spacing (times the seed's weight) from the outline's edges and from the hole.
std::vector<Vec2> throw_seeds(const Outline& o, int count, const VoronoiSettings& s) {
    Vec2 lo = o.boundary.front(), hi = lo;
    for (const Vec2& p : o.boundary)
        lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    // 0.65 √(A/N): well below the jamming density of random sequential addition (0.835 √(A/N)),
    // so the seeds fill the outline evenly and the insertion ends quickly.
    const double spacing = 0.65 * std::sqrt(outline_area(o) / count);
    const auto too_near_wall = [&](const Vec2& p, double margin) {
        return distance_to_boundary(o.boundary, p) < margin ||
               (o.hole && (p - o.hole->center).norm() < o.hole->radius + margin);
    };
    return detail::throw_seeds<2>(lo, hi, spacing, count, s, too_near_wall, o.name);
}

/// The reflection of a seed across the hole's tangent at the seed's foot point; none for a
/// seed too far from the hole to shape its surface (or not outside it).
std::optional<Vec2> mirror(const Outline::Hole& h, const Vec2& p, double reach) {
    const Vec2 d = p - h.center;
    const double rho = d.norm();
    if (rho <= h.radius || rho >= h.radius + reach || rho >= 2.0 * h.radius) return std::nullopt;
    return h.center + (2.0 * h.radius - rho) / rho * d;
}

/// The Voronoi cell of every seed: the outline's polygon cut by the bisectors with its Delaunay
/// neighbours (other seeds and mirror seeds).
std::vector<std::vector<Vec2>> voronoi_cells(const Outline& o, const std::vector<Vec2>& seeds,
                                             double spacing) {
    std::vector<std::pair<Kernel::Point_2, int>> points;
    std::vector<Vec2> all = seeds;
    for (std::size_t i = 0; i < seeds.size(); ++i)
        points.emplace_back(Kernel::Point_2(seeds[i].x(), seeds[i].y()), static_cast<int>(i));
    if (o.hole)
        for (const Vec2& p : seeds)
            if (const auto m = mirror(*o.hole, p, 3.0 * spacing)) {
                points.emplace_back(Kernel::Point_2(m->x(), m->y()), static_cast<int>(all.size()));
                all.push_back(*m);
            }
    Delaunay dt(points.begin(), points.end());
    std::vector<std::vector<Vec2>> cells(seeds.size());
    for (auto v : dt.finite_vertex_handles()) {
        const int i = v->info();
        if (i >= static_cast<int>(seeds.size())) continue;
        std::vector<Vec2> cell = o.boundary;
        auto c = dt.incident_vertices(v), done = c;
        do {
            if (dt.is_infinite(c)) continue;
            const Vec2& q = all[c->info()];
            cell = clip(cell, 0.5 * (seeds[i] + q), q - seeds[i]);
        } while (++c != done);
        cells[i] = std::move(cell);
    }
    return cells;
}

/// Nodes shared by neighbouring cells: points closer than `tolerance` become one node (the
/// same Voronoi vertex computed from two cells differs by rounding; a Voronoi edge shorter than
/// the tolerance collapses to a point in every cell that has it).
Tessellation weld(const std::vector<std::vector<Vec2>>& cells, double tolerance,
                  std::string source) {
    Tessellation tess;
    tess.source = std::move(source);
    detail::PointBuckets<2> grid(Vec2::Zero(), tolerance);
    const auto node_of = [&](const Vec2& p) {
        const int near =
            grid.find(p, [&](int n) { return (tess.nodes[n] - p).norm() < tolerance; });
        if (near >= 0) return near;
        grid.insert(p, static_cast<int>(tess.nodes.size()));
        tess.nodes.push_back(p);
        return static_cast<int>(tess.nodes.size()) - 1;
    };
    for (const std::vector<Vec2>& cell : cells) {
        std::vector<int> ids;
        for (const Vec2& p : cell) {
            const int n = node_of(p);
            if (ids.empty() || ids.back() != n) ids.push_back(n);
        }
        while (ids.size() > 1 && ids.back() == ids.front())
            ids.pop_back();
        if (ids.size() >= 3) tess.add_cell(ids);
    }
    return tess;
}

} // namespace

Outline rectangle_outline(double width, double height) {
    return {{{0, 0}, {width, 0}, {width, height}, {0, height}},
            std::nullopt,
            fmt::format("Voronoi rectangle {:g} m x {:g} m", width, height)};
}

Outline disc_outline(double radius, double segment_length) {
    const int n =
        std::max(24, static_cast<int>(std::ceil(2 * std::numbers::pi * radius / segment_length)));
    Outline o;
    for (int k = 0; k < n; ++k) {
        const double a = 2.0 * std::numbers::pi * k / n;
        o.boundary.emplace_back(radius * std::cos(a), radius * std::sin(a));
    }
    o.name = fmt::format("Voronoi disc of radius {:g} m", radius);
    return o;
}

Outline square_with_hole_outline(double side, double hole_radius) {
    const double h = side / 2;
    return {{{-h, -h}, {h, -h}, {h, h}, {-h, h}},
            Outline::Hole{{0, 0}, hole_radius},
            fmt::format("Voronoi square {:g} m with hole of radius {:g} m", side, hole_radius)};
}

Tessellation voronoi_tessellation(const Outline& o, const VoronoiSettings& s) {
    if (!(s.grain_size > 0.0))
        throw InputError(fmt::format("{}: the grain size must be > 0", o.name));
    if (!(s.size_spread >= 0.0 && s.size_spread < 0.9))
        throw InputError(fmt::format("{}: the size spread must be in [0, 0.9)", o.name));
    const double cell_area = std::numbers::pi * s.grain_size * s.grain_size / 4.0;
    const int count = static_cast<int>(std::lround(outline_area(o) / cell_area));
    if (count < 4)
        throw InputError(fmt::format(
            "{}: grain size {:g} m gives {} grains; it must be smaller than the outline", o.name,
            s.grain_size, count));
    std::vector<Vec2> seeds = throw_seeds(o, count, s);
    const double spacing = std::sqrt(outline_area(o) / count);
    std::vector<std::vector<Vec2>> cells = voronoi_cells(o, seeds, spacing);
    for (int it = 0; it < s.lloyd_iterations; ++it) {
        for (std::size_t i = 0; i < seeds.size(); ++i)
            if (polygon_area(cells[i]) > 0.0) seeds[i] = geometry::polygon_centroid(cells[i]);
        cells = voronoi_cells(o, seeds, spacing);
    }
    return weld(cells, 1e-4 * s.grain_size,
                fmt::format("{}, grain size {:g} m, spread {:g}, {} Lloyd iterations, seed {}",
                            o.name, s.grain_size, s.size_spread, s.lloyd_iterations, s.seed));
}

GrainSizeStatistics grain_size_statistics(const std::vector<double>& cell_areas) {
    GrainSizeStatistics st;
    std::vector<double> d;
    for (double a : cell_areas)
        d.push_back(std::sqrt(4.0 * a / std::numbers::pi));
    if (d.empty()) return st;
    std::sort(d.begin(), d.end());
    st.count = static_cast<int>(d.size());
    for (double x : d)
        st.mean += x / st.count;
    for (double x : d)
        st.stddev += (x - st.mean) * (x - st.mean) / st.count;
    st.stddev = std::sqrt(st.stddev);
    const auto quantile = [&](double q) {
        return d[static_cast<std::size_t>(std::floor(q * (st.count - 1) + 0.5))];
    };
    st.min = d.front(), st.max = d.back();
    st.d10 = quantile(0.1), st.d50 = quantile(0.5), st.d90 = quantile(0.9);
    return st;
}

} // namespace thermodem::specimen
