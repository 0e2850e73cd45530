#include "run/lattice_setup.hpp"

#include "common/errors.hpp"

#include <cmath>
#include <fmt/format.h>

namespace thermodem::run {

lbm::BoundaryCondition boundary_condition(const io::ThermalConditionSpec& c,
                                          const std::string& name) {
    lbm::BoundaryCondition bc;
    bc.name = name;
    if (c.kind == io::ConditionKind::insulated) bc.kind = lbm::BoundaryKind::insulated;
    if (c.kind == io::ConditionKind::fixed_flux) {
        bc.kind = lbm::BoundaryKind::fixed_flux;
        bc.value = lbm::TimeFunction::constant(c.value);
    }
    if (c.kind == io::ConditionKind::fixed_temperature) {
        bc.kind = lbm::BoundaryKind::fixed_temperature;
        bc.value = c.table.empty() ? lbm::TimeFunction::ramp(c.value, c.ramp)
                                   : lbm::TimeFunction::table(c.table);
    }
    return bc;
}

nlohmann::json thermal_condition_json(const io::ThermalConditionSpec& c) {
    nlohmann::json j = {{"type", io::to_string(c.kind)}};
    if (c.kind == io::ConditionKind::fixed_temperature) {
        j["temperature_C"] = c.value;
        j["ramp_C_per_s"] = c.ramp;
        if (!c.table.empty()) j["table_s_C"] = c.table;
    }
    if (c.kind == io::ConditionKind::fixed_flux) j["flux_W_m2"] = c.value;
    return j;
}

bool region_contains(const io::ThermalRegionSpec& r, const std::array<double, 3>& x) {
    if (r.shape == io::RegionShape::circle)
        return std::hypot(x[0] - r.center.x(), x[1] - r.center.y()) <= r.radius;
    return x[0] >= r.box_min.x() && x[0] <= r.box_max.x() && x[1] >= r.box_min.y() &&
           x[1] <= r.box_max.y();
}

template <class Desc>
double thermal_time_step(const io::Scenario& sc, const ThermalRange& range,
                         std::optional<double> requested) {
    const io::ThermalSpec& t = *sc.thermal;
    const double lo = lbm::time_step_for_tau<Desc>(lbm::kTauMin, range.k_min / range.c0, t.spacing);
    const double hi = lbm::time_step_for_tau<Desc>(lbm::kTauMax, range.k_max / range.c0, t.spacing);
    const double dt = requested
                          ? *requested
                          : lbm::time_step_for_tau<Desc>(t.tau, range.k_max / range.c0, t.spacing);
    const double tau_lo = lbm::relaxation_time<Desc>(range.k_min / range.c0, dt, t.spacing);
    const double tau_hi = lbm::relaxation_time<Desc>(range.k_max / range.c0, dt, t.spacing);
    if (tau_lo < lbm::kTauMin || tau_hi > lbm::kTauMax) {
        const std::string valid =
            lo <= hi
                ? fmt::format("valid thermal steps at this spacing are {:.4g} s to {:.4g} s", lo,
                              hi)
                : "no thermal step is valid: the diffusivity contrast is too large for one lattice";
        throw InputError(fmt::format(
            "{}: [thermal] {}: tau spans {:.4g} to {:.4g}, outside the stable, accurate "
            "range [{}, {}]; {}",
            sc.file, t.time_step ? "time_step_s" : "tau", tau_lo, tau_hi, lbm::kTauMin,
            lbm::kTauMax, valid));
    }
    return dt;
}

template <class Desc>
void apply_sides_and_regions(const io::Scenario& sc, lbm::HeatLattice<Desc>& lat) {
    const io::ThermalSpec& t = *sc.thermal;
    for (int s = 0; s < 2 * Desc::D; ++s)
        lat.set_side(static_cast<lbm::Side>(s),
                     lat.add_condition(boundary_condition(t.sides[s], kLatticeSideNames[s])));
    for (const auto& r : t.regions) {
        int id = -1;
        if (r.role != io::RegionRole::material)
            id = lat.add_condition(boundary_condition(r.condition, r.where));
        int selected = 0;
        for (int c = 0; c < lat.cell_count(); ++c) {
            if (!region_contains(r, lat.centre(c))) continue;
            ++selected;
            if (r.role == io::RegionRole::material) {
                const double rc = r.density * r.heat_capacity;
                lat.set_cell_material(c, r.conductivity / rc, rc);
            } else if (r.role == io::RegionRole::void_space) {
                lat.set_void(c, id);
            } else {
                lat.set_fixed(c, id);
            }
        }
        if (selected == 0) throw InputError(fmt::format("{}: selects no lattice cell", r.where));
    }
}

template <class Desc> std::string describe_lattice(const lbm::HeatLattice<Desc>& lat) {
    return fmt::format(
        "{} lattice {} x {}{} cells of {:g} m, time step {:.6g} s, tau {:.4g} to {:.4g}",
        Desc::name, lat.cells()[0], lat.cells()[1],
        Desc::D == 3 ? fmt::format(" x {}", lat.cells()[2]) : "", lat.spacing(), lat.time_step(),
        lat.min_tau(), lat.max_tau());
}

template double thermal_time_step<lbm::D2Q5>(const io::Scenario&, const ThermalRange&,
                                             std::optional<double>);
template double thermal_time_step<lbm::D3Q7>(const io::Scenario&, const ThermalRange&,
                                             std::optional<double>);
template void apply_sides_and_regions(const io::Scenario&, lbm::HeatLattice<lbm::D2Q5>&);
template void apply_sides_and_regions(const io::Scenario&, lbm::HeatLattice<lbm::D3Q7>&);
template std::string describe_lattice(const lbm::HeatLattice<lbm::D2Q5>&);
template std::string describe_lattice(const lbm::HeatLattice<lbm::D3Q7>&);

} // namespace thermodem::run
