#include "specimen/specimen_builder3d.hpp"

#include "common/errors.hpp"
#include "specimen/z_order.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace thermodem::specimen {

namespace {

GrainShape3 grain_from_cell(const geometry::ConvexPolyhedron& cell, double r, int group,
                            const std::string& what) {
    const geometry::ConvexPolyhedron checked = geometry::checked_convex_polyhedron(cell, what);
    geometry::ConvexPolyhedron core = geometry::erode(checked, r, what);
    const geometry::MassProperties3 mp = geometry::sphero_polyhedron_mass(core, r);
    const geometry::PrincipalInertia principal = geometry::principal_inertia(mp.inertia);
    GrainShape3 g;
    g.centroid = mp.centroid;
    g.orientation = Eigen::Quaterniond(principal.axes);
    for (Vec3& v : core.vertices)
        v = principal.axes.transpose() * (v - mp.centroid);
    g.core = std::move(core);
    g.sweep_radius = r;
    g.volume = mp.volume;
    g.principal_moments = principal.moments;
    g.cell_volume = geometry::volume(checked);
    g.characteristic_length = 3.0 * g.cell_volume / geometry::surface_area(checked);
    g.physical_group = group;
    return g;
}

} // namespace

Specimen3 build_specimen3(const Tessellation3D& tess, double sweep_radius) {
    if (!(sweep_radius > 0.0))
        throw InputError(fmt::format("{}: sweep radius must be > 0", tess.source));
    Specimen3 spec;
    spec.source = tess.source;
    spec.physical_groups = tess.groups;
    spec.lower = Vec3::Constant(std::numeric_limits<double>::infinity());
    spec.upper = -spec.lower;
    std::vector<Vec3> centres(tess.cell_count(), Vec3::Zero());
    for (int c = 0; c < tess.cell_count(); ++c) {
        for (const Vec3& v : tess.cells[c].vertices) {
            spec.lower = spec.lower.cwiseMin(v);
            spec.upper = spec.upper.cwiseMax(v);
            centres[c] += v;
        }
        centres[c] /= static_cast<double>(std::max<std::size_t>(1, tess.cells[c].vertices.size()));
    }
    const std::vector<int> order = z_order<3>(centres, spec.lower, spec.upper);
    std::vector<int> grain_of_cell(tess.cell_count());
    double total_volume = 0.0;
    for (int g = 0; g < tess.cell_count(); ++g) {
        const int c = order[g];
        grain_of_cell[c] = g;
        const int group = c < static_cast<int>(tess.cell_group.size()) ? tess.cell_group[c] : -1;
        spec.grains.push_back(grain_from_cell(tess.cells[c], sweep_radius, group,
                                              fmt::format("{}: cell {}", tess.source, c)));
        total_volume += spec.grains.back().cell_volume;
    }
    const double mean_volume = total_volume / std::max(1, tess.cell_count());
    const double min_area = 1e-9 * std::pow(mean_volume, 2.0 / 3.0);
    for (const SharedFace3D& f : shared_faces(tess))
        if (f.area > min_area)
            spec.bonds.push_back(
                {grain_of_cell[f.cell_a], grain_of_cell[f.cell_b], f.polygon, f.normal});
    sort_bonds_by_grains(spec.bonds);
    return spec;
}

} // namespace thermodem::specimen
