// Thermal expansion of a grain through its sweep radius (paper Eq. 8).
//
//   r(T) = r0 + α L_c (T − T0)                                                    (m)
//   r0  sweep radius at the reference temperature T0 (m), α linear expansion (1/K),
//   L_c = 2A/P of the uneroded cell (m): half the side of a square, the inradius of a
//   triangle, so the whole grain grows by the strain α (T − T0) about its core.
// Mass and moment of inertia stay those of the reference state (mass is conserved; the
// inertia changes by O(α ΔT), below 1e-3 for rock). Bonds and contacts measure their gaps
// against the current r_a + r_b, so a freely expanding specimen carries no force (see
// laws/strain_bond.hpp and docs/model.md, "Thermal expansion").
#pragma once

#include "dem/grains.hpp"
#include "dem/material.hpp"

#include <vector>

namespace thermodem::coupling {

inline double expanded_sweep_radius(double r0, double alpha, double char_length,
                                    double temperature_change) {
    return r0 + alpha * char_length * temperature_change;
}

/// The sweep radius of every grain at its temperature (grains.temperature, °C). Throws
/// RunError when cooling would shrink a sweep radius to zero (the grain would lose its rim).
std::vector<double> thermal_sweep_radii(const dem::Grains& grains,
                                        const std::vector<dem::Material>& materials,
                                        double reference_temperature);

/// Sets every grain's sweep radius from its temperature (grains.temperature, °C). Throws
/// RunError when cooling would shrink a sweep radius to zero (the grain would lose its rim).
void apply_thermal_expansion(dem::Grains& grains, const std::vector<dem::Material>& materials,
                             double reference_temperature);

} // namespace thermodem::coupling
