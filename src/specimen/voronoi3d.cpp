#include "specimen/voronoi3d.hpp"

#include "common/errors.hpp"
#include "specimen/seed_placement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <voro++/voro++.hh>

namespace thermodem::specimen {

namespace {

/// voro++ face ids of the domain's planes: −10 − k (−1..−6 are the container's own walls).
constexpr int kFirstWallId = -10;

/// Distance from p to the borehole's axis.
double axis_distance(const Domain3D::Borehole& h, const Vec3& p) {
    return std::hypot(p.x() - h.axis.x(), p.y() - h.axis.y());
}

/// Depth of p inside the domain: its distance to the nearest wall (negative outside).
double depth(const Domain3D& d, const Vec3& p) {
    double depth = 1e300;
    for (const geometry::HalfSpace& h : d.planes)
        depth = std::min(depth, h.offset - h.normal.dot(p));
    if (d.borehole) depth = std::min(depth, axis_distance(*d.borehole, p) - d.borehole->radius);
    return depth;
}

/// Seeds by random sequential addition (seed_placement.hpp) in the bounding box, half a spacing
/// (times the seed's weight) from the walls.
std::vector<Vec3> throw_seeds(const Domain3D& d, int count, const VoronoiSettings& s) {
    // 0.7 (V/N)^⅓: a sphere fraction of 0.18, well below the jamming fraction of random
    // sequential addition (0.38, i.e. 0.90 (V/N)^⅓), so the seeds fill the domain evenly and the
    // insertion ends quickly.
    const double spacing = 0.7 * std::cbrt(d.volume / count);
    const auto too_near_wall = [&](const Vec3& p, double margin) { return depth(d, p) < margin; };
    return detail::throw_seeds<3>(d.lo, d.hi, spacing, count, s, too_near_wall, d.name);
}

/// The reflection of a seed across the plane tangent to the borehole at the seed's foot point;
/// none for a seed too far from the hole to shape its wall (the mirror would leave the hole).
std::optional<Vec3> mirror(const Domain3D::Borehole& h, const Vec3& p, double reach) {
    const double rho = axis_distance(h, p);
    if (rho <= h.radius || rho >= h.radius + reach || rho >= 2.0 * h.radius) return std::nullopt;
    const double f = (2.0 * h.radius - rho) / rho;
    return Vec3(h.axis.x() + f * (p.x() - h.axis.x()), h.axis.y() + f * (p.y() - h.axis.y()),
                p.z());
}

/// A seed's cell from voro++: the polyhedron (m) and voro++'s neighbour id of each face.
struct RawCell {
    geometry::ConvexPolyhedron polyhedron;
    std::vector<int> neighbours;
};

/// The domain scaled to O(1) for voro++: x' = (x − lo) / scale.
struct Scaling {
    Vec3 lo;
    double scale;
    Vec3 to_voro(const Vec3& x) const { return (x - lo) / scale; }
    Vec3 from_voro(const Vec3& x) const { return lo + scale * x; }
};

RawCell raw_cell(voro::voronoicell_neighbor& c, const Vec3& at, const Scaling& sc) {
    std::vector<double> xyz;
    std::vector<int> loops;
    RawCell raw;
    c.vertices(at.x(), at.y(), at.z(), xyz);
    c.face_vertices(loops);
    c.neighbors(raw.neighbours);
    geometry::ConvexPolyhedron& p = raw.polyhedron;
    for (std::size_t i = 0; i + 2 < xyz.size(); i += 3)
        p.vertices.push_back(sc.from_voro(Vec3(xyz[i], xyz[i + 1], xyz[i + 2])));
    for (std::size_t i = 0; i < loops.size(); i += loops[i] + 1)
        p.faces.emplace_back(loops.begin() + i + 1, loops.begin() + i + 1 + loops[i]);
    return raw;
}

/// voro++'s block grid: about 5 particles per block (its recommended density).
std::array<int, 3> block_counts(const Vec3& extent, std::size_t particles) {
    const double block = std::cbrt(5.0 * extent.prod() / static_cast<double>(particles));
    std::array<int, 3> n;
    for (int k = 0; k < 3; ++k)
        n[k] = std::clamp(static_cast<int>(std::ceil(extent[k] / block)), 1, 1000);
    return n;
}

/// Cuts a cell (of the seed at `at`, scaled) by the domain's planes, in voro++'s frame of the
/// cell's seed: {r : r·n ≤ offset − n·at}. This is voro++'s wall_plane, applied after the
/// neighbours rather than before them, where every cell would start as the whole domain (a
/// cylinder's 158 facets made the tessellation 3× slower). Same planes for every cell: the
/// cells still conform. False when nothing is left.
bool cut_by_planes(voro::voronoicell_neighbor& c, const Vec3& at, const Domain3D& d,
                   const Scaling& sc) {
    for (std::size_t k = 0; k < d.planes.size(); ++k) {
        const Vec3& n = d.planes[k].normal;
        const double offset = (d.planes[k].offset - n.dot(d.lo)) / sc.scale - n.dot(at);
        if (!c.nplane(n.x(), n.y(), n.z(), 2.0 * offset, kFirstWallId - static_cast<int>(k)))
            return false;
    }
    return true;
}

/// The Voronoi cell of every seed among seeds and mirror seeds, cut by the domain's planes.
std::vector<RawCell> voronoi_cells(const Domain3D& d, const std::vector<Vec3>& seeds,
                                   double spacing) {
    const Scaling sc{d.lo, (d.hi - d.lo).maxCoeff()};
    std::vector<Vec3> points;
    for (const Vec3& p : seeds)
        points.push_back(sc.to_voro(p));
    if (d.borehole)
        for (const Vec3& p : seeds)
            if (const auto m = mirror(*d.borehole, p, 3.0 * spacing))
                points.push_back(sc.to_voro(*m));
    // The container is a little larger than the domain, so that only the domain's planes cut.
    const Vec3 extent = sc.to_voro(d.hi), margin = Vec3::Constant(0.01);
    const Vec3 lo = -margin, hi = extent + margin;
    const std::array<int, 3> blocks = block_counts(hi - lo, points.size());
    voro::container con(lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z(), blocks[0], blocks[1],
                        blocks[2], false, false, false, 8);
    for (std::size_t i = 0; i < points.size(); ++i)
        con.put(static_cast<int>(i), points[i].x(), points[i].y(), points[i].z());

    std::vector<RawCell> cells(seeds.size());
    std::vector<char> done(seeds.size(), 0);
    voro::c_loop_all loop(con);
    voro::voronoicell_neighbor c;
    if (loop.start()) do {
            const int id = loop.pid();
            if (id >= static_cast<int>(seeds.size()) || !con.compute_cell(c, loop)) continue;
            Vec3 at;
            loop.pos(at.x(), at.y(), at.z());
            if (!cut_by_planes(c, at, d, sc)) continue;
            cells[id] = raw_cell(c, at, sc);
            done[id] = 1;
        } while (loop.inc());
    const auto missing = std::find(done.begin(), done.end(), 0);
    if (missing != done.end())
        throw InputError(fmt::format("{}: voro++ gave no cell for seed {} (outside the domain?)",
                                     d.name, missing - done.begin()));
    return cells;
}

/// The tessellation of the raw cells (convex by construction) with their faces turned
/// counter-clockwise seen from outside and voro++'s neighbour ids turned into cells or walls.
Tessellation3D assemble(const std::vector<RawCell>& raw, std::string source) {
    Tessellation3D t;
    t.source = std::move(source);
    const int n = static_cast<int>(raw.size());
    for (int i = 0; i < n; ++i) {
        geometry::ConvexPolyhedron cell = raw[i].polyhedron;
        geometry::orient_faces_outward(cell);
        cell.face_plane.assign(cell.faces.size(), -1);
        t.add_cell(std::move(cell));
        for (std::size_t f = 0; f < raw[i].neighbours.size(); ++f) {
            const int id = raw[i].neighbours[f];
            t.face_neighbor[i][f] = id >= n ? kHoleBoundary : id >= 0 ? id : kOuterBoundary;
        }
    }
    return t;
}

/// Cells must stay out of the borehole: the mirror seeds of the cells along its wall bound
/// them only when the hole is wide enough for the seeds around it to have mirrors (measured
/// with 20 seeds each: a cell entered the hole in 17 of 20 specimens at a = d/2, 3 at
/// a = 0.75 d, none from a = d to 3 d; a ≥ d is required, this check is the safety net).
void check_borehole(const Domain3D& d, const Tessellation3D& t, double grain_size) {
    const double a = d.borehole->radius;
    for (int c = 0; c < t.cell_count(); ++c)
        for (const Vec3& v : t.cells[c].vertices)
            if (axis_distance(*d.borehole, v) < a - 1e-9 * grain_size)
                throw InputError(fmt::format(
                    "{}: cell {} reaches {:.3g} m into the borehole (radius {:g} m, grain size "
                    "{:g} m); use a larger borehole or smaller grains",
                    d.name, c, a - axis_distance(*d.borehole, v), a, grain_size));
}

std::vector<geometry::HalfSpace> slab_planes(double z0, double z1) {
    return {{Vec3::UnitZ(), z1}, {-Vec3::UnitZ(), -z0}};
}

/// The regular prism of n sides around the z axis with its edges at radius R.
std::vector<geometry::HalfSpace> prism_planes(double radius, int n) {
    std::vector<geometry::HalfSpace> planes;
    for (int k = 0; k < n; ++k) {
        const double mid = 2.0 * std::numbers::pi * (k + 0.5) / n; // the face's normal angle
        planes.push_back(
            {Vec3(std::cos(mid), std::sin(mid), 0.0), radius * std::cos(std::numbers::pi / n)});
    }
    return planes;
}

Domain3D cylinder(double radius, double height, double segment_length, const std::string& what) {
    if (!(radius > 0.0 && height > 0.0 && segment_length > 0.0))
        throw InputError(fmt::format("{}: radius, height and segment length must be > 0", what));
    const int n =
        std::max(24, static_cast<int>(std::ceil(2.0 * std::numbers::pi * radius / segment_length)));
    Domain3D d;
    d.planes = prism_planes(radius, n);
    for (const geometry::HalfSpace& h : slab_planes(0.0, height))
        d.planes.push_back(h);
    d.lo = Vec3(-radius, -radius, 0.0);
    d.hi = Vec3(radius, radius, height);
    d.volume = 0.5 * n * radius * radius * std::sin(2.0 * std::numbers::pi / n) * height;
    d.name = fmt::format("{} ({}-sided prism)", what, n);
    return d;
}

void add_borehole(Domain3D& d, double hole_radius, double fits_in, const std::string& what) {
    if (!(hole_radius > 0.0 && 2.0 * hole_radius < fits_in))
        throw InputError(fmt::format("{}: the borehole radius must be in (0, {:g}) m, got {:g}",
                                     what, fits_in / 2, hole_radius));
    d.borehole = Domain3D::Borehole{Vec2::Zero(), hole_radius};
    d.volume -= std::numbers::pi * hole_radius * hole_radius * (d.hi.z() - d.lo.z());
    d.name += fmt::format(" with a borehole of radius {:g} m", hole_radius);
}

/// Lloyd's step: every seed to its cell's volume centroid.
void move_to_centroids(std::vector<Vec3>& seeds, const std::vector<RawCell>& cells) {
    for (std::size_t i = 0; i < seeds.size(); ++i)
        seeds[i] = geometry::sphero_polyhedron_mass(cells[i].polyhedron, 0.0).centroid;
}

} // namespace

Domain3D box_domain(double a, double b, double c) {
    const std::string name = fmt::format("Voronoi box {:g} m x {:g} m x {:g} m", a, b, c);
    if (!(a > 0.0 && b > 0.0 && c > 0.0)) throw InputError(name + ": the sides must be > 0");
    Domain3D d;
    d.planes = {{Vec3::UnitX(), a},    {-Vec3::UnitX(), 0.0}, {Vec3::UnitY(), b},
                {-Vec3::UnitY(), 0.0}, {Vec3::UnitZ(), c},    {-Vec3::UnitZ(), 0.0}};
    d.lo = Vec3::Zero();
    d.hi = Vec3(a, b, c);
    d.volume = a * b * c;
    d.name = name;
    return d;
}

Domain3D cylinder_domain(double radius, double height, double segment_length) {
    return cylinder(
        radius, height, segment_length,
        fmt::format("Voronoi cylinder of radius {:g} m, height {:g} m", radius, height));
}

Domain3D disc_domain(double radius, double thickness, double segment_length) {
    return cylinder(
        radius, thickness, segment_length,
        fmt::format("Voronoi disc of radius {:g} m, thickness {:g} m", radius, thickness));
}

Domain3D box_with_borehole_domain(double a, double b, double c, double hole_radius) {
    Domain3D d = box_domain(a, b, c);
    for (geometry::HalfSpace& h : d.planes) // centre the box on the z axis
        h.offset -= h.normal.dot(Vec3(a / 2, b / 2, 0.0));
    d.lo = Vec3(-a / 2, -b / 2, 0.0);
    d.hi = Vec3(a / 2, b / 2, c);
    add_borehole(d, hole_radius, std::min(a, b), d.name);
    return d;
}

Domain3D cylinder_with_borehole_domain(double radius, double height, double hole_radius,
                                       double segment_length) {
    Domain3D d = cylinder_domain(radius, height, segment_length);
    add_borehole(d, hole_radius, 2.0 * radius, d.name);
    return d;
}

Tessellation3D voronoi_tessellation3d(const Domain3D& d, const VoronoiSettings& s) {
    if (!(s.grain_size > 0.0))
        throw InputError(fmt::format("{}: the grain size must be > 0", d.name));
    if (!(s.size_spread >= 0.0 && s.size_spread < 0.9))
        throw InputError(fmt::format("{}: the size spread must be in [0, 0.9)", d.name));
    if (s.lloyd_iterations < 0)
        throw InputError(fmt::format("{}: the Lloyd iterations must be >= 0", d.name));
    const double cell_volume = std::numbers::pi * std::pow(s.grain_size, 3) / 6.0;
    const int count = static_cast<int>(std::lround(d.volume / cell_volume));
    if (count < 8)
        throw InputError(
            fmt::format("{}: grain size {:g} m gives {} grains; it must be smaller than the domain",
                        d.name, s.grain_size, count));
    if (d.borehole && d.borehole->radius < s.grain_size)
        throw InputError(fmt::format("{}: the borehole radius ({:g} m) must be at least the grain "
                                     "size ({:g} m): the mirror seeds that make its wall need the "
                                     "seeds within one radius of it",
                                     d.name, d.borehole->radius, s.grain_size));
    std::vector<Vec3> seeds = throw_seeds(d, count, s);
    const double spacing = std::cbrt(d.volume / count);
    std::vector<RawCell> cells = voronoi_cells(d, seeds, spacing);
    for (int it = 0; it < s.lloyd_iterations; ++it) {
        move_to_centroids(seeds, cells);
        cells = voronoi_cells(d, seeds, spacing);
    }
    Tessellation3D t = assemble(
        cells, fmt::format("{}, grain size {:g} m, spread {:g}, {} Lloyd iterations, seed {}",
                           d.name, s.grain_size, s.size_spread, s.lloyd_iterations, s.seed));
    if (d.borehole) check_borehole(d, t, s.grain_size);
    return t;
}

GrainSizeStatistics grain_size_statistics3d(const std::vector<double>& cell_volumes) {
    // The 2D statistics of the discs with the same diameters: A = π d²/4, d = (6V/π)^⅓.
    std::vector<double> areas;
    for (double v : cell_volumes)
        areas.push_back(std::numbers::pi / 4.0 * std::pow(6.0 * v / std::numbers::pi, 2.0 / 3.0));
    return grain_size_statistics(areas);
}

} // namespace thermodem::specimen
