// Building a heat lattice from a scenario's [thermal] table: boundary conditions, the thermal
// time step and its τ check, and the [[thermal.region]] cells. Shared by heat-only and
// coupled runs (which differ in where the cells' materials come from).
#pragma once

#include "io/scenario.hpp"
#include "lbm/heat_lattice.hpp"

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace thermodem::run {

inline const char* kLatticeSideNames[6] = {"left", "right", "bottom", "top", "back", "front"};

lbm::BoundaryCondition boundary_condition(const io::ThermalConditionSpec& c,
                                          const std::string& name);

/// The condition as summary.json records it (type and its values).
nlohmann::json thermal_condition_json(const io::ThermalConditionSpec& c);

/// True when the point lies in the region's circle or box.
bool region_contains(const io::ThermalRegionSpec& r, const std::array<double, 3>& x);

/// Range of the materials' thermal properties: the extreme conductivities and the smallest
/// ρ c_p (C0 of the lattice).
struct ThermalRange {
    double k_min, k_max, c0;
};

/// The thermal time step: `requested`, or the one that gives the most conductive material
/// the scenario's τ; throws InputError when some material's τ leaves [kTauMin, kTauMax]
/// (the message gives the valid range of steps).
template <class Desc>
double thermal_time_step(const io::Scenario& sc, const ThermalRange& range,
                         std::optional<double> requested);

/// Sides of the box from [thermal.boundary.*], then the regions (role material, void,
/// heater) in file order. Throws InputError for a region that selects no cell.
template <class Desc>
void apply_sides_and_regions(const io::Scenario& sc, lbm::HeatLattice<Desc>& lat);

/// "D2Q5 lattice 84 x 21 cells of 0.1 m, time step ... s, tau ... to ..."
template <class Desc> std::string describe_lattice(const lbm::HeatLattice<Desc>& lat);

} // namespace thermodem::run
