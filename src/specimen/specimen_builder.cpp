#include "specimen/specimen_builder.hpp"

#include "geometry/sphero_polygon.hpp"
#include "specimen/z_order.hpp"

#include <fmt/format.h>

namespace thermodem::specimen {

namespace {

/// Cell order along a Z-order curve of the cell centres (the mean of each cell's vertices;
/// specimen/z_order.hpp), so that grains close in space are close in memory (the contact
/// kernel reads neighbours' vertices).
std::vector<int> spatial_order(const Tessellation& tess, const Vec2& lower, const Vec2& upper) {
    std::vector<Vec2> centres(tess.cell_count());
    for (int c = 0; c < tess.cell_count(); ++c) {
        Vec2 centre = Vec2::Zero();
        const std::vector<Vec2> poly = tess.cell_polygon(c);
        for (const Vec2& p : poly)
            centre += p / static_cast<double>(poly.size());
        centres[c] = centre;
    }
    return z_order<2>(centres, lower, upper);
}

} // namespace

Specimen build_specimen(const Tessellation& tess, double sweep_radius) {
    Specimen spec;
    spec.source = tess.source;
    spec.physical_groups = tess.groups;
    spec.lower = spec.upper = tess.nodes.empty() ? Vec2::Zero() : tess.nodes.front();
    for (const Vec2& p : tess.nodes) {
        spec.lower = spec.lower.cwiseMin(p);
        spec.upper = spec.upper.cwiseMax(p);
    }
    spec.grains.reserve(tess.cell_count());
    const std::vector<int> order = spatial_order(tess, spec.lower, spec.upper);
    std::vector<int> grain_of_cell(tess.cell_count());
    for (int g = 0; g < tess.cell_count(); ++g)
        grain_of_cell[order[g]] = g;
    for (const int c : order) {
        const std::string what = fmt::format("{}: cell {}", tess.source, c);
        const std::vector<Vec2> cell = geometry::checked_convex_cell(tess.cell_polygon(c), what);
        const std::vector<Vec2> core = geometry::erode(cell, sweep_radius, what);
        const geometry::MassProperties mp = geometry::sphero_polygon_mass(core, sweep_radius);
        GrainShape g;
        g.centroid = mp.centroid;
        for (const Vec2& v : core)
            g.core.push_back(v - mp.centroid);
        g.sweep_radius = sweep_radius;
        g.area = mp.area;
        g.polar_moment = mp.polar_moment;
        g.cell_area = geometry::signed_area(cell);
        g.characteristic_length = 2.0 * g.cell_area / geometry::perimeter(cell);
        g.physical_group = tess.cell_group[c];
        spec.grains.push_back(std::move(g));
    }
    for (const SharedEdge& e : shared_edges(tess))
        spec.bonds.push_back({grain_of_cell[e.cell_a], grain_of_cell[e.cell_b],
                              tess.nodes[e.node_0], tess.nodes[e.node_1]});
    sort_bonds_by_grains(spec.bonds);
    return spec;
}

} // namespace thermodem::specimen
