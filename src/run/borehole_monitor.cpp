#include "run/borehole_monitor.hpp"

#include "dem/kernels.hpp"
#include "run/lattice_setup.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <sstream>

namespace thermodem::run {

namespace {
/// The same key for (a, b) and (b, a).
std::uint64_t grain_pair_key(int a, int b) {
    const auto lo = static_cast<std::uint64_t>(std::min(a, b)),
               hi = static_cast<std::uint64_t>(std::max(a, b));
    return lo << 32 | hi;
}
} // namespace

const io::ThermalRegionSpec* find_borehole_region(const io::Scenario& sc) {
    if (!sc.thermal) return nullptr;
    for (const io::ThermalRegionSpec& r : sc.thermal->regions)
        if (r.shape == io::RegionShape::circle &&
            (r.role == io::RegionRole::void_space || r.role == io::RegionRole::heater) &&
            r.condition.kind == io::ConditionKind::fixed_temperature)
            return &r;
    return nullptr;
}

std::optional<BoreholeMonitor> BoreholeMonitor::find(const io::Scenario& sc,
                                                     const PreparedWorld& p) {
    const io::ThermalRegionSpec* region = find_borehole_region(sc);
    if (!region) return std::nullopt;
    return BoreholeMonitor(*region, p);
}

BoreholeMonitor::BoreholeMonitor(const io::ThermalRegionSpec& region, const PreparedWorld& p)
    : wall_(boundary_condition(region.condition, region.where).value) {
    geometry_.centre = region.center;
    geometry_.radius = region.radius;
    geometry_.half_width =
        Vec2(std::max(p.upper.x() - region.center.x(), region.center.x() - p.lower.x()),
             std::max(p.upper.y() - region.center.y(), region.center.y() - p.lower.y()));
    geometry_.grain_size = p.grain_sizes.mean;
    const dem::World& w = *p.world;
    const dem::Bonds& b = w.bonds();
    const std::vector<Vec2>& x = w.grains().position;
    const double yc = region.center.y();
    for (int k = 0; k < b.size(); ++k)
        if ((x[b.grain_a[k]].y() - yc) * (x[b.grain_b[k]].y() - yc) < 0.0) {
            section_pair_[grain_pair_key(b.grain_a[k], b.grain_b[k])] =
                static_cast<int>(section_bonds_.size());
            section_bonds_.push_back(k);
            section_x_.push_back(0.5 * (x[b.grain_a[k]].x() + x[b.grain_b[k]].x()));
        }
}

void BoreholeMonitor::after_increment(dem::World& world, long increment, double time) {
    const double wall = wall_(time);
    const std::size_t labelled = cracks_.empty() ? 0 : static_cast<std::size_t>(cracks_.back());
    world.set_crack_stage(labelled, time, wall);
    temperature_.resize(increment + 1);
    time_.resize(increment + 1);
    cracks_.resize(increment + 1);
    temperature_[increment] = wall;
    time_[increment] = time;
    cracks_[increment] = static_cast<long>(world.cracks().size());
    // The bond's normal force: −(F_1 + F_2)·n, with F_q the force on grain b at Gauss point q
    // and n the bond normal from a to b (the active law's traction, tension positive; 0 once
    // broken). The contacts': the force they put on b along n, negated (a push is compression).
    const dem::Bonds& b = world.bonds();
    const dem::Grains& g = world.grains();
    const std::size_t n = section_bonds_.size();
    section_force_.resize(increment * n);
    section_contact_force_.resize(increment * n);
    for (int k : section_bonds_)
        section_force_.push_back(
            b.broken[k] ? 0.0 : -(b.force[k][0] + b.force[k][1]).dot(dem::bond_normal(g, b, k)));
    section_contact_force_.resize((increment + 1) * n, 0.0);
    double* contact = section_contact_force_.data() + increment * n;
    const dem::ContactList& c = world.contacts();
    for (int k = 0; k < c.size(); ++k) {
        if (!c.touching[k]) continue;
        const auto it = section_pair_.find(grain_pair_key(c.vertex_grain[k], c.edge_grain[k]));
        if (it == section_pair_.end()) continue;
        const int bond = section_bonds_[it->second];
        const Vec2 on_b = c.vertex_grain[k] == b.grain_b[bond] ? c.force(k) : Vec2(-c.force(k));
        contact[it->second] -= on_b.dot(dem::bond_normal(g, b, bond));
    }
}

void BoreholeMonitor::save(StateSink& sink) const {
    sink.put("borehole/temperature", temperature_);
    sink.put("borehole/time", time_);
    sink.put("borehole/cracks", widen(cracks_));
    sink.put("borehole/section_force", section_force_);
    sink.put("borehole/section_contact_force", section_contact_force_);
}

void BoreholeMonitor::restore(StateSource& source) {
    temperature_ = source.doubles("borehole/temperature");
    time_ = source.doubles("borehole/time", static_cast<long>(temperature_.size()));
    cracks_ =
        narrow<long>(source.integers("borehole/cracks", static_cast<long>(temperature_.size())));
    const long values = static_cast<long>(temperature_.size() * section_bonds_.size());
    section_force_ = source.doubles("borehole/section_force", values);
    section_contact_force_ = source.doubles("borehole/section_contact_force", values);
}

std::string BoreholeMonitor::section_csv() const {
    std::ostringstream o;
    o << "increment,time_s,borehole_temperature_C,bond,x_m,distance_from_centre_m,"
         "bond_normal_force_N,contact_normal_force_N\n";
    const std::size_t n = section_bonds_.size();
    for (std::size_t k = 0; k < temperature_.size(); ++k)
        for (std::size_t i = 0; i < n; ++i)
            o << fmt::format("{},{},{},{},{},{},{},{}\n", k, time_[k], temperature_[k],
                             section_bonds_[i], section_x_[i],
                             std::abs(section_x_[i] - geometry_.centre.x()),
                             section_force_[k * n + i], section_contact_force_[k * n + i]);
    return o.str();
}

namespace {

nlohmann::json number_or_null(std::optional<double> v) {
    return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json();
}

nlohmann::json macro_crack_json(const measure::MacroCrack& m) {
    return {
        {"cracks", m.cracks.size()},
        {"initiation_m", {m.initiation.x(), m.initiation.y()}},
        {"initiation_edge_fraction", m.initiation_edge_fraction},
        {"initiation_borehole_temperature_C", number_or_null(m.initiation_borehole_temperature)},
        {"span_m", m.span},
        {"nearest_borehole_gap_m", m.nearest_borehole_gap},
        {"largest_edge_fraction", m.largest_edge_fraction},
        {"reaches_borehole", m.reaches_borehole},
        {"reaches_outer_edge", m.reaches_outer_edge},
        {"direction", m.direction}};
}

} // namespace

void BoreholeMonitor::add_summary(nlohmann::json& j, const dem::World& world, double critical_rate,
                                  double rate_window, double time_tolerance) const {
    const std::vector<dem::Crack>& cracks = world.cracks();
    const std::vector<measure::MacroCrack> macro = measure::macro_cracks(cracks, geometry_);
    nlohmann::json macro_json = nlohmann::json::array();
    for (const measure::MacroCrack& m : macro)
        macro_json.push_back(macro_crack_json(m));
    j["borehole"] = {{"centre_m", {geometry_.centre.x(), geometry_.centre.y()}},
                     {"radius_m", geometry_.radius},
                     {"half_width_m", {geometry_.half_width.x(), geometry_.half_width.y()}},
                     {"final_temperature_C", temperature_.empty()
                                                 ? nlohmann::json()
                                                 : nlohmann::json(temperature_.back())},
                     {"section_bonds", section_bonds_.size()},
                     {"critical_crack_rate_per_C", critical_rate},
                     {"macro_cracks", macro_json}};
    j["critical_borehole_temperature_C"] = number_or_null(
        measure::critical_borehole_temperature({time_, temperature_, cracks_}, world.bonds().size(),
                                               critical_rate, rate_window, time_tolerance));
    j["first_crack"] = nlohmann::json();
    if (!cracks.empty())
        j["first_crack"] = {
            {"position_m", {cracks.front().position.x(), cracks.front().position.y()}},
            {"edge_fraction", geometry_.edge_fraction(cracks.front().position)},
            {"borehole_temperature_C", number_or_null(cracks.front().borehole_temperature)},
            {"mode", cracks.front().mode == dem::CrackMode::tensile ? "tensile" : "shear"}};
    j["first_macro_crack"] = macro.empty() ? nlohmann::json() : macro_crack_json(macro.front());
    // Scatter (Fig. 14b): cracks near the borehole wall (within a fifth of the half-width)
    // and cracks that belong to no macro-crack.
    const double near = 0.2 * std::min(geometry_.half_width.x(), geometry_.half_width.y());
    long near_wall = 0;
    for (const dem::Crack& c : cracks)
        if ((c.position - geometry_.centre).norm() - geometry_.radius <= near) ++near_wall;
    std::size_t in_macro = 0;
    for (const measure::MacroCrack& m : macro)
        in_macro += m.cracks.size();
    j["borehole"]["cracks_near_wall"] = near_wall;
    j["borehole"]["cracks_outside_macro_cracks"] = cracks.size() - in_macro;
}

} // namespace thermodem::run
