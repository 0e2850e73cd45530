#include "dem/guard.hpp"

#include "common/errors.hpp"
#include "dem/kernels.hpp"
#include "dem/world.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace thermodem::dem {

namespace {

bool finite(const Vec2& v) {
    return std::isfinite(v.x()) && std::isfinite(v.y());
}

} // namespace

void Guard::check(const World& world) {
    if (!settings_.enabled) return;
    check_finite(world);
    check_displacement(world);
    check_overlap(world);
    check_energy(world);
}

namespace {

/// The lowest index in [0, n) for which bad(k) holds, or n: a parallel search whose answer does
/// not depend on the thread count (the guards report the same grain whatever the threads).
template <class Bad> int first_failing(int n, Bad bad) {
    int first = n;
#pragma omp parallel for schedule(static) reduction(min : first)
    for (int k = 0; k < n; ++k)
        if (bad(k)) first = std::min(first, k);
    return first;
}

const char* non_finite_quantity(const Grains& g, int i) {
    return !finite(g.position[i])                  ? "position"
           : !finite(g.velocity[i])                ? "velocity"
           : !std::isfinite(g.angle[i])            ? "angle"
           : !std::isfinite(g.angular_velocity[i]) ? "angular velocity"
           : !finite(g.force[i])                   ? "force"
           : !std::isfinite(g.torque[i])           ? "torque"
           : !std::isfinite(g.radius[i])           ? "sweep radius"
                                                   : nullptr;
}

} // namespace

void Guard::check_finite(const World& world) const {
    const Grains& g = world.grains();
    const int i = first_failing(g.size(), [&](int k) { return non_finite_quantity(g, k); });
    if (i < g.size())
        throw RunError(fmt::format("step {}: grain {} has a non-finite {} (the time step is "
                                   "too large or the input inconsistent)",
                                   world.step_count(), i, non_finite_quantity(g, i)));
}

void Guard::check_displacement(const World& world) const {
    const Grains& g = world.grains();
    const double dt = world.config().time_step;
    const auto size = [&](int k) { return g.bound_radius[k] + g.radius[k]; };
    const int i = first_failing(g.size(), [&](int k) {
        return g.velocity[k].norm() * dt > settings_.max_step_displacement * size(k);
    });
    if (i < g.size())
        throw RunError(fmt::format(
            "step {}: grain {} moved {:.4g} m in one step, more than {:g} x its size {:.4g} m "
            "(speed {:.4g} m/s): the time step is too large for the stiffness, or the grain "
            "was ejected",
            world.step_count(), i, g.velocity[i].norm() * dt, settings_.max_step_displacement,
            size(i), g.velocity[i].norm()));
}

// The pairs were tested by this step's contact kernel (World::step passes it the limit); the
// world vertices, radii and closest edges are still those it saw, so the overlap reported is
// the one it found over the limit.
void Guard::check_overlap(const World& world) const {
    const Grains& g = world.grains();
    const ContactList& c = world.contacts();
    const int k = world.first_overlapping_contact();
    if (k < c.size()) {
        const double reach = g.radius[c.vertex_grain[k]] + g.radius[c.edge_grain[k]];
        throw PenetrationError(fmt::format(
            "step {}: grains {} and {} overlap by {:.4g} m, more than {:g} x (r_a + r_b) = "
            "{:.4g} m: a vertex is entering the other core (stiffer contacts, a smaller time "
            "step or a larger sweep radius)",
            world.step_count(), c.vertex_grain[k], c.edge_grain[k], contact_guard_overlap(g, c, k),
            settings_.max_overlap, settings_.max_overlap * reach));
    }
}

void Guard::check_energy(const World& world) {
    const Grains& g = world.grains();
    double energy = 0.0;
    for (int i = 0; i < g.size(); ++i)
        energy += 0.5 * g.mass[i] * g.velocity[i].squaredNorm() +
                  0.5 * g.inertia[i] * g.angular_velocity[i] * g.angular_velocity[i];
    const bool judged = world.step_count() >= settings_.energy_grace_steps;
    if (judged && last_energy_ > 0.0 && energy > settings_.energy_growth * last_energy_)
        ++growing_;
    else
        growing_ = 0;
    last_energy_ = energy;
    if (growing_ >= settings_.energy_growth_checks)
        throw RunError(fmt::format(
            "step {}: kinetic energy {:.4g} J grew more than {:g}x in each of the last {} checks "
            "({} steps apart): the integration is unstable (time step too large)",
            world.step_count(), energy, settings_.energy_growth, growing_,
            settings_.check_interval));
}

} // namespace thermodem::dem
