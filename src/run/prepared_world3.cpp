#include "run/prepared_world3.hpp"

#include "common/errors.hpp"
#include "dem/time_step.hpp"
#include "specimen/gmsh_mesher3d.hpp"
#include "specimen/specimen_builder3d.hpp"
#include "specimen/square_grid.hpp"
#include "specimen/voronoi3d.hpp"

#include <cmath>
#include <fmt/format.h>

namespace thermodem::run {

namespace {

using io::SpecimenShape;
using io::SpecimenType;

specimen::Domain3D voronoi_domain(const io::SpecimenSpec& s) {
    // Prism faces on a circle no longer than a quarter grain, as the 2D disc's outline.
    const double segment = 0.25 * s.grain_size;
    switch (s.shape) {
    case SpecimenShape::box:
        return specimen::box_domain(s.width, s.depth, s.height);
    case SpecimenShape::cylinder:
        return specimen::cylinder_domain(s.radius, s.height, segment);
    case SpecimenShape::disc:
        return specimen::disc_domain(s.radius, s.thickness, segment);
    case SpecimenShape::box_with_hole:
        return specimen::box_with_borehole_domain(s.width, s.depth, s.height, s.hole_radius);
    default:
        return specimen::cylinder_with_borehole_domain(s.radius, s.height, s.hole_radius, segment);
    }
}

specimen::Tessellation3D mesh(const io::SpecimenSpec& s) {
    const double h = s.element_size;
    switch (s.shape) {
    case SpecimenShape::box:
        return specimen::mesh_box3d(s.width, s.depth, s.height, h);
    case SpecimenShape::cylinder:
        return specimen::mesh_cylinder3d(s.radius, s.height, h);
    case SpecimenShape::disc:
        return specimen::mesh_disc3d(s.radius, s.thickness, h);
    case SpecimenShape::box_with_hole:
        return specimen::mesh_box_with_borehole3d(s.width, s.depth, s.height, s.hole_radius, h);
    default:
        return specimen::mesh_cylinder_with_borehole3d(s.radius, s.height, s.hole_radius, h);
    }
}

specimen::Tessellation3D make_tessellation3(const io::SpecimenSpec& s) {
    switch (s.type) {
    case SpecimenType::cubic_grid:
        return specimen::cubic_grid(s.nx, s.ny, s.nz, s.cell_size);
    case SpecimenType::mesh_file:
        return specimen::read_msh3d(s.mesh_path);
    case SpecimenType::voronoi: {
        const specimen::VoronoiSettings v{s.grain_size, s.size_spread, s.lloyd_iterations,
                                          static_cast<std::uint64_t>(s.voronoi_seed)};
        return specimen::voronoi_tessellation3d(voronoi_domain(s), v);
    }
    default:
        return mesh(s);
    }
}

int material_index(const io::Scenario& sc, const std::string& name) {
    for (std::size_t i = 0; i < sc.materials.size(); ++i)
        if (sc.materials[i].name == name) return static_cast<int>(i);
    throw InputError(fmt::format("{}: no [[material]] is named '{}'", sc.file, name));
}

/// A [test] platen on the face of the specimen's box where `normal` (into the specimen) starts.
dem::Platen3 test_platen(const std::string& name, const Vec3& normal, const Vec3& point,
                         double speed, double loaded_area, const io::LabTestSpec& t) {
    dem::Platen3 p;
    p.name = name;
    p.normal = normal;
    p.point = point;
    p.velocity = speed * normal;
    p.surface = {t.platen_normal_stiffness, std::nullopt, t.platen_friction};
    p.loaded_area = loaded_area;
    return p;
}

/// The [test]'s two platens, each closing at strain_rate × loaded extent / 2. A compression's
/// platens load the mean cross-section V/H; a Brazilian test's the diametral plane D × t
/// (the platen stress is then F/(D t), as in 2D).
void add_test_platens(const io::Scenario& sc, PreparedWorld3& p, int material) {
    const io::LabTestSpec& t = *sc.lab_test;
    const Vec3 size = p.upper - p.lower;
    const bool brazilian = t.type == io::LabTestType::brazilian;
    if (brazilian && std::abs(size.x() - size.y()) > 0.05 * size.y())
        throw InputError(fmt::format("{}: [test] type: a Brazilian test needs a disc (axis z); the "
                                     "specimen is {:g} m along x and {:g} m along y",
                                     sc.file, size.x(), size.y()));
    const int axis = brazilian ? 1 : 2;
    const double extent = size[axis];
    const double area = brazilian ? size.x() * size.z() : p.specimen_volume / extent;
    const double speed = 0.5 * t.strain_rate * extent;
    Vec3 up = Vec3::Zero();
    up[axis] = 1.0;
    p.world->add_platen(test_platen("bottom", up, p.lower, speed, area, t), material);
    p.world->add_platen(test_platen("top", -up, p.upper, speed, area, t), material);
}

} // namespace

PreparedWorld3 prepare_world3(const io::Scenario& sc) {
    specimen::Specimen3 spec;
    try {
        spec = specimen::build_specimen3(make_tessellation3(sc.specimen), sc.specimen.sweep_radius);
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: [specimen]: {}", sc.file, e.what()));
    }
    const int material = material_index(sc, sc.specimen.material);
    dem::World3Config config;
    config.verlet_skin = sc.verlet_skin;
    config.local_damping = sc.local_damping;
    config.bonded_face_contact = sc.bonded_face_contact;
    config.contact_law = sc.contact_law;
    config.bond_law = sc.bond_law;
    config.guard = sc.guard;
    PreparedWorld3 p;
    p.world = std::make_unique<dem::World3>(spec, std::vector<int>(spec.grains.size(), material),
                                            sc.materials, config);
    p.specimen_source = spec.source;
    p.lower = spec.lower;
    p.upper = spec.upper;
    for (const specimen::GrainShape3& g : spec.grains) {
        p.cell_volume.push_back(g.cell_volume);
        p.specimen_volume += g.cell_volume;
    }
    p.grain_sizes = specimen::grain_size_statistics3d(p.cell_volume);
    if (sc.lab_test) add_test_platens(sc, p, material);

    p.critical_time_step = p.world->stable_time_step(1.0);
    const double limit = dem::kSafeTimeStepFraction * p.critical_time_step;
    double dt = sc.time_step_fraction * p.critical_time_step;
    if (sc.time_step) {
        if (*sc.time_step > limit && !sc.allow_unsafe_time_step)
            throw InputError(fmt::format("{}: [run] time_step_s: {:g} s exceeds the safe limit "
                                         "{:.4g} s ({} x the critical step {:.4g} s); use at "
                                         "most {:.4g} s or omit the key",
                                         sc.file, *sc.time_step, limit, dem::kSafeTimeStepFraction,
                                         p.critical_time_step, limit));
        dt = *sc.time_step;
    }
    p.world->set_time_step(dt);
    return p;
}

} // namespace thermodem::run
