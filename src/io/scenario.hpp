// The scenario: everything a run needs, read from a TOML file with named keys in SI units.
// docs/scenario.md documents every key. load_scenario() validates the whole file (types,
// ranges, unknown keys, references between tables) before anything runs.
#pragma once

#include "dem/material.hpp"
#include "specimen/grain_groups.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace thermodem::io {

struct SpecimenSpec {
    std::string type;  ///< square_grid | triangle_mesh | mesh_file
    std::string shape; ///< triangle_mesh: rectangle | disc | square_with_hole
    double width = 0, height = 0, radius = 0, side = 0, hole_radius = 0, element_size = 0;
    int nx = 0, ny = 0;
    double cell_size = 0;
    std::string mesh_path; ///< mesh_file: resolved against the scenario's folder
    double sweep_radius = 0;
    std::string material;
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
    std::string kind = "insulated";               ///< insulated | fixed_temperature | fixed_flux
    double value = 0;                             ///< °C or W/m²
    double ramp = 0;                              ///< °C/s (fixed_temperature)
    std::vector<std::pair<double, double>> table; ///< (s, °C), when given
};

struct ThermalRegionSpec {
    std::string role;  ///< material | void | heater
    std::string shape; ///< circle | box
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

struct ThermalSpec {
    int dimension = 2;
    std::array<double, 3> size{0, 0, 0};
    std::array<double, 3> origin{0, 0, 0};
    double spacing = 0;
    std::optional<double> time_step;
    double tau = 1.0;
    double end_time = 0;
    double history_interval = 0;
    std::vector<double> output_times;
    double initial_temperature = 0;
    double conductivity = 0, density = 0, heat_capacity = 0;
    std::array<ThermalConditionSpec, 6> sides; ///< left, right, bottom, top, back, front
    std::vector<ThermalRegionSpec> regions;
    std::vector<ThermalProbeSpec> probes;
    std::vector<std::string> report_flux; ///< side names
};

struct Scenario {
    std::string file;
    std::optional<ThermalSpec>
        thermal;               ///< [thermal]; a scenario with only this runs the heat solver alone
    bool has_mechanics = true; ///< false for a thermal-only scenario
    // [run]
    std::optional<double> time_step; ///< absent: a safe fraction of the critical step
    double time_step_fraction = 0.25;
    long steps = 0;
    long output_interval = 100;
    long vtk_interval = 0;
    long seed = 1;
    double thickness = 1.0;
    // [specimen], [[material]]
    SpecimenSpec specimen;
    std::vector<dem::Material> materials;
    // [mechanics]
    std::string contact_law = "linear_spring";
    std::string bond_law = "strain_threshold";
    double local_damping = 0.7;
    double verlet_skin = 0.0;
    // [[group]], [[boundary]], [[platen]]
    std::vector<specimen::GroupSelector> groups;
    std::vector<BoundarySpec> boundaries;
    std::vector<PlatenSpec> platens;
    // [stop]
    std::optional<double> stop_after_peak_fraction;
    std::optional<double> stop_at_axial_strain;
    // [output]
    bool figures = true;
};

Scenario load_scenario(const std::string& path);

} // namespace thermodem::io
