#include "io/plausibility.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace thermodem::io {

namespace {

constexpr double kMinSize = 1e-3, kMaxSize = 100.0;              // m
constexpr double kMinDensity = 500.0, kMaxDensity = 2e4;         // kg/m³
constexpr double kMinTemperature = -100, kMaxTemperature = 1500; // °C

/// The [specimen] key that sets its size.
std::string size_key(const SpecimenSpec& s) {
    if (s.type == SpecimenType::square_grid) return "specimen.cell_size_m";
    if (s.type == SpecimenType::mesh_file) return "specimen.path";
    if (s.shape == SpecimenShape::disc) return "specimen.radius_m";
    if (s.shape == SpecimenShape::square_with_hole) return "specimen.side_m";
    return "specimen.width_m";
}

class Warnings {
  public:
    explicit Warnings(const Scenario& sc) : sc_(sc) {}
    void add(const std::string& key, const std::string& text) {
        if (std::find(sc_.silenced_warnings.begin(), sc_.silenced_warnings.end(), key) !=
            sc_.silenced_warnings.end())
            return;
        list_.push_back(fmt::format("{}: {}: {} (if meant, silence it with [run] "
                                    "silence_warnings = [\"{}\"])",
                                    sc_.file, key, text, key));
    }
    void temperature(const std::string& key, double t) {
        if (t < kMinTemperature || t > kMaxTemperature)
            add(key, fmt::format("{:g} C is outside {:g} to {:g} C (a temperature in kelvin?)", t,
                                 kMinTemperature, kMaxTemperature));
    }
    /// A specimen's starting temperature that reads like room temperature in kelvin.
    void initial_temperature(const std::string& key, double t) {
        temperature(key, t);
        if (t >= 263 && t <= 323)
            add(key, fmt::format("{:g} C: room temperature in kelvin? (the unit is C)", t));
    }
    std::vector<std::string> list() && { return std::move(list_); }

  private:
    const Scenario& sc_;
    std::vector<std::string> list_;
};

} // namespace

const std::vector<std::string>& plausibility_keys() {
    static const std::vector<std::string> keys = {"specimen.cell_size_m",
                                                  "specimen.path",
                                                  "specimen.radius_m",
                                                  "specimen.side_m",
                                                  "specimen.width_m",
                                                  "material.density_kg_m3",
                                                  "heating.initial_temperature_C",
                                                  "heating.final_temperature_C",
                                                  "thermal.initial_temperature_C",
                                                  "thermal.boundary.temperature_C"};
    return keys;
}

std::vector<std::string> plausibility_warnings(const Scenario& sc, const Vec2& lower,
                                               const Vec2& upper) {
    Warnings w(sc);
    const Vec2 size = upper - lower;
    const double extent = std::max(size.x(), size.y());
    if (extent < kMinSize || extent > kMaxSize)
        w.add(size_key(sc.specimen),
              fmt::format("the specimen spans {:g} x {:g} m, outside {:g} m to {:g} m{}", size.x(),
                          size.y(), kMinSize, kMaxSize,
                          sc.specimen.type == SpecimenType::mesh_file && extent > kMaxSize
                              ? " (a mesh drawn in mm? gmsh coordinates are read as metres)"
                              : " (sizes are in metres)"));
    for (const dem::Material& m : sc.materials)
        if (m.density < kMinDensity || m.density > kMaxDensity)
            w.add("material.density_kg_m3",
                  fmt::format("material '{}': {:g} kg/m3 is outside {:g} to {:g} kg/m3 (a "
                              "density in g/cm3?)",
                              m.name, m.density, kMinDensity, kMaxDensity));
    if (sc.heating) {
        if (sc.stage_index <= 0)
            w.initial_temperature("heating.initial_temperature_C", sc.heating->initial_temperature);
        w.temperature("heating.final_temperature_C", sc.heating->final_temperature);
    }
    if (sc.thermal) {
        if (sc.stage_index <= 0)
            w.initial_temperature("thermal.initial_temperature_C", sc.thermal->initial_temperature);
        for (const ThermalConditionSpec& c : sc.thermal->sides)
            if (c.kind == ConditionKind::fixed_temperature)
                w.temperature("thermal.boundary.temperature_C",
                              c.value + c.ramp * sc.thermal->end_time);
        for (const ThermalRegionSpec& r : sc.thermal->regions)
            if (r.condition.kind == ConditionKind::fixed_temperature)
                w.temperature("thermal.boundary.temperature_C",
                              r.condition.value + r.condition.ramp * sc.thermal->end_time);
    }
    return std::move(w).list();
}

} // namespace thermodem::io
