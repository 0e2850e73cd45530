#include "dem/guard.hpp"

#include "common/errors.hpp"
#include "dem/kernels.hpp"
#include "dem/world.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace thermodem::dem {

void throw_non_finite(long step, int grain, const char* quantity) {
    throw RunError(fmt::format("step {}: grain {} has a non-finite {} (the time step is too "
                               "large or the input inconsistent)",
                               step, grain, quantity));
}

void throw_ejected(long step, int grain, double moved, double fraction, double size, double speed) {
    throw RunError(fmt::format(
        "step {}: grain {} moved {:.4g} m in one step, more than {:g} x its size {:.4g} m "
        "(speed {:.4g} m/s): the time step is too large for the stiffness, or the grain was "
        "ejected",
        step, grain, moved, fraction, size, speed));
}

void Guard::check(const World& world) {
    if (!settings_.enabled) return;
    check_finite(world);
    check_displacement(world);
    check_overlap(world);
    check_energy(world);
}

void Guard::check_finite(const World& world) const {
    check_finite_state(world.grains(), world.step_count(),
                       [](const Grains& g, int i) { return g.non_finite_quantity(i); });
}

void Guard::check_displacement(const World& world) const {
    check_step_displacement(world.grains(), world.config().time_step,
                            settings_.max_step_displacement, world.step_count());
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
    energy_.observe(world.grains().kinetic_energy(), world.step_count(), settings_);
}

void EnergyGrowthCheck::observe(double energy, long step, const GuardSettings& settings) {
    const bool judged = step >= settings.energy_grace_steps;
    if (judged && last_energy_ > 0.0 && energy > settings.energy_growth * last_energy_)
        ++growing_;
    else
        growing_ = 0;
    last_energy_ = energy;
    if (growing_ >= settings.energy_growth_checks)
        throw RunError(fmt::format(
            "step {}: kinetic energy {:.4g} J grew more than {:g}x in each of the last {} checks "
            "({} steps apart): the integration is unstable (time step too large)",
            step, energy, settings.energy_growth, growing_, settings.check_interval));
}

} // namespace thermodem::dem
