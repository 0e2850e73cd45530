#include "specimen/specimen_builder.hpp"

#include "geometry/sphero_polygon.hpp"

#include <fmt/format.h>

namespace thermodem::specimen {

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
    for (int c = 0; c < tess.cell_count(); ++c) {
        const std::string what = fmt::format("{}: cell {}", tess.source, c);
        const std::vector<Vec2> cell = geometry::checked_convex_cell(tess.cell_polygon(c), what);
        const std::vector<Vec2> core = geometry::erode(cell, sweep_radius, what);
        const geometry::MassProperties mp = geometry::sphero_polygon_mass(core, sweep_radius);
        GrainShape g;
        g.centroid = mp.centroid;
        for (const Vec2& v : core) g.core.push_back(v - mp.centroid);
        g.sweep_radius = sweep_radius;
        g.area = mp.area;
        g.polar_moment = mp.polar_moment;
        g.characteristic_length = 2.0 * geometry::signed_area(cell) / geometry::perimeter(cell);
        g.physical_group = tess.cell_group[c];
        spec.grains.push_back(std::move(g));
    }
    for (const SharedEdge& e : shared_edges(tess))
        spec.bonds.push_back({e.cell_a, e.cell_b, tess.nodes[e.node_0], tess.nodes[e.node_1]});
    return spec;
}

} // namespace thermodem::specimen
