// Guards against a run going numerically wrong. Checked by World::step() every
// `check_interval` steps; a failed check throws RunError naming the step, the grain or the
// pair, and the quantity, so a bad run stops with a diagnostic instead of writing NaN.
//
//  - finite state: position, velocity, angle, angular velocity, force, torque, sweep radius;
//  - step displacement |v| Δt ≤ max_step_displacement × (grain size = bound radius + r);
//  - contact overlap δ = r_i + r_j − d ≤ max_overlap × (r_i + r_j), with δ = r_i + r_j + depth
//    for a vertex inside the other core (by default 1: a vertex must not enter the other
//    core, where the contact normal is no longer defined); tested by the contact kernel of
//    the checked step (dem::contact_kernel), which has just found each pair's closest point;
//  - kinetic energy not growing by more than `energy_growth` between each of
//    `energy_growth_checks` consecutive checks (the signature of an explicit-integration
//    instability: it grows geometrically; loading and heating do not, once started).
#pragma once

#include "common/errors.hpp"

#include <vector>

namespace thermodem::dem {

class World;

struct GuardSettings {
    bool enabled = true;
    long check_interval = 10;           ///< steps between checks
    double max_step_displacement = 0.1; ///< fraction of the grain size per step
    double max_overlap = 1.0;           ///< fraction of r_i + r_j (1: the cores touch)
    double energy_growth = 10.0;        ///< factor between two checks ...
    int energy_growth_checks = 5;       ///< ... in this many consecutive checks
    long energy_grace_steps = 100;      ///< energy is not judged in the first steps of a run
};

/// The guard's finding that a vertex entered another grain's core (too deep an overlap). In a
/// laboratory test after its peak this is the crushing of the failed specimen, which ends the
/// test (run::MechanicalRun); elsewhere it stops the run like any RunError.
class PenetrationError : public RunError {
  public:
    using RunError::RunError;
};

/// The kinetic-energy growth check of the 2D and 3D guards: throws RunError once the energy
/// grew more than `energy_growth`× in each of `energy_growth_checks` consecutive checks.
class EnergyGrowthCheck {
  public:
    void observe(double energy, long step, const GuardSettings& settings);
    /// The energy history, for checkpoints.
    std::vector<double> state() const { return {last_energy_, static_cast<double>(growing_)}; }
    void set_state(const std::vector<double>& s) {
        last_energy_ = s.at(0);
        growing_ = static_cast<int>(s.at(1));
    }

  private:
    double last_energy_ = -1.0;
    int growing_ = 0;
};

/// The lowest index in [0, n) for which bad(k) holds, or n: a parallel search whose answer does
/// not depend on the thread count (the guards report the same grain whatever the threads).
template <class Bad> int first_failing(int n, Bad bad) {
    int first = n;
#pragma omp parallel for schedule(static) reduction(min : first)
    for (int k = 0; k < n; ++k)
        if (bad(k)) first = first < k ? first : k;
    return first;
}

/// The RunError of grain `grain` with a non-finite `quantity` at step `step`.
[[noreturn]] void throw_non_finite(long step, int grain, const char* quantity);
/// The RunError of a grain that moved `moved` m in one step at `speed` m/s, more than
/// `fraction` × its size `size` (m).
[[noreturn]] void throw_ejected(long step, int grain, double moved, double fraction, double size,
                                double speed);

/// Throws (throw_non_finite) for the first grain k for which quantity(g, k) names a non-finite
/// quantity (nullptr: all finite); Grains or Grains3.
template <class G, class Quantity>
void check_finite_state(const G& g, long step, Quantity quantity) {
    const int i = first_failing(g.size(), [&](int k) { return quantity(g, k) != nullptr; });
    if (i < g.size()) throw_non_finite(step, i, quantity(g, i));
}

/// Throws (throw_ejected) for the first grain that moves more than `fraction` × its size
/// (bound radius + sweep radius) in a step of `dt`; Grains or Grains3.
template <class G> void check_step_displacement(const G& g, double dt, double fraction, long step) {
    const auto size = [&](int k) { return g.bound_radius[k] + g.radius[k]; };
    const int i = first_failing(
        g.size(), [&](int k) { return g.velocity[k].norm() * dt > fraction * size(k); });
    if (i < g.size())
        throw_ejected(step, i, g.velocity[i].norm() * dt, fraction, size(i), g.velocity[i].norm());
}

class Guard {
  public:
    explicit Guard(GuardSettings settings = {}) : settings_(settings) {}
    const GuardSettings& settings() const { return settings_; }
    /// Throws RunError when the world fails a check.
    void check(const World& world);
    /// The energy history of the growth check, for checkpoints.
    std::vector<double> state() const { return energy_.state(); }
    void set_state(const std::vector<double>& s) { energy_.set_state(s); }

  private:
    void check_finite(const World& world) const;
    void check_displacement(const World& world) const;
    void check_overlap(const World& world) const;
    void check_energy(const World& world);

    GuardSettings settings_;
    EnergyGrowthCheck energy_;
};

} // namespace thermodem::dem
