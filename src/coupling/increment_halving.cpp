#include "coupling/increment_halving.hpp"

#include <cmath>

namespace thermodem::coupling {

IncrementHalving::IncrementHalving(double base_increment, int max_subdivisions, double thermal_step)
    : smallest_part_(base_increment / std::ldexp(1.0, max_subdivisions)),
      thermal_step_(thermal_step) {}

double IncrementHalving::on_step(double t) const {
    return thermal_step_ > 0.0 ? std::round(t / thermal_step_) * thermal_step_ : t;
}

double IncrementHalving::midpoint(double start, double end) const {
    return on_step(0.5 * (start + end));
}

bool IncrementHalving::can_split(double start, double end) const {
    const double mid = midpoint(start, end);
    // At least two smallest parts (0.9995 of it: the rounding of continuous-time halving).
    // The parts' ends lie on thermal steps, so a half can be a step shorter than its nominal
    // length and is then not halved again: the smallest part is 2^-max_subdivisions of a base
    // increment or, where rounding made a half short, twice that.
    return end - start >= 1.999 * smallest_part_ && mid > start && mid < end;
}

bool IncrementHalving::same_time(double a, double b) const {
    // the lattice's clock sums its steps; the parts' ends are rounded multiples of the step
    const double tolerance = thermal_step_ > 0.0 ? 0.5 * thermal_step_ : 1e-12 * std::abs(b);
    return std::abs(a - b) <= tolerance;
}

std::vector<std::pair<double, double>> IncrementHalving::remaining_parts(double start, double end,
                                                                         double now) const {
    if (same_time(now, end)) return {};
    if (same_time(now, start)) return {{start, end}};
    if (!can_split(start, end)) return {{now, end}}; // not after a whole part
    const double mid = midpoint(start, end);
    if (same_time(now, mid)) return {{mid, end}};
    if (now > mid) return remaining_parts(mid, end, now);
    std::vector<std::pair<double, double>> parts = remaining_parts(start, mid, now);
    parts.emplace_back(mid, end);
    return parts;
}

} // namespace thermodem::coupling
