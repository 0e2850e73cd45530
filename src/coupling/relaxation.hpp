// Quasi-static relaxation: after each thermal increment the mechanics is stepped with its
// (local) damping until it is in equilibrium again.
//
// Equilibrium measure (dimensionless):
//   R = mean |F_unbalanced| / max(mean |F_interaction|, F_ref)
// with F_unbalanced the net force on each grain's free degrees of freedom, F_interaction the
// forces of touching contacts and intact bonds (the classic unbalanced-force ratio), and
//   F_ref = mean over intact bonds of k_b |Δ_a + Δ_b|   (N),   k_b = M_n A / L0   (N/m),
// with Δ the outward motion of a grain's faces by its thermal growth
// (coupling::thermal_face_growth: (s − 1) L_c homothetic, r − r0 by Eq. 8): the force the
// thermal growth of the grains would cause if it were fully constrained. F_ref
// keeps R meaningful for a free expansion, whose forces all vanish at equilibrium: there R
// measures the residual forces against those a constrained expansion would carry.
#pragma once

#include "dem/world.hpp"

#include <functional>
#include <optional>
#include <vector>

namespace thermodem::coupling {

struct RelaxationSettings {
    double tolerance = 1e-5;  ///< R below this is equilibrium
    long max_steps = 100000;  ///< cap; the result says when it was hit
    long check_interval = 50; ///< DEM steps between evaluations of R (R is O(grains + bonds))
    /// Stop at the first check after a bond broke (an adaptive increment that will be redone
    /// in smaller parts: the rest of its relaxation would be wasted).
    bool stop_at_first_crack = false;
    /// Checked after each check interval: true ends the relaxation where it is (a run asked
    /// to stop: SIGINT/SIGTERM, or a step budget). Absent: never.
    std::function<bool()> stop_requested = {};
    /// F_ref is at least this (N): a run that starts from a heated specimen (a cooling stage)
    /// keeps the scale of the thermal forces it started with, where F_ref of the current
    /// growth vanishes as the specimen returns to its reference temperature.
    double reference_force_floor = 0.0;
};

struct RelaxationResult {
    long steps = 0;
    double ratio = 0.0; ///< R at the end
    bool converged = false;
};

/// Moves every grain's sweep radius and scale linearly from its current value to `target`
/// over `steps` DEM steps. A thermal increment applied at once would load every bond with the
/// whole unrelaxed expansion jump α ΔT L_c / L0 before its neighbours could follow, and break
/// bonds that the quasi-static state keeps; a ramp of many grain oscillation periods (≈ 13
/// steps at a quarter of the critical step) lets the neighbourhood follow.
void ramp_shapes(dem::World& world, const dem::GrainShapes& target, long steps);

/// F_ref (N), at least the force of a growth of kRoundOffGrowth × the grains' size (ΔT ≈ 1e-4 K
/// at α = 1e-5 /K): a specimen held at its reference temperature has forces at round-off
/// level, whose ratio would never fall below the tolerance.
double thermal_reference_force(const dem::World& world);
inline constexpr double kRoundOffGrowth = 1e-9;
double equilibrium_ratio(const dem::World& world, double reference_force);

/// Steps the world (at least one check interval) until R < tolerance or the cap. F_ref is
/// `reference_force` when given (e.g. the forces of a load just removed), else
/// thermal_reference_force().
RelaxationResult relax(dem::World& world, const RelaxationSettings& settings,
                       std::optional<double> reference_force = std::nullopt);

} // namespace thermodem::coupling
