// The heated borehole of a coupled run (paper §4.2): its wall temperature at each increment,
// the cracks labelled with it, the normal forces of the bonds across the horizontal section
// through its centre (Fig. 16) and of the contacts between the same grains, and at the end the
// critical borehole temperature and the macro-cracks (measure/crack_analysis.hpp) for summary.json.
//
// The borehole is the first [[thermal.region]] that is a circle with role "void" or "heater"
// and a fixed_temperature condition; its wall temperature is that condition's value at the
// thermal time (a ramp or a table).
#pragma once

#include "common/state_io.hpp"
#include "io/scenario.hpp"
#include "lbm/time_function.hpp"
#include "measure/crack_analysis.hpp"
#include "run/prepared_world.hpp"

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace thermodem::run {

/// The scenario's heated borehole region (the rule above), or nullptr.
const io::ThermalRegionSpec* find_borehole_region(const io::Scenario& sc);

class BoreholeMonitor {
  public:
    /// Nothing when the scenario has no heated borehole.
    static std::optional<BoreholeMonitor> find(const io::Scenario& sc, const PreparedWorld& p);

    /// Wall temperature (°C) at thermal time t (s).
    double temperature(double t) const { return wall_(t); }

    /// After increment k (k = 0: the initial state) at thermal time t: labels the cracks of
    /// the increment with t and the wall temperature, and records the section's bond forces.
    void after_increment(dem::World& world, long increment, double time);

    void save(StateSink& sink) const;
    void restore(StateSource& source);

    /// section_forces.csv: every increment's normal forces of the bonds across the section.
    std::string section_csv() const;
    /// summary.json's "borehole" object and its top-level keys (critical temperature, its
    /// crack rate measured over `rate_window` s, a base increment, with `time_tolerance` s;
    /// first crack, first macro-crack).
    void add_summary(nlohmann::json& j, const dem::World& world, double critical_rate,
                     double rate_window, double time_tolerance) const;

  private:
    BoreholeMonitor(const io::ThermalRegionSpec& region, const PreparedWorld& p);

    lbm::TimeFunction wall_;
    measure::BoreholeGeometry geometry_;
    std::vector<int> section_bonds_;    ///< bonds joining a grain above the section to one below
    std::vector<double> section_x_;     ///< their face midpoints' x at the start (m)
    std::vector<double> temperature_;   ///< wall temperature after each increment (°C)
    std::vector<double> time_;          ///< thermal time after each increment (s)
    std::vector<long> cracks_;          ///< cumulative crack count after each increment
    std::vector<double> section_force_; ///< per increment, per section bond: F_n (N, tension +)
    /// per increment, per section bond: the normal force of the contacts between the bond's
    /// two grains (N, tension + like the bond's, so a push is negative)
    std::vector<double> section_contact_force_;
    std::unordered_map<std::uint64_t, int> section_pair_; ///< grain pair -> section index
};

} // namespace thermodem::run
