// The scenario: everything a run needs, read from a TOML file with named keys in SI units.
// docs/scenario.md documents every key. load_scenario() validates the whole file (types,
// ranges, unknown keys, references between tables) before anything runs.
#pragma once

#include "common/keywords.hpp"
#include "coupling/expansion_model.hpp"
#include "dem/guard.hpp"
#include "dem/material.hpp"
#include "specimen/grain_groups.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

namespace thermodem::io {

// The keywords of the scenario's choices, each parsed once into its enum (common/keywords.hpp).
enum class SpecimenType {
    square_grid,
    triangle_mesh,
    voronoi,
    mesh_file,
    tetrahedral_mesh,
    cubic_grid
};
/// 2D: rectangle, disc, square_with_hole; 3D ([specimen] dimension = 3): box, cylinder, disc,
/// box_with_hole, cylinder_with_hole (axis z).
enum class SpecimenShape {
    rectangle,
    disc,
    square_with_hole,
    box,
    cylinder,
    box_with_hole,
    cylinder_with_hole
};
enum class ConditionKind { insulated, fixed_temperature, fixed_flux };
enum class RegionRole { material, void_space, heater };
enum class RegionShape { circle, box };
enum class CouplingMode { quasi_static, dynamic };
enum class LabTestType { uniaxial_compression, brazilian };

inline constexpr KeywordTable<SpecimenType, 6> kSpecimenTypes = {{
    {SpecimenType::square_grid, "square_grid"},
    {SpecimenType::triangle_mesh, "triangle_mesh"},
    {SpecimenType::voronoi, "voronoi"},
    {SpecimenType::mesh_file, "mesh_file"},
    {SpecimenType::tetrahedral_mesh, "tetrahedral_mesh"},
    {SpecimenType::cubic_grid, "cubic_grid"},
}};
inline constexpr KeywordTable<SpecimenShape, 7> kSpecimenShapes = {{
    {SpecimenShape::rectangle, "rectangle"},
    {SpecimenShape::disc, "disc"},
    {SpecimenShape::square_with_hole, "square_with_hole"},
    {SpecimenShape::box, "box"},
    {SpecimenShape::cylinder, "cylinder"},
    {SpecimenShape::box_with_hole, "box_with_hole"},
    {SpecimenShape::cylinder_with_hole, "cylinder_with_hole"},
}};
inline constexpr KeywordTable<ConditionKind, 3> kConditionKinds = {{
    {ConditionKind::insulated, "insulated"},
    {ConditionKind::fixed_temperature, "fixed_temperature"},
    {ConditionKind::fixed_flux, "fixed_flux"},
}};
inline constexpr KeywordTable<RegionRole, 3> kRegionRoles = {{
    {RegionRole::material, "material"},
    {RegionRole::void_space, "void"},
    {RegionRole::heater, "heater"},
}};
inline constexpr KeywordTable<RegionShape, 2> kRegionShapes = {{
    {RegionShape::circle, "circle"},
    {RegionShape::box, "box"},
}};
inline constexpr KeywordTable<CouplingMode, 2> kCouplingModes = {{
    {CouplingMode::quasi_static, "quasi_static"},
    {CouplingMode::dynamic, "dynamic"},
}};
inline constexpr KeywordTable<LabTestType, 2> kLabTestTypes = {{
    {LabTestType::uniaxial_compression, "uniaxial_compression"},
    {LabTestType::brazilian, "brazilian"},
}};
inline std::string_view to_string(SpecimenType v) {
    return keyword_of(kSpecimenTypes, v);
}
inline std::string_view to_string(SpecimenShape v) {
    return keyword_of(kSpecimenShapes, v);
}
inline std::string_view to_string(ConditionKind v) {
    return keyword_of(kConditionKinds, v);
}
inline std::string_view to_string(RegionRole v) {
    return keyword_of(kRegionRoles, v);
}
inline std::string_view to_string(RegionShape v) {
    return keyword_of(kRegionShapes, v);
}
inline std::string_view to_string(CouplingMode v) {
    return keyword_of(kCouplingModes, v);
}
inline std::string_view to_string(LabTestType v) {
    return keyword_of(kLabTestTypes, v);
}

struct SpecimenSpec {
    /// 2 (grains are sphero-polygons of thickness [run] thickness_m) or 3 (sphero-polyhedra)
    int dimension = 2;
    SpecimenType type = SpecimenType::square_grid;
    /// triangle_mesh, voronoi: the outline (square grids and mesh files: rectangle, unused)
    SpecimenShape shape = SpecimenShape::rectangle;
    double width = 0, height = 0, radius = 0, side = 0, hole_radius = 0, element_size = 0;
    double depth = 0;       ///< 3D box: extent along y (width along x, height along z) (m)
    double thickness = 0;   ///< 3D disc: extent along its axis z (m)
    double grain_size = 0;  ///< voronoi: target mean equivalent diameter (m)
    double size_spread = 0; ///< voronoi: relative spread of the seed spacing
    int lloyd_iterations = 0;
    long voronoi_seed = 1; ///< voronoi: seeds of the cells (default [run] seed)
    int nx = 0, ny = 0, nz = 0;
    double cell_size = 0;
    std::string mesh_path; ///< mesh_file: resolved against the scenario's folder
    double sweep_radius = 0;
    std::string material;
    /// (material name, volume fraction) when grains are drawn at random ([run] seed); empty:
    /// every grain has `material`.
    std::vector<std::pair<std::string, double>> material_fractions;
};

struct BoundarySpec {
    std::string group;
    std::optional<double> velocity_x, velocity_y, angular_velocity;
};

struct PlatenSpec {
    std::string name;
    specimen::Side side = specimen::Side::top;
    double speed = 0; ///< toward the specimen (m/s)
    std::optional<double> normal_stiffness, tangential_stiffness;
    double friction = 0;
};

/// A thermal condition on a lattice side or a region: insulated, fixed temperature
/// (constant, ramp or table) or fixed heat flux.
struct ThermalConditionSpec {
    ConditionKind kind = ConditionKind::insulated;
    double value = 0;                             ///< °C or W/m²
    double ramp = 0;                              ///< °C/s (fixed_temperature)
    std::vector<std::pair<double, double>> table; ///< (s, °C), when given
};

struct ThermalRegionSpec {
    RegionRole role = RegionRole::material;
    RegionShape shape = RegionShape::circle;
    Vec2 center{0, 0};
    double radius = 0;
    Vec2 box_min{0, 0}, box_max{0, 0};
    double conductivity = 0, density = 0, heat_capacity = 0; ///< role material
    ThermalConditionSpec condition;                          ///< role void (its wall) / heater
    std::string where;                                       ///< for messages
};

struct ThermalProbeSpec {
    std::string name;
    std::array<double, 3> position{0, 0, 0};
};

/// [thermal.cracks]: heat across open cracks (coupling/crack_conduction.hpp).
struct CrackConductionSpec {
    bool gap = true; ///< "gap": broken bonds resist conduction; "intact": they do not
    double gap_conductivity = 0.026;           ///< k_gap (W/mK), air
    std::optional<double> contact_conductance; ///< h_c (W/m²K) of a closed crack; absent: intact
};

struct ThermalSpec {
    int dimension = 2;
    std::array<double, 3> size{0, 0, 0}; ///< zeros in a coupled scenario: the specimen's box
    std::array<double, 3> origin{0, 0, 0};
    double spacing = 0;
    std::optional<double> time_step;
    double tau = 1.0;
    double end_time = 0;
    double history_interval = 0;
    std::vector<double> output_times;
    double initial_temperature = 0;
    double conductivity = 0, density = 0, heat_capacity = 0; ///< heat-only runs; coupled runs
                                                             ///< take them from the grains
    std::array<ThermalConditionSpec, 6> sides; ///< left, right, bottom, top, back, front
    std::vector<ThermalRegionSpec> regions;
    std::vector<ThermalProbeSpec> probes;
    std::vector<std::string> report_flux; ///< side names
    CrackConductionSpec cracks;           ///< coupled runs only
};

/// [heating]: a prescribed uniform temperature of every grain, changing linearly from the
/// initial to the final value over the duration (no heat conduction).
struct HeatingSpec {
    double initial_temperature = 0; ///< T0 (°C), the stress-free reference
    double final_temperature = 0;   ///< (°C)
    double duration = 1.0;          ///< (s); in quasi-static runs only a parameter of the path
};

/// [coupling]: how the mechanics follows the temperature.
struct CouplingSpec {
    CouplingMode mode = CouplingMode::quasi_static;
    int increments = 50;               ///< quasi-static: thermal increments over the run
    double relax_tolerance = 1e-5;     ///< equilibrium when the force ratio is below this
    long relax_max_steps = 100000;     ///< cap of DEM steps per increment (warning when hit)
    long relax_check_interval = 50;    ///< DEM steps between equilibrium checks
    long expansion_ramp_steps = 200;   ///< DEM steps over which an increment's growth is applied
    int profile_bins = 0;              ///< bins along x of profiles.csv; 0: one per grain size
    double critical_crack_rate = 1e-4; ///< borehole runs: take-off crack rate, bonds per °C ÷ bonds
    /// quasi-static: an increment that breaks bonds is redone as two halves, at most this many
    /// times over (its smallest part is 2^-max_subdivisions of it)
    int max_subdivisions = 3;
    bool density_scaling = false; ///< quasi-static: dem::scale_density_to_median_step
    /// How a grain grows with its temperature (coupling/thermal_expansion.hpp)
    coupling::ExpansionModel expansion = coupling::ExpansionModel::homothetic;
};

/// [modulus_probe]: before heating, compress the specimen elastically by moving one boundary
/// group and measure Young's modulus on the same specimen (for σ = α ΔT E).
struct ModulusProbeSpec {
    std::string moving_group;
    int axis = 1;         ///< 0 = x, 1 = y
    double strain = 1e-5; ///< imposed compressive strain
};

/// [test]: a standard laboratory test at room temperature. Its two platens (bottom and top,
/// both moving toward the centre) and its stop rules are made from this table.
struct LabTestSpec {
    LabTestType type = LabTestType::uniaxial_compression;
    double strain_rate = 0.5;     ///< closing speed of the platens / specimen height (1/s)
    double platen_friction = 0.0; ///< μ between platens and grains
    std::optional<double> platen_normal_stiffness; ///< (N/m); absent: the material's K_n
    double stop_after_peak_fraction = 0.7; ///< stop once the load fell below this × its peak
    /// the post-peak stop counts only peaks above this (Pa): the small load peaks of a damaged
    /// specimen's loose grains while the platens seat are not its strength
    double seating_stress = 1e6;
    double max_strain = 0.02; ///< stop at this closing strain in any case
};

struct Scenario {
    std::string file; ///< the scenario file (or, for TOML text, where it stands for one)
    /// FNV-1a digest of the TOML bytes (file or text): a checkpoint resumes only the same one.
    std::uint64_t digest = 0;
    /// A stage of a staged scenario ([[stage]]): its name and place; empty / -1 otherwise.
    std::string stage;
    int stage_index = -1;
    /// [specimen] from_checkpoint (resolved), or, for a later stage, the checkpoint of the
    /// stage before it (set by the staged run): the run starts from that specimen.
    std::optional<std::string> from_checkpoint;
    std::optional<ThermalSpec>
        thermal;               ///< [thermal]; a scenario with only this runs the heat solver alone
    bool has_mechanics = true; ///< false for a thermal-only scenario
    std::optional<HeatingSpec> heating;   ///< [heating]
    std::optional<CouplingSpec> coupling; ///< set when [thermal] or [heating] drives grains
    std::optional<ModulusProbeSpec> modulus_probe;
    std::optional<LabTestSpec> lab_test; ///< [test]
    // [run]
    std::optional<double> time_step; ///< absent: a safe fraction of the critical step
    double time_step_fraction = 0.25;
    bool allow_unsafe_time_step = false; ///< skip the Δt ≤ 0.5 Δt_crit check (guard tests)
    dem::GuardSettings guard;            ///< [guard]
    long steps = 0;
    long output_interval = 100;
    long vtk_interval = 0;
    long seed = 1;
    double thickness = 1.0;
    std::vector<std::string> silenced_warnings; ///< [run] silence_warnings (io/plausibility)
    // [specimen], [[material]]
    SpecimenSpec specimen;
    std::vector<dem::Material> materials;
    // [mechanics]
    std::string contact_law = "linear_spring";
    std::string bond_law = "strain_threshold";
    double local_damping = 0.7;
    double verlet_skin = 0.0;
    /// [mechanics] bonded_contact (3D): intact bonds' grains touch at the bond's quadrature
    /// points ("face_quadrature", true) or by the feature-pair search ("feature_pairs")
    bool bonded_face_contact = true;
    // [[group]], [[boundary]], [[platen]]
    std::vector<specimen::GroupSelector> groups;
    std::vector<std::pair<std::string, std::string>> group_materials; ///< (group, material)
    std::vector<BoundarySpec> boundaries;
    std::vector<PlatenSpec> platens;
    // [stop]
    std::optional<double> stop_after_peak_fraction;
    std::optional<double> stop_at_axial_strain;
    double stop_seating_stress = 0.0; ///< [test] seating_stress_Pa (0 for [stop])
    // [output]
    bool figures = true;
    // [checkpoint]
    long checkpoint_interval_steps = 0;      ///< 0: none by step count
    double checkpoint_interval_wall = 600.0; ///< wall seconds between checkpoints; 0: none
};

/// Reads a one-stage scenario file (throws InputError for a staged one).
Scenario load_scenario(const std::string& path);
/// Reads a scenario from its parsed TOML; `path` for messages and relative paths.
Scenario read_scenario(const toml::table& root, const std::string& path);
/// The stages of a staged scenario file ([[stage]] tables), each a whole scenario: the base
/// tables with the stage's own in place. Empty when the file has no [[stage]].
std::vector<Scenario> load_stages(const std::string& path);

/// A scenario given as TOML text: `origin` names it in messages and is the file it stands for
/// (relative paths resolve against its folder). Staged text gives one Scenario per stage;
/// otherwise one.
std::vector<Scenario> scenarios_from_toml(const std::string& text, const std::string& origin);
/// FNV-1a (64 bit) of a byte string: the digest of a scenario's TOML.
std::uint64_t text_digest(std::string_view bytes);

/// True when the grains' temperatures are driven ([thermal] or [heating] with [specimen]).
inline bool is_coupled(const Scenario& sc) {
    return sc.has_mechanics && sc.coupling.has_value();
}

} // namespace thermodem::io
