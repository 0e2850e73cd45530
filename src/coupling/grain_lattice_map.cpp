#include "coupling/grain_lattice_map.hpp"

#include "geometry/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace thermodem::coupling {

namespace {

/// Range of cell indices along one axis whose centres may lie within [lo, hi].
std::pair<int, int> cell_range(double lo, double hi, double origin, double dx, int cells) {
    const int first = std::max(0, static_cast<int>(std::ceil((lo - origin) / dx - 0.5)));
    const int last = std::min(cells - 1, static_cast<int>(std::floor((hi - origin) / dx - 0.5)));
    return {first, last};
}

struct Box {
    Vec2 lo, hi;
};

Box grain_box(const dem::Grains& grains, int g, double margin) {
    Box b{Vec2::Constant(1e300), Vec2::Constant(-1e300)};
    for (int v = grains.vertex_begin[g]; v < grains.vertex_begin[g + 1]; ++v) {
        b.lo = b.lo.cwiseMin(grains.world_vertex[v]);
        b.hi = b.hi.cwiseMax(grains.world_vertex[v]);
    }
    const double m = grains.radius[g] + margin;
    b.lo.array() -= m;
    b.hi.array() += m;
    return b;
}

/// Calls f(cell, centre) for every lattice cell whose centre lies in the box.
template <class F> void for_cells_in(const Lattice2D& lattice, const Box& b, F f) {
    const double dx = lattice.spacing();
    const auto& o = lattice.origin();
    const auto [i0, i1] = cell_range(b.lo.x(), b.hi.x(), o[0], dx, lattice.cells()[0]);
    const auto [j0, j1] = cell_range(b.lo.y(), b.hi.y(), o[1], dx, lattice.cells()[1]);
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
            f(lattice.cell(i, j), Vec2(o[0] + (i + 0.5) * dx, o[1] + (j + 0.5) * dx));
}

} // namespace

double grain_surface_distance(const dem::Grains& grains, int g, const Vec2& p) {
    bool inside = true;
    double d2 = std::numeric_limits<double>::infinity();
    for (int v = grains.vertex_begin[g]; v < grains.vertex_begin[g + 1]; ++v) {
        const Vec2& a = grains.world_vertex[v];
        const Vec2& b = grains.world_vertex[grains.next_vertex(g, v)];
        inside = inside && cross(b - a, p - a) >= 0.0; // core vertices are counter-clockwise
        Vec2 closest;
        double s;
        d2 = std::min(d2, geometry::point_segment_squared(p, a, b, closest, s));
    }
    return (inside ? 0.0 : std::sqrt(d2)) - grains.radius[g];
}

std::vector<int> cell_owners(const dem::Grains& grains, const Lattice2D& lattice,
                             double tolerance) {
    std::vector<int> owner(lattice.cell_count(), -1);
    std::vector<double> best(lattice.cell_count(), std::numeric_limits<double>::infinity());
    for (int g = 0; g < grains.size(); ++g)
        for_cells_in(lattice, grain_box(grains, g, tolerance), [&](int c, const Vec2& x) {
            const double d = grain_surface_distance(grains, g, x);
            if (d <= tolerance && d < best[c]) best[c] = d, owner[c] = g;
        });
    return owner;
}

int project_temperatures(dem::Grains& grains, const Lattice2D& lattice) {
    const int n = grains.size();
    grains.temperature.resize(n);
    int interpolated = 0;
#pragma omp parallel for schedule(static) reduction(+ : interpolated)
    for (int g = 0; g < n; ++g) {
        double sum = 0.0;
        int count = 0;
        for_cells_in(lattice, grain_box(grains, g, 0.0), [&](int c, const Vec2& x) {
            if (lattice.is_void(c) || grain_surface_distance(grains, g, x) > 0.0) return;
            sum += lattice.temperature(c);
            ++count;
        });
        if (count > 0) {
            grains.temperature[g] = sum / count;
        } else {
            const Vec2& p = grains.position[g];
            grains.temperature[g] = lattice.temperature_at({p.x(), p.y(), 0.0});
            ++interpolated;
        }
    }
    return interpolated;
}

} // namespace thermodem::coupling
