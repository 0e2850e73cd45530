#include "io/scenario.hpp"

#include "common/errors.hpp"
#include "dem/laws/law_table.hpp"
#include "io/plausibility.hpp"
#include "io/scenario_reader.hpp"

#include "common/strings.hpp"
#include "lbm/heat_lattice.hpp"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

namespace thermodem::io {

namespace {

double lbm_tau_min() {
    return lbm::kTauMin;
}
double lbm_tau_max() {
    return lbm::kTauMax;
}

using specimen::GroupSelector;
using specimen::Side;

Side parse_side(Section& s, const std::string& key) {
    const std::string v = s.choice(key, {"bottom", "top", "left", "right"});
    return v == "bottom" ? Side::bottom
           : v == "top"  ? Side::top
           : v == "left" ? Side::left
                         : Side::right;
}

void read_run(Section s, Scenario& sc, bool coupled) {
    const bool three_d = sc.specimen.dimension == 3;
    sc.time_step = s.optional_number("time_step_s", Bounds::positive());
    sc.time_step_fraction = s.number("time_step_fraction", 0.25, {0.0, 0.5, true, false});
    sc.allow_unsafe_time_step = s.boolean("allow_unsafe_time_step", false);
    // A coupled run ends with its thermal time, a [test] by its stop rules; `steps` then
    // only caps the DEM steps.
    sc.steps = coupled ? s.integer("steps", 2'000'000'000, 1, 2'000'000'000)
                       : s.integer("steps", 1, 2'000'000'000);
    sc.output_interval = s.integer("output_interval_steps", 100, 1, 2'000'000'000);
    sc.vtk_interval = s.integer("vtk_interval_steps", 0, 0, 2'000'000'000);
    sc.seed = s.integer("seed", 1, 0, 2'000'000'000);
    if (three_d && s.has("thickness_m"))
        s.fail("thickness_m", "a 3D specimen ([specimen] dimension = 3) has its own extent along "
                              "z; thickness_m belongs to 2D specimens");
    sc.thickness = three_d ? 1.0 : s.number("thickness_m", Bounds::positive());
    if (three_d && s.has("silence_warnings"))
        s.fail("silence_warnings", "3D runs give no plausibility warnings yet");
    sc.silenced_warnings = s.strings("silence_warnings");
    for (const std::string& key : sc.silenced_warnings)
        if (std::find(plausibility_keys().begin(), plausibility_keys().end(), key) ==
            plausibility_keys().end())
            s.fail("silence_warnings", fmt::format("'{}' names no warning (allowed: {})", key,
                                                   join(plausibility_keys(), ", ")));
    s.finish();
}

/// A path of the scenario file: relative ones are taken from the file's folder.
std::string relative_to_scenario(const std::string& file, const std::string& path) {
    if (std::filesystem::path(path).is_absolute()) return path;
    return (std::filesystem::path(file).parent_path() / path).string();
}

/// The cell size of a mesh (element_size_m) or of a Voronoi tessellation (grain_size_m, with
/// its size_spread, lloyd_iterations and seed, default sp.voronoi_seed); returns the key read.
const char* read_cell_size(Section& s, SpecimenSpec& sp) {
    const bool voronoi = sp.type == SpecimenType::voronoi;
    const char* size_key = voronoi ? "grain_size_m" : "element_size_m";
    sp.element_size = s.number(size_key, Bounds::positive());
    if (voronoi) {
        sp.grain_size = sp.element_size;
        sp.size_spread = s.number("size_spread", 0.0, {0.0, 0.9, false, true});
        sp.lloyd_iterations = static_cast<int>(s.integer("lloyd_iterations", 0, 0, 100));
        sp.voronoi_seed = s.integer("seed", sp.voronoi_seed, 0, 2'000'000'000);
    }
    return size_key;
}

/// The [specimen] of a 3D scenario: its tessellation and sizes (axis z; docs/scenario.md).
void read_specimen3(Section& s, SpecimenSpec& sp, const std::string& file) {
    if (sp.type == SpecimenType::square_grid || sp.type == SpecimenType::triangle_mesh)
        s.fail("type", fmt::format("'{}' makes 2D specimens; with dimension = 3 use cubic_grid, "
                                   "voronoi, tetrahedral_mesh or mesh_file",
                                   to_string(sp.type)));
    if (sp.type == SpecimenType::cubic_grid) {
        sp.nx = static_cast<int>(s.integer("nx", 1, 1000));
        sp.ny = static_cast<int>(s.integer("ny", 1, 1000));
        sp.nz = static_cast<int>(s.integer("nz", 1, 1000));
        sp.cell_size = s.number("cell_size_m", Bounds::positive());
        return;
    }
    if (sp.type == SpecimenType::mesh_file) {
        sp.mesh_path = relative_to_scenario(file, s.string("path"));
        return;
    }
    sp.shape = s.choice("shape", kSpecimenShapes);
    if (sp.shape == SpecimenShape::rectangle || sp.shape == SpecimenShape::square_with_hole)
        s.fail("shape", fmt::format("'{}' is a 2D outline; with dimension = 3 use box, cylinder, "
                                    "disc, box_with_hole or cylinder_with_hole",
                                    to_string(sp.shape)));
    const char* size_key = read_cell_size(s, sp);
    const bool box = sp.shape == SpecimenShape::box || sp.shape == SpecimenShape::box_with_hole;
    if (box) {
        sp.width = s.number("width_m", Bounds::positive());
        sp.depth = s.number("depth_m", Bounds::positive());
    } else {
        sp.radius = s.number("radius_m", Bounds::positive());
    }
    if (sp.shape == SpecimenShape::disc)
        sp.thickness = s.number("thickness_m", Bounds::positive());
    else
        sp.height = s.number("height_m", Bounds::positive());
    if (sp.shape == SpecimenShape::box_with_hole || sp.shape == SpecimenShape::cylinder_with_hole) {
        sp.hole_radius = s.number("hole_radius_m", Bounds::positive());
        const double half = box ? 0.5 * std::min(sp.width, sp.depth) : sp.radius;
        if (sp.hole_radius >= half)
            s.fail("hole_radius_m", fmt::format("must be < {:g} m (the {})", half,
                                                box ? "half of the smaller side" : "radius"));
    }
    const double smallest = box ? std::min({sp.width, sp.depth, sp.height})
                                : std::min(2 * sp.radius, std::max(sp.height, sp.thickness));
    if (sp.element_size > 0.5 * smallest)
        s.fail(size_key, fmt::format("must be smaller than half the specimen's smallest extent "
                                     "({:g} m)",
                                     smallest));
}

void read_specimen(Section s, Scenario& sc) {
    SpecimenSpec& sp = sc.specimen;
    sp.dimension = static_cast<int>(s.integer("dimension", 2, 2, 3));
    sp.type = s.choice("type", kSpecimenTypes);
    sp.voronoi_seed = sc.seed;
    if (sp.dimension == 3) {
        read_specimen3(s, sp, sc.file);
    } else if (sp.type == SpecimenType::tetrahedral_mesh || sp.type == SpecimenType::cubic_grid) {
        s.fail("type",
               fmt::format("'{}' makes 3D specimens: give dimension = 3", to_string(sp.type)));
    } else if (sp.type == SpecimenType::square_grid) {
        sp.nx = static_cast<int>(s.integer("nx", 1, 100000));
        sp.ny = static_cast<int>(s.integer("ny", 1, 100000));
        sp.cell_size = s.number("cell_size_m", Bounds::positive());
    } else if (sp.type == SpecimenType::triangle_mesh || sp.type == SpecimenType::voronoi) {
        sp.shape = s.choice("shape", kSpecimenShapes);
        if (sp.shape != SpecimenShape::rectangle && sp.shape != SpecimenShape::disc &&
            sp.shape != SpecimenShape::square_with_hole)
            s.fail("shape", fmt::format("'{}' is a 3D solid: give dimension = 3 (2D outlines: "
                                        "rectangle, disc, square_with_hole)",
                                        to_string(sp.shape)));
        const char* size_key = read_cell_size(s, sp);
        if (sp.shape == SpecimenShape::rectangle) {
            sp.width = s.number("width_m", Bounds::positive());
            sp.height = s.number("height_m", Bounds::positive());
        } else if (sp.shape == SpecimenShape::disc) {
            sp.radius = s.number("radius_m", Bounds::positive());
        } else {
            sp.side = s.number("side_m", Bounds::positive());
            sp.hole_radius = s.number("hole_radius_m", Bounds::positive());
            if (2.0 * sp.hole_radius >= sp.side)
                s.fail("hole_radius_m", fmt::format("must be < side_m / 2 = {:g}", sp.side / 2));
        }
        if (sp.element_size > 0.5 * std::max({sp.width, sp.height, sp.radius, sp.side}))
            s.fail(size_key, "must be smaller than half the specimen size");
    } else {
        sp.mesh_path = relative_to_scenario(sc.file, s.string("path"));
    }
    sp.sweep_radius = s.number("sweep_radius_m", Bounds::positive());
    if (sp.dimension == 3)
        for (const char* key : {"from_checkpoint", "material_fractions"})
            if (s.has(key))
                s.fail(key, "not available for 3D specimens yet (one material, a fresh specimen)");
    if (s.has("from_checkpoint"))
        sc.from_checkpoint = relative_to_scenario(sc.file, s.string("from_checkpoint"));
    sp.material = s.string("material", "");
    if (s.has("material_fractions")) {
        if (!sp.material.empty())
            s.fail("material_fractions", "give either material or material_fractions, not both");
        Section f = s.table("material_fractions");
        double sum = 0.0;
        for (const std::string& name : f.keys()) {
            const double x = f.number(name, {0.0, 1.0, true, false});
            sp.material_fractions.emplace_back(name, x);
            sum += x;
        }
        if (sp.material_fractions.empty())
            s.fail("material_fractions", "needs at least one name = fraction");
        if (std::abs(sum - 1.0) > 1e-6)
            s.fail("material_fractions", fmt::format("the fractions sum to {:g}, not 1", sum));
        f.finish();
    }
    s.finish();
}

/// A [[material]] table as the source a law reads its parameters from.
class MaterialParameters final : public dem::ParameterSource {
  public:
    explicit MaterialParameters(Section& s) : s_(s) {}
    double number(const std::string& key, const Bounds& bounds) override {
        return s_.number(key, bounds);
    }
    double number(const std::string& key, double fallback, const Bounds& bounds) override {
        return s_.number(key, fallback, bounds);
    }
    [[noreturn]] void fail(const std::string& key, const std::string& message) const override {
        s_.fail(key, message);
    }

  private:
    Section& s_;
};

/// A key the active law left unread but another law of the same kind reads: refused by naming
/// the laws that read it (a plain "unknown key" otherwise, by Section::finish).
template <class Entry>
void refuse_other_laws_keys(const Section& s, const std::vector<Entry>& laws,
                            const std::string& active, const char* kind) {
    for (const std::string& key : s.unread_keys()) {
        std::vector<std::string> readers;
        for (const Entry& law : laws) {
            const std::vector<std::string> keys = dem::parameter_keys(law.read);
            if (law.keyword != active && std::find(keys.begin(), keys.end(), key) != keys.end())
                readers.push_back(fmt::format("\"{}\"", law.keyword));
        }
        if (readers.empty()) continue;
        s.fail(key,
               fmt::format("only the {} law{} {} read{} this key; the {} law is \"{}\" (set "
                           "[mechanics] {}_law = {} or remove the key)",
                           kind, readers.size() > 1 ? "s" : "", join(readers, ", "),
                           readers.size() > 1 ? "" : "s", kind, active, kind, readers.front()));
    }
}

/// One [[material]]: its name, density and thermal constants, then the active contact and bond
/// laws read their own parameters from the same table.
dem::Material read_material(Section s, const Scenario& sc) {
    dem::Material m;
    m.name = s.string("name");
    m.density = s.number("density_kg_m3", Bounds::positive());
    MaterialParameters source(s);
    m.contact = dem::contact_law(sc.contact_law).read(source);
    m.bond = dem::bond_law(sc.bond_law).read(source);
    m.thermal_expansion = s.number("thermal_expansion_per_K", 0.0, {-1e-3, 1e-3, false, false});
    m.conductivity = s.number("conductivity_W_mK", 0.0, Bounds::positive());
    m.heat_capacity = s.number("heat_capacity_J_kgK", 0.0, Bounds::positive());
    refuse_other_laws_keys(s, dem::contact_laws(), sc.contact_law, "contact");
    refuse_other_laws_keys(s, dem::bond_laws(), sc.bond_law, "bond");
    s.finish();
    return m;
}

void read_mechanics(Section s, Scenario& sc) {
    std::vector<std::string> contact, bond;
    for (const auto& e : dem::contact_laws())
        contact.push_back(e.keyword);
    for (const auto& e : dem::bond_laws())
        bond.push_back(e.keyword);
    sc.contact_law = s.choice("contact_law", contact, contact.front());
    sc.bond_law = s.choice("bond_law", bond, bond.front());
    sc.local_damping = s.number("local_damping", 0.7, Bounds::fraction());
    sc.verlet_skin = s.number("verlet_skin_m", 0.0, Bounds::non_negative());
    if (s.has("bonded_contact") && sc.specimen.dimension != 3)
        s.fail("bonded_contact", "chooses how bonded sphero-polyhedra touch: 3D specimens only "
                                 "([specimen] dimension = 3)");
    sc.bonded_face_contact = s.choice("bonded_contact", {"face_quadrature", "feature_pairs"},
                                      "face_quadrature") == "face_quadrature";
    s.finish();
}

GroupSelector read_group(Section s, Scenario& sc) {
    GroupSelector g;
    g.name = s.string("name");
    if (s.has("material")) {
        const std::string m = s.string("material");
        bool found = false;
        for (const auto& mat : sc.materials)
            found |= mat.name == m;
        if (!found) s.fail("material", fmt::format("no [[material]] is named '{}'", m));
        sc.group_materials.emplace_back(g.name, m);
    }
    const std::string sel =
        s.choice("select", {"box", "band", "circle", "annulus", "physical_group", "all"});
    using Kind = GroupSelector::Kind;
    if (sel == "box") {
        g.kind = Kind::box;
        g.box_min = s.vec2("min_m");
        g.box_max = s.vec2("max_m");
        if ((g.box_max.array() < g.box_min.array()).any())
            s.fail("max_m", "must be >= min_m in x and y");
    } else if (sel == "band") {
        g.kind = Kind::band;
        g.side = parse_side(s, "side");
        g.width = s.number("width_m", Bounds::positive());
    } else if (sel == "circle") {
        g.kind = Kind::circle;
        g.center = s.vec2("center_m");
        g.outer_radius = s.number("radius_m", Bounds::positive());
    } else if (sel == "annulus") {
        g.kind = Kind::annulus;
        g.center = s.vec2("center_m");
        g.inner_radius = s.number("inner_radius_m", Bounds::non_negative());
        g.outer_radius = s.number("outer_radius_m", Bounds::positive());
        if (g.outer_radius <= g.inner_radius) s.fail("outer_radius_m", "must be > inner_radius_m");
    } else if (sel == "physical_group") {
        g.kind = Kind::physical_group;
        g.physical_group = s.string("physical_group");
    } else {
        g.kind = Kind::all;
    }
    s.finish();
    return g;
}

BoundarySpec read_boundary(Section s, const Scenario& sc) {
    BoundarySpec b;
    b.group = s.string("group");
    bool known = false;
    for (const auto& g : sc.groups)
        known |= g.name == b.group;
    if (!known) s.fail("group", fmt::format("no [[group]] is named '{}'", b.group));
    b.velocity_x = s.optional_number("velocity_x_m_s", Bounds::any());
    b.velocity_y = s.optional_number("velocity_y_m_s", Bounds::any());
    b.angular_velocity = s.optional_number("angular_velocity_rad_s", Bounds::any());
    if (!b.velocity_x && !b.velocity_y && !b.angular_velocity)
        s.fail("group", "a boundary must prescribe at least one of velocity_x_m_s, velocity_y_m_s, "
                        "angular_velocity_rad_s");
    s.finish();
    return b;
}

PlatenSpec read_platen(Section s) {
    PlatenSpec p;
    p.name = s.string("name");
    p.side = parse_side(s, "side");
    p.speed = s.number("speed_m_s", Bounds::any());
    p.normal_stiffness = s.optional_number("normal_stiffness_N_m", Bounds::positive());
    p.tangential_stiffness = s.optional_number("tangential_stiffness_N_m", Bounds::positive());
    p.friction = s.number("friction_coefficient", 0.0, Bounds::non_negative());
    s.finish();
    return p;
}

const std::vector<std::string> kSides = {"left", "right", "bottom", "top", "back", "front"};

ThermalConditionSpec read_condition(Section& s, bool allow_flux) {
    ThermalConditionSpec c;
    if (allow_flux)
        c.kind = s.choice("type", kConditionKinds);
    else // a void's wall: no flux condition
        c.kind = s.choice("type",
                          KeywordTable<ConditionKind, 2>{{kConditionKinds[0], kConditionKinds[1]}});
    if (c.kind == ConditionKind::fixed_temperature) {
        if (s.has("table_s_C")) {
            c.table = s.pairs("table_s_C");
            if (c.table.empty())
                s.fail("table_s_C", "needs at least one [time_s, temperature_C] pair");
            for (std::size_t i = 1; i < c.table.size(); ++i)
                if (!(c.table[i].first > c.table[i - 1].first))
                    s.fail("table_s_C", "times must increase");
        } else {
            s.pairs("table_s_C");
            c.value = s.number("temperature_C", {-273.15, 1e308, true, false});
            c.ramp = s.number("ramp_C_per_s", 0.0, Bounds::any());
        }
    } else if (c.kind == ConditionKind::fixed_flux) {
        c.value = s.number("flux_W_m2", Bounds::any());
    }
    s.finish();
    return c;
}

std::array<double, 3> read_point(Section& s, const std::string& key, int dim) {
    const std::vector<double> v = s.numbers(key);
    if (static_cast<int>(v.size()) != dim)
        s.fail(key,
               fmt::format("expected {} numbers (the lattice is {}D), got {}", dim, dim, v.size()));
    std::array<double, 3> out{0, 0, 0};
    for (int d = 0; d < dim; ++d)
        out[d] = v[d];
    return out;
}

ThermalSpec read_thermal(Section s, bool coupled) {
    ThermalSpec t;
    const std::string lattice = s.choice("lattice", {"D2Q5", "D3Q7"}, "D2Q5");
    t.dimension = lattice == "D2Q5" ? 2 : 3;
    if (coupled && t.dimension != 2)
        s.fail("lattice", "the grains are 2D sphero-polygons: a coupled run needs D2Q5");
    if (coupled && !s.has("size_m")) {
        s.numbers("size_m"); // the lattice covers the specimen's bounding box
    } else {
        t.size = read_point(s, "size_m", t.dimension);
        for (int d = 0; d < t.dimension; ++d)
            if (!(t.size[d] > 0)) s.fail("size_m", "every size must be > 0");
    }
    if (s.has("origin_m"))
        t.origin = read_point(s, "origin_m", t.dimension);
    else
        s.numbers("origin_m");
    t.spacing = s.number("spacing_m", Bounds::positive());
    for (int d = 0; d < t.dimension && t.size[0] > 0; ++d) {
        const double cells = t.size[d] / t.spacing;
        if (std::abs(cells - std::round(cells)) > 1e-6 * cells || std::round(cells) < 2)
            s.fail("spacing_m",
                   fmt::format("size_m[{}] = {:g} m is not a whole number (>= 2) of spacings "
                               "{:g} m",
                               d, t.size[d], t.spacing));
    }
    t.time_step = s.optional_number("time_step_s", Bounds::positive());
    t.tau = s.number("tau", 1.0, {lbm_tau_min(), lbm_tau_max(), false, false});
    t.end_time = s.number("end_time_s", Bounds::positive());
    t.history_interval = s.number("history_interval_s", t.end_time / 200.0, Bounds::positive());
    t.output_times = s.numbers("output_times_s");
    for (double x : t.output_times)
        if (!(x >= 0 && x <= t.end_time))
            s.fail("output_times_s", fmt::format("{:g} is outside [0, end_time_s]", x));
    t.initial_temperature = s.number("initial_temperature_C", {-273.15, 1e308, true, false});
    if (coupled) {
        for (const char* key : {"conductivity_W_mK", "density_kg_m3", "heat_capacity_J_kgK"})
            if (s.has(key))
                s.fail(key, "in a coupled scenario the grains' [[material]] tables give k, rho "
                            "and c_p (lattice cells take the material of the grain they lie in)");
    } else {
        t.conductivity = s.number("conductivity_W_mK", Bounds::positive());
        t.density = s.number("density_kg_m3", Bounds::positive());
        t.heat_capacity = s.number("heat_capacity_J_kgK", Bounds::positive());
    }
    const std::vector<std::string> sides(kSides.begin(), kSides.begin() + 2 * t.dimension);
    if (auto b = s.optional_table("boundary")) {
        for (std::size_t i = 0; i < kSides.size(); ++i) {
            const bool exists = static_cast<int>(i) < 2 * t.dimension;
            if (!b->has(kSides[i])) continue;
            if (!exists)
                b->fail(kSides[i], fmt::format("a {}D lattice has no side '{}'; allowed: {}",
                                               t.dimension, kSides[i], join(sides)));
            Section side = b->table(kSides[i]);
            t.sides[i] = read_condition(side, true);
        }
        b->finish(sides);
    }
    for (Section& r : s.tables("region")) {
        ThermalRegionSpec reg;
        reg.where = r.where("");
        reg.role = r.choice("role", kRegionRoles);
        reg.shape = r.choice("shape", kRegionShapes);
        if (reg.shape == RegionShape::circle) {
            reg.center = r.vec2("center_m");
            reg.radius = r.number("radius_m", Bounds::positive());
        } else {
            reg.box_min = r.vec2("min_m");
            reg.box_max = r.vec2("max_m");
        }
        if (reg.role == RegionRole::material) {
            reg.conductivity = r.number("conductivity_W_mK", Bounds::positive());
            reg.density = r.number("density_kg_m3", Bounds::positive());
            reg.heat_capacity = r.number("heat_capacity_J_kgK", Bounds::positive());
        } else {
            Section c = r.table("condition");
            reg.condition = read_condition(c, reg.role == RegionRole::void_space);
            if (reg.role == RegionRole::heater &&
                reg.condition.kind != ConditionKind::fixed_temperature)
                c.fail("type", "a heater must be fixed_temperature");
        }
        r.finish();
        t.regions.push_back(reg);
    }
    for (Section& p : s.tables("probe")) {
        ThermalProbeSpec probe;
        probe.name = p.string("name");
        probe.position = read_point(p, "position_m", t.dimension);
        p.finish();
        t.probes.push_back(probe);
    }
    if (auto c = s.optional_table("cracks")) {
        if (!coupled)
            s.fail("cracks", "a heat-only run has no grains and so no cracks; [thermal.cracks] "
                             "belongs to a coupled scenario");
        t.cracks.gap = c->choice("conduction", {"gap", "intact"}, "gap") == "gap";
        t.cracks.gap_conductivity = c->number("gap_conductivity_W_mK", 0.026, Bounds::positive());
        t.cracks.contact_conductance =
            c->optional_number("contact_conductance_W_m2K", Bounds::positive());
        c->finish();
    }
    t.report_flux = s.strings("report_flux");
    for (const std::string& side : t.report_flux)
        if (std::find(sides.begin(), sides.end(), side) == sides.end())
            s.fail("report_flux", fmt::format("'{}' is not a side of the {}D lattice; allowed: {}",
                                              side, t.dimension, join(sides)));
    s.finish();
    return t;
}

HeatingSpec read_heating(Section s) {
    HeatingSpec h;
    const Bounds above_zero_kelvin{-273.15, 1e308, true, false};
    h.initial_temperature = s.number("initial_temperature_C", above_zero_kelvin);
    h.final_temperature = s.number("final_temperature_C", above_zero_kelvin);
    h.duration = s.number("duration_s", 1.0, Bounds::positive());
    s.finish();
    return h;
}

CouplingSpec read_coupling(Section s) {
    CouplingSpec c;
    c.mode = s.choice("mode", kCouplingModes, CouplingMode::quasi_static);
    c.increments = static_cast<int>(s.integer("increments", 50, 1, 10'000'000));
    c.relax_tolerance = s.number("relax_tolerance", 1e-5, {0.0, 1.0, true, true});
    c.relax_max_steps = s.integer("relax_max_steps", 100000, 1, 2'000'000'000);
    c.relax_check_interval = s.integer("relax_check_interval_steps", 50, 1, 1'000'000);
    c.expansion_ramp_steps = s.integer("expansion_ramp_steps", 200, 0, 100'000'000);
    c.profile_bins = static_cast<int>(s.integer("profile_bins", 0, 0, 100000));
    c.density_scaling = s.boolean("density_scaling", false);
    c.expansion = coupling::expansion_model(
        s.choice("expansion", {"homothetic", "sweep_radius"}, "homothetic"));
    if (c.density_scaling && c.mode == CouplingMode::dynamic)
        throw InputError(fmt::format("{}: [coupling] density_scaling: only for mode "
                                     "\"quasi_static\" (it changes the dynamics, not the "
                                     "equilibria); remove it or use the quasi-static mode",
                                     s.file()));
    c.critical_crack_rate = s.number("critical_crack_rate_per_C", 1e-4, {0.0, 1.0, true, false});
    if (c.mode == CouplingMode::dynamic && s.has("max_subdivisions"))
        throw InputError(fmt::format("{}: [coupling] max_subdivisions: only for mode "
                                     "\"quasi_static\" (a dynamic run has no increments to "
                                     "halve); remove it or use the quasi-static mode",
                                     s.file()));
    c.max_subdivisions = static_cast<int>(s.integer("max_subdivisions", 3, 0, 20));
    s.finish();
    return c;
}

ModulusProbeSpec read_modulus_probe(Section s, const Scenario& sc) {
    ModulusProbeSpec p;
    p.moving_group = s.string("moving_group");
    const BoundarySpec* boundary = nullptr;
    for (const auto& b : sc.boundaries)
        if (b.group == p.moving_group) boundary = &b;
    p.axis = s.choice("axis", {"x", "y"}, "y") == "x" ? 0 : 1;
    if (!boundary || !(p.axis == 0 ? boundary->velocity_x : boundary->velocity_y))
        s.fail("moving_group",
               fmt::format("'{}' must be the group of a [[boundary]] that prescribes "
                           "velocity_{}_m_s (the probe moves those grains)",
                           p.moving_group, p.axis == 0 ? "x" : "y"));
    p.strain = s.number("strain", 1e-5, {0.0, 1e-3, true, false});
    s.finish();
    return p;
}

/// Every material of a conduction run needs k and c_p.
void check_thermal_materials(const Scenario& sc) {
    for (const auto& m : sc.materials)
        if (m.conductivity <= 0.0 || m.heat_capacity <= 0.0)
            throw InputError(fmt::format("{}: [[material]] {}: needs conductivity_W_mK and "
                                         "heat_capacity_J_kgK (the scenario has [thermal] heat "
                                         "conduction)",
                                         sc.file, m.name));
}

/// Quasi-static relaxation would move a moving platen during every relaxation.
void check_platens_at_rest(const Scenario& sc) {
    if (!sc.coupling || sc.coupling->mode != CouplingMode::quasi_static) return;
    for (const auto& p : sc.platens)
        if (p.speed != 0.0)
            throw InputError(fmt::format(
                "{}: [[platen]] {}: speed_m_s: a quasi-static coupled run needs platens at rest "
                "(speed_m_s = 0); use [coupling] mode = \"dynamic\" for moving platens",
                sc.file, p.name));
}

void check_material_fractions(const Scenario& sc) {
    for (const auto& [name, x] : sc.specimen.material_fractions) {
        bool found = false;
        for (const auto& m : sc.materials)
            found |= m.name == name;
        if (!found)
            throw InputError(
                fmt::format("{}: [specimen.material_fractions] {}: no [[material]] is named '{}'",
                            sc.file, name, name));
    }
}

dem::GuardSettings read_guard(Section s) {
    dem::GuardSettings g;
    g.enabled = s.boolean("enabled", true);
    g.check_interval = s.integer("check_interval_steps", 10, 1, 1'000'000'000);
    g.max_step_displacement =
        s.number("max_step_displacement_fraction", 0.1, {0.0, 1.0, true, false});
    g.max_overlap = s.number("max_overlap_fraction", 1.0, {0.0, 2.0, true, false});
    g.energy_growth = s.number("energy_growth_factor", 10.0, {1.0, 1e300, true, false});
    g.energy_growth_checks = static_cast<int>(s.integer("energy_growth_checks", 5, 1, 1000));
    s.finish();
    return g;
}

LabTestSpec read_lab_test(Section s, const Scenario& sc) {
    LabTestSpec t;
    t.type = s.choice("type", kLabTestTypes);
    t.strain_rate = s.number("strain_rate_per_s", 0.5, Bounds::positive());
    t.platen_friction = s.number("platen_friction_coefficient", 0.0, Bounds::non_negative());
    t.platen_normal_stiffness =
        s.optional_number("platen_normal_stiffness_N_m", Bounds::positive());
    t.stop_after_peak_fraction = s.number("stop_after_peak_fraction", 0.7, {0.0, 1.0, true, true});
    t.max_strain = s.number("max_strain", 0.02, {0.0, 0.5, true, false});
    t.seating_stress = s.number("seating_stress_Pa", 1e6, Bounds::non_negative());
    const SpecimenSpec& sp = sc.specimen;
    if (t.type == LabTestType::brazilian && sp.type != SpecimenType::mesh_file &&
        sp.shape != SpecimenShape::disc)
        s.fail("type", fmt::format("a Brazilian test needs a disc specimen ([specimen] shape = "
                                   "\"disc\"), not {}",
                                   sp.type == SpecimenType::square_grid ? "a square grid"
                                   : sp.type == SpecimenType::cubic_grid
                                       ? "a cubic grid"
                                       : fmt::format("shape \"{}\"", to_string(sp.shape))));
    s.finish();
    return t;
}

/// What a 3D scenario cannot hold yet: heat, boundary groups, free platens and [stop] (a 3D
/// run is a [test] or free motion; docs/model3d.md).
void check_three_d(const Scenario& sc, Section& top) {
    if (sc.specimen.dimension != 3) return;
    // (table, as the file writes it)
    static const std::pair<const char*, const char*> kTables[] = {
        {"thermal", "[thermal]"},   {"heating", "[heating]"},
        {"coupling", "[coupling]"}, {"modulus_probe", "[modulus_probe]"},
        {"group", "[[group]]"},     {"boundary", "[[boundary]]"},
        {"platen", "[[platen]]"},   {"stop", "[stop]"}};
    for (const auto& [table, written] : kTables)
        if (top.has(table))
            top.fail(written, "not available for 3D specimens yet ([specimen] dimension = 3 runs "
                              "a [test] or free motion with [run], [mechanics], [[material]], "
                              "[guard], [checkpoint] and [output])");
}

/// The dimension [specimen] asks for, read ahead of the tables whose keys depend on it
/// (read_specimen checks the key itself).
int specimen_dimension(const toml::table& root, const std::string& path) {
    const toml::table* spec = root["specimen"].as_table();
    if (!spec) return 2;
    return static_cast<int>(Section(*spec, path, "specimen").integer("dimension", 2, 2, 3));
}

/// [test] makes its own platens and stop rules and runs at room temperature.
void check_lab_test(const Scenario& sc, Section& top) {
    if (!sc.lab_test) return;
    const std::string why = "a [test] makes its own platens and stop rules; remove this table";
    if (!sc.platens.empty()) top.fail("[[platen]]", why);
    if (top.has("stop")) top.fail("[stop]", why);
    if (sc.coupling)
        top.fail("[test]", "a laboratory test cannot be combined with [thermal] or [heating] in "
                           "one run; heat (and cool) the specimen in [[stage]] tables before the "
                           "test's stage (docs/scenario.md, staged scenarios)");
}

} // namespace

std::uint64_t text_digest(std::string_view bytes) {
    std::uint64_t h = 1469598103934665603ULL;
    for (const char c : bytes) {
        h ^= static_cast<unsigned char>(c);
        h *= 1099511628211ULL;
    }
    return h;
}

Scenario load_scenario(const std::string& path) {
    const std::string bytes = read_toml_bytes(path);
    const toml::table root = parse_toml_text(bytes, path);
    if (root.contains("stage"))
        throw InputError(fmt::format("{}: [[stage]]: a staged scenario runs with `thermodem run`; "
                                     "this reader takes one stage (io::load_stages)",
                                     path));
    Scenario sc = read_scenario(root, path);
    sc.digest = text_digest(bytes);
    return sc;
}

Scenario read_scenario(const toml::table& root, const std::string& path) {
    Scenario sc;
    sc.file = path;
    Section top(root, path, "");
    const bool with_specimen = top.has("specimen");
    sc.specimen.dimension = specimen_dimension(root, path);
    if (with_specimen) check_three_d(sc, top);
    if (auto th = top.optional_table("thermal")) sc.thermal = read_thermal(*th, with_specimen);
    if (sc.thermal && !with_specimen) {
        sc.has_mechanics = false;
        top.finish();
        return sc;
    }
    if (auto h = top.optional_table("heating")) {
        if (sc.thermal)
            h->fail("initial_temperature_C",
                    "give either [thermal] (heat conduction) or [heating] (a prescribed uniform "
                    "temperature), not both");
        sc.heating = read_heating(*h);
    }
    if (auto c = top.optional_table("coupling")) {
        if (!sc.thermal && !sc.heating)
            c->fail("mode", "[coupling] needs [thermal] or [heating] to drive the temperature");
        sc.coupling = read_coupling(*c);
    } else if (sc.thermal || sc.heating) {
        sc.coupling = CouplingSpec{};
    }
    read_run(top.table("run"), sc, sc.coupling.has_value() || top.has("test"));
    // The laws first: each reads its own parameters from the [[material]] tables.
    if (auto m = top.optional_table("mechanics")) read_mechanics(*m, sc);
    for (Section& m : top.tables("material"))
        sc.materials.push_back(read_material(m, sc));
    if (sc.materials.empty())
        top.fail("[[material]]", "missing: define at least one [[material]] table");
    if (sc.thermal) check_thermal_materials(sc);
    for (std::size_t i = 0; i < sc.materials.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (sc.materials[i].name == sc.materials[j].name)
                top.fail("material",
                         fmt::format("two materials are named '{}'", sc.materials[i].name));
    {
        Section spec = top.table("specimen");
        read_specimen(spec, sc);
        check_material_fractions(sc);
        if (sc.specimen.material.empty()) sc.specimen.material = sc.materials.front().name;
        bool found = false;
        for (const auto& m : sc.materials)
            found |= m.name == sc.specimen.material;
        if (!found)
            throw InputError(fmt::format("{}: [specimen] material: no [[material]] is named '{}'",
                                         path, sc.specimen.material));
    }
    if (auto g = top.optional_table("guard")) sc.guard = read_guard(*g);
    for (Section& g : top.tables("group")) {
        sc.groups.push_back(read_group(g, sc));
        for (std::size_t j = 0; j + 1 < sc.groups.size(); ++j)
            if (sc.groups[j].name == sc.groups.back().name)
                g.fail("name", fmt::format("two groups are named '{}'", sc.groups.back().name));
    }
    for (Section& b : top.tables("boundary"))
        sc.boundaries.push_back(read_boundary(b, sc));
    for (Section& p : top.tables("platen"))
        sc.platens.push_back(read_platen(p));
    check_platens_at_rest(sc);
    if (auto t = top.optional_table("test")) {
        sc.lab_test = read_lab_test(*t, sc);
        check_lab_test(sc, top);
        sc.stop_after_peak_fraction = sc.lab_test->stop_after_peak_fraction;
        sc.stop_seating_stress = sc.lab_test->seating_stress;
        sc.stop_at_axial_strain = sc.lab_test->max_strain;
    }
    if (auto p = top.optional_table("modulus_probe")) {
        if (!sc.coupling)
            p->fail("moving_group", "the modulus probe belongs to a thermally coupled run "
                                    "([thermal] or [heating])");
        sc.modulus_probe = read_modulus_probe(*p, sc);
    }
    if (auto s = top.optional_table("stop")) {
        sc.stop_after_peak_fraction =
            s->optional_number("after_peak_stress_fraction", {0.0, 1.0, true, true});
        sc.stop_at_axial_strain = s->optional_number("axial_strain", Bounds::positive());
        if ((sc.stop_after_peak_fraction || sc.stop_at_axial_strain) && sc.platens.size() < 2)
            s->fail(sc.stop_after_peak_fraction ? "after_peak_stress_fraction" : "axial_strain",
                    "needs two [[platen]] tables (stress and strain are measured between them)");
        s->finish();
    }
    if (auto c = top.optional_table("checkpoint")) {
        sc.checkpoint_interval_steps = c->integer("interval_steps", 0, 0, 2'000'000'000);
        sc.checkpoint_interval_wall = c->number("interval_wall_s", 600.0, Bounds::non_negative());
        c->finish();
    }
    if (auto o = top.optional_table("output")) {
        sc.figures = o->boolean("figures", true);
        o->finish();
    }
    top.finish();
    return sc;
}

namespace {

/// Tables a [[stage]] may hold; each replaces the base scenario's table of that name ([run]:
/// its keys replace the base's keys one by one).
const std::vector<std::string> kStageTables = {"name",     "run",           "heating",   "thermal",
                                               "coupling", "test",          "boundary",  "platen",
                                               "stop",     "modulus_probe", "checkpoint"};
/// Base tables that belong into the stages.
const std::vector<std::string> kStageOnlyTables = {"heating", "thermal", "coupling",
                                                   "test",    "stop",    "modulus_probe"};

std::string stage_name(const toml::table& stage, const std::string& path, std::size_t i) {
    const std::optional<std::string> name = stage["name"].value<std::string>();
    const bool ok = name && !name->empty() && std::all_of(name->begin(), name->end(), [](char c) {
                        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
                    });
    if (!ok)
        throw InputError(fmt::format("{}: [stage[{}]] name: required, a folder name of letters, "
                                     "digits, '_' and '-' (e.g. \"heat\")",
                                     path, i));
    return *name;
}

/// The base scenario with one stage's tables in place.
toml::table stage_table(const toml::table& root, const toml::table& stage, const std::string& path,
                        std::size_t i) {
    toml::table merged = root;
    merged.erase("stage");
    for (const auto& [key, node] : stage) {
        const std::string k(key.str());
        if (std::find(kStageTables.begin(), kStageTables.end(), k) == kStageTables.end())
            throw InputError(fmt::format("{}: [stage[{}]] {}: not a stage table (allowed: {})",
                                         path, i, k, join(kStageTables, ", ")));
        if (k == "name") continue;
        if (k != "run") {
            merged.insert_or_assign(k, node);
            continue;
        }
        const toml::table* run = node.as_table();
        toml::table* base_run = merged["run"].as_table();
        if (!run || !base_run)
            throw InputError(fmt::format("{}: [stage[{}]] run: must be a table, with [run] in the "
                                         "base scenario",
                                         path, i));
        for (const auto& [rk, rv] : *run) {
            if (rk.str() == "seed" || rk.str() == "thickness_m")
                throw InputError(fmt::format("{}: [stage[{}].run] {}: the specimen is the same in "
                                             "every stage; set it in the base [run]",
                                             path, i, rk.str()));
            base_run->insert_or_assign(rk, rv);
        }
    }
    return merged;
}

} // namespace

namespace {

std::vector<Scenario> read_stages(const toml::table& root, const std::string& path) {
    const toml::array* stages = root["stage"].as_array();
    if (!root.contains("stage")) return {};
    if (!stages || stages->empty() || !stages->is_array_of_tables())
        throw InputError(fmt::format("{}: [[stage]]: give one [[stage]] table per stage", path));
    for (const std::string& k : kStageOnlyTables)
        if (root.contains(k))
            throw InputError(fmt::format("{}: [{}]: a staged scenario gives it in the [[stage]] "
                                         "that uses it",
                                         path, k));
    std::vector<Scenario> out;
    std::optional<double> uniform_temperature; // at the end of the stages so far
    for (std::size_t i = 0; i < stages->size(); ++i) {
        const toml::table& stage = *(*stages)[i].as_table();
        const std::string name = stage_name(stage, path, i);
        for (const Scenario& before : out)
            if (before.stage == name)
                throw InputError(
                    fmt::format("{}: [stage[{}]] name: two stages are named '{}'", path, i, name));
        toml::table merged = stage_table(root, stage, path, i);
        // a later stage starts from the temperature the stages before it left
        for (const char* table : {"heating", "thermal"}) {
            toml::table* t = merged[table].as_table();
            if (t && i > 0 && !t->contains("initial_temperature_C") && uniform_temperature)
                t->insert("initial_temperature_C", *uniform_temperature);
        }
        Scenario sc;
        try {
            sc = read_scenario(merged, path);
        } catch (const InputError& e) {
            throw InputError(fmt::format("stage '{}' ([stage[{}]]): {}", name, i, e.what()));
        }
        if (sc.specimen.dimension == 3)
            throw InputError(fmt::format("{}: [[stage]]: staged scenarios are not available for "
                                         "3D specimens yet",
                                         path));
        if (!sc.has_mechanics)
            throw InputError(fmt::format("{}: [specimen]: a staged scenario needs a specimen "
                                         "(its stages run on it)",
                                         path));
        if (i > 0) sc.from_checkpoint.reset(); // the run gives it the stage before's checkpoint
        sc.stage = name;
        sc.stage_index = static_cast<int>(i);
        if (sc.heating) uniform_temperature = sc.heating->final_temperature;
        if (sc.thermal) uniform_temperature.reset();
        out.push_back(std::move(sc));
    }
    return out;
}

} // namespace

std::vector<Scenario> load_stages(const std::string& path) {
    const std::string bytes = read_toml_bytes(path);
    std::vector<Scenario> stages = read_stages(parse_toml_text(bytes, path), path);
    for (Scenario& sc : stages)
        sc.digest = text_digest(bytes);
    return stages;
}

std::vector<Scenario> scenarios_from_toml(const std::string& text, const std::string& origin) {
    const toml::table root = parse_toml_text(text, origin);
    std::vector<Scenario> out;
    if (root.contains("stage"))
        out = read_stages(root, origin);
    else
        out.push_back(read_scenario(root, origin));
    for (Scenario& sc : out)
        sc.digest = text_digest(text);
    return out;
}

} // namespace thermodem::io
