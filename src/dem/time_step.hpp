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

/// k_i of the estimate above for every grain (N/m).
std::vector<double> grain_stiffness_bound(const World& world);

struct DensityScaling {
    double critical_before, critical_after; ///< Δt_crit (s)
    double mass_factor_mean;                ///< mean m_i' / m_i
    double mass_factor_max;
    double inertia_factor_mean; ///< mean I_i' / I_i
};

/// Density (and rotational inertia) scaling for quasi-static relaxation: every grain whose
/// own critical step is below the median translational one, Δt_med = median_i √(m_i/k_i), is
/// made heavier until it reaches it,
///   m_i' = max(m_i, k_i Δt_med²),   I_i' = max(I_i, k_i R_i² Δt_med²),
/// so the critical step becomes Δt_med. Equilibrium states do not depend on the masses; the
/// dynamics do (a crack running during a relaxation runs at the scaled wave speed).
DensityScaling scale_density_to_median_step(World& world);

} // namespace thermodem::dem
