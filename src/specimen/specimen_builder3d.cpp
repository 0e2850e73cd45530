#include "specimen/specimen_builder3d.hpp"

#include "common/errors.hpp"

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
    double total_volume = 0.0;
    spec.lower = Vec3::Constant(std::numeric_limits<double>::infinity());
    spec.upper = -spec.lower;
    for (int c = 0; c < tess.cell_count(); ++c) {
        const int group = c < static_cast<int>(tess.cell_group.size()) ? tess.cell_group[c] : -1;
        spec.grains.push_back(grain_from_cell(tess.cells[c], sweep_radius, group,
                                              fmt::format("{}: cell {}", tess.source, c)));
        total_volume += spec.grains.back().cell_volume;
        for (const Vec3& v : tess.cells[c].vertices) {
            spec.lower = spec.lower.cwiseMin(v);
            spec.upper = spec.upper.cwiseMax(v);
        }
    }
    const double mean_volume = total_volume / std::max(1, tess.cell_count());
    const double min_area = 1e-9 * std::pow(mean_volume, 2.0 / 3.0);
    for (const SharedFace3D& f : shared_faces(tess))
        if (f.area > min_area) spec.bonds.push_back({f.cell_a, f.cell_b, f.polygon, f.normal});
    return spec;
}

} // namespace thermodem::specimen
