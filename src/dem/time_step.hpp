// Critical time step of the explicit integration.
//
// For each grain, k = Σ_bonds max(M_n, M_t) A/L0 + 2 n_v max(K_n, K_t, K_platen) bounds the
// stiffness of its springs (n_v core vertices, two vertex pairs per face), and
//   Δt_crit = min_i min( √(m_i/k_i), √(I_i/(k_i R_i²)) ),
// which is 2/ω_max of the stiffest mode when neighbours move in opposite phase. A scenario's
// Δt must not exceed kSafeTimeStepFraction × Δt_crit.
#pragma once

#include "dem/world.hpp"

namespace thermodem::dem {

inline constexpr double kSafeTimeStepFraction = 0.5;

struct TimeStepEstimate {
    double critical; ///< Δt_crit (s)
    int grain;       ///< grain that sets it
};

TimeStepEstimate critical_time_step(const World& world);

} // namespace thermodem::dem
