#include "run/prepared_world.hpp"

#include "common/errors.hpp"
#include "dem/time_step.hpp"
#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "io/plausibility.hpp"
#include "measure/measurements.hpp"
#include "specimen/gmsh_mesher.hpp"
#include "specimen/material_assignment.hpp"
#include "specimen/square_grid.hpp"
#include "specimen/voronoi.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <optional>

namespace thermodem::run {

namespace {

specimen::Tessellation make_tessellation(const io::SpecimenSpec& s) {
    if (s.type == io::SpecimenType::square_grid)
        return specimen::square_grid(s.nx, s.ny, s.cell_size);
    if (s.type == io::SpecimenType::mesh_file) return specimen::read_msh(s.mesh_path);
    if (s.type == io::SpecimenType::voronoi) {
        const specimen::VoronoiSettings v{s.grain_size, s.size_spread, s.lloyd_iterations,
                                          static_cast<std::uint64_t>(s.voronoi_seed)};
        if (s.shape == io::SpecimenShape::rectangle)
            return specimen::voronoi_tessellation(specimen::rectangle_outline(s.width, s.height),
                                                  v);
        if (s.shape == io::SpecimenShape::disc)
            return specimen::voronoi_tessellation(
                specimen::disc_outline(s.radius, 0.25 * s.grain_size), v);
        return specimen::voronoi_tessellation(
            specimen::square_with_hole_outline(s.side, s.hole_radius), v);
    }
    if (s.shape == io::SpecimenShape::rectangle)
        return specimen::mesh_rectangle(s.width, s.height, s.element_size);
    if (s.shape == io::SpecimenShape::disc) return specimen::mesh_disc(s.radius, s.element_size);
    return specimen::mesh_square_with_hole(s.side, s.hole_radius, s.element_size);
}

int material_index(const io::Scenario& sc, const std::string& name) {
    for (std::size_t i = 0; i < sc.materials.size(); ++i)
        if (sc.materials[i].name == name) return static_cast<int>(i);
    throw InputError(fmt::format("{}: no [[material]] is named '{}'", sc.file, name));
}

/// The platen of a [[platen]] on its side of the specimen; the world gives it its contact
/// parameters (World::add_platen).
dem::Platen make_platen(const io::PlatenSpec& p, const specimen::Specimen& spec) {
    dem::Platen pl;
    pl.name = p.name;
    const Vec2 size = spec.upper - spec.lower;
    switch (p.side) {
    case specimen::Side::bottom:
        pl.normal = {0, 1}, pl.point = spec.lower, pl.loaded_length = size.x();
        break;
    case specimen::Side::top:
        pl.normal = {0, -1}, pl.point = spec.upper, pl.loaded_length = size.x();
        break;
    case specimen::Side::left:
        pl.normal = {1, 0}, pl.point = spec.lower, pl.loaded_length = size.y();
        break;
    case specimen::Side::right:
        pl.normal = {-1, 0}, pl.point = spec.upper, pl.loaded_length = size.y();
        break;
    }
    pl.velocity = p.speed * pl.normal;
    pl.surface = {p.normal_stiffness, p.tangential_stiffness, p.friction};
    return pl;
}

/// The two platens of a [test]: bottom and top, each closing at strain_rate × height / 2.
std::vector<dem::Platen> lab_test_platens(const io::Scenario& sc, const specimen::Specimen& spec) {
    const io::LabTestSpec& t = *sc.lab_test;
    const double height = spec.upper.y() - spec.lower.y();
    if (t.type == io::LabTestType::brazilian) {
        const double width = spec.upper.x() - spec.lower.x();
        if (std::abs(width - height) > 0.05 * height)
            throw InputError(fmt::format(
                "{}: [test] type: a Brazilian test needs a disc; the specimen is {:g} m wide and "
                "{:g} m high",
                sc.file, width, height));
    }
    std::vector<dem::Platen> platens;
    for (const specimen::Side side : {specimen::Side::bottom, specimen::Side::top}) {
        io::PlatenSpec p;
        p.name = side == specimen::Side::bottom ? "bottom" : "top";
        p.side = side;
        p.speed = 0.5 * t.strain_rate * height;
        p.normal_stiffness = t.platen_normal_stiffness;
        p.friction = t.platen_friction;
        platens.push_back(make_platen(p, spec));
    }
    return platens;
}

/// Runs f; an InputError it throws gains the scenario file and table as a prefix.
template <class F> auto in_context(const std::string& context, F f) {
    try {
        return f();
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", context, e.what()));
    }
}

} // namespace

/// Material of every grain: [specimen] material, or random draws by material_fractions
/// with [run] seed, then the materials of [[group]] tables in file order.
std::vector<int> grain_materials(const io::Scenario& sc, const specimen::Specimen& spec,
                                 const std::map<std::string, std::vector<int>>& groups) {
    std::vector<int> material;
    if (sc.specimen.material_fractions.empty()) {
        material.assign(spec.grains.size(), material_index(sc, sc.specimen.material));
    } else {
        std::vector<std::pair<int, double>> fractions;
        for (const auto& [name, x] : sc.specimen.material_fractions)
            fractions.emplace_back(material_index(sc, name), x);
        material = specimen::assign_by_fractions(spec, fractions, sc.seed);
    }
    for (const auto& [group, name] : sc.group_materials)
        for (int g : groups.at(group))
            material[g] = material_index(sc, name);
    return material;
}

std::string describe(const specimen::GrainSizeStatistics& g, const char* definition) {
    return fmt::format("grain size ({}): mean {:.4g} m, sd {:.4g} m ({:.1f}%), min {:.4g}, d10 "
                       "{:.4g}, d50 {:.4g}, d90 {:.4g}, max {:.4g} m",
                       definition, g.mean, g.stddev, 100 * g.stddev / g.mean, g.min, g.d10, g.d50,
                       g.d90, g.max);
}

nlohmann::json grain_size_json(const specimen::GrainSizeStatistics& g) {
    return {{"definition", "equivalent diameter sqrt(4 A / pi) of the tessellation cell"},
            {"count", g.count},
            {"mean_m", g.mean},
            {"stddev_m", g.stddev},
            {"min_m", g.min},
            {"d10_m", g.d10},
            {"d50_m", g.d50},
            {"d90_m", g.d90},
            {"max_m", g.max}};
}

void report_warnings(const PreparedWorld& prepared, io::RunOutput& out, RunObserver* observer) {
    for (const std::string& w : prepared.warnings) {
        out.log("warning: " + w);
        if (observer) observer->message(MessageLevel::warning, "warning: " + w);
    }
}

void add_warnings(nlohmann::json& summary, const PreparedWorld& prepared) {
    if (!prepared.warnings.empty()) summary["warnings"] = prepared.warnings;
}

std::string describe_specimen(const PreparedWorld& p) {
    const Vec2 size = p.upper - p.lower;
    std::string text = fmt::format("specimen {} ({:g} x {:g} m): {} grains, {} bonds; {}",
                                   p.specimen_source, size.x(), size.y(), p.world->grains().size(),
                                   p.world->bonds().size(), describe(p.grain_sizes));
    for (const std::string& w : p.warnings)
        text += "\n  warning: " + w;
    return text;
}

void add_inherited_summary(nlohmann::json& summary, const io::Scenario& sc,
                           const PreparedWorld& prepared) {
    if (!sc.stage.empty()) summary["stage"] = sc.stage;
    if (!sc.from_checkpoint) return;
    if (sc.stage_index > 0) // the stage before, by its folder (the run folder may move)
        summary["from_stage"] =
            std::filesystem::path(*sc.from_checkpoint).parent_path().filename().string();
    else
        summary["from_checkpoint"] = *sc.from_checkpoint;
    summary["bonds_broken_inherited"] = prepared.bonds_broken_inherited;
    if (!summary.contains("reference_temperature_C")) // a coupled run writes its own
        summary["reference_temperature_C"] = prepared.reference_temperature
                                                 ? nlohmann::json(*prepared.reference_temperature)
                                                 : nlohmann::json();
}

PreparedWorld prepare_world(const io::Scenario& sc) {
    const specimen::Specimen spec = in_context(sc.file + ": [specimen]", [&] {
        return specimen::build_specimen(make_tessellation(sc.specimen), sc.specimen.sweep_radius);
    });
    std::map<std::string, std::vector<int>> groups;
    for (std::size_t i = 0; i < sc.groups.size(); ++i)
        groups[sc.groups[i].name] = in_context(fmt::format("{}: [group[{}]]", sc.file, i), [&] {
            return specimen::select_grains(spec, sc.groups[i]);
        });
    const std::vector<int> grain_material = grain_materials(sc, spec, groups);
    const int material = material_index(sc, sc.specimen.material); // platens take its contact law
    dem::WorldConfig config;
    config.thickness = sc.thickness;
    config.verlet_skin = sc.verlet_skin;
    config.local_damping = sc.local_damping;
    config.contact_law = sc.contact_law;
    config.bond_law = sc.bond_law;
    config.guard = sc.guard;
    auto world = std::make_unique<dem::World>(spec, grain_material, sc.materials, config);

    for (const auto& b : sc.boundaries) {
        std::uint8_t mask = 0;
        if (b.velocity_x) mask |= dem::kPrescribeX;
        if (b.velocity_y) mask |= dem::kPrescribeY;
        if (b.angular_velocity) mask |= dem::kPrescribeRotation;
        const Vec2 v(b.velocity_x.value_or(0.0), b.velocity_y.value_or(0.0));
        for (int g : groups.at(b.group))
            world->prescribe(g, mask, v, b.angular_velocity.value_or(0.0));
    }
    std::optional<double> reference_temperature;
    specimen::Specimen extent = spec; // where the platens go: the specimen's box
    if (sc.from_checkpoint) {
        const io::InheritedSpecimen inherited = io::inherit_specimen(*sc.from_checkpoint, *world);
        if (std::isfinite(inherited.reference_temperature))
            reference_temperature = inherited.reference_temperature;
        std::tie(extent.lower, extent.upper) = measure::specimen_box(*world);
    }
    const long broken_before = world->bonds().size() - world->bonds_intact();
    for (const auto& p : sc.platens)
        world->add_platen(make_platen(p, extent), material);
    if (sc.lab_test)
        for (dem::Platen& p : lab_test_platens(sc, extent))
            world->add_platen(std::move(p), material);

    const dem::TimeStepEstimate crit = dem::critical_time_step(*world);
    const double limit = dem::kSafeTimeStepFraction * crit.critical;
    double dt = sc.time_step_fraction * crit.critical;
    if (sc.time_step) {
        if (*sc.time_step > limit && !sc.allow_unsafe_time_step)
            throw InputError(fmt::format(
                "{}: [run] time_step_s: {:g} s exceeds the safe limit {:.4g} s ({} x the critical "
                "step {:.4g} s set by grain {}); use at most {:.4g} s or omit the key",
                sc.file, *sc.time_step, limit, dem::kSafeTimeStepFraction, crit.critical,
                crit.grain, limit));
        dt = *sc.time_step;
    }
    world->set_time_step(dt);
    PreparedWorld prepared;
    prepared.world = std::move(world);
    prepared.specimen_source = spec.source;
    prepared.critical_time_step = crit.critical;
    prepared.critical_grain = crit.grain;
    prepared.groups = std::move(groups);
    prepared.lower = spec.lower; // the tessellation's box (the lattice covers it)
    prepared.upper = spec.upper;
    prepared.reference_temperature = reference_temperature;
    prepared.bonds_broken_inherited = broken_before;
    prepared.warnings = io::plausibility_warnings(sc, spec.lower, spec.upper);
    prepared.material_fractions =
        specimen::realised_fractions(spec, grain_material, static_cast<int>(sc.materials.size()));
    std::vector<double> cell_areas;
    for (const specimen::GrainShape& g : spec.grains)
        cell_areas.push_back(g.cell_area);
    prepared.grain_sizes = specimen::grain_size_statistics(cell_areas);
    return prepared;
}
io::RunOutput open_run_output(const io::Scenario& sc, const RunOptions& options) {
    if (options.resume)
        io::check_checkpoint(io::checkpoint_path(options.out_dir), sc.digest,
                             sc.specimen.dimension);
    return io::RunOutput(options.out_dir, options.resume, options.overwrite);
}

} // namespace thermodem::run
