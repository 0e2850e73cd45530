// Local non-viscous damping (Cundall 1987) for quasi-static runs: each force component is
// reduced against the direction of motion by a fraction η of its magnitude,
//   F_d = F − η |F| sign(v),   0 <= η < 1 (typically 0.7),
// which removes kinetic energy without a viscous stress and without a mass-proportional drag.
#pragma once

#include <cmath>

namespace thermodem::dem {

inline double locally_damped(double force, double velocity, double eta) {
    if (velocity == 0.0) return force;
    return force - eta * std::abs(force) * (velocity > 0.0 ? 1.0 : -1.0);
}

} // namespace thermodem::dem
