#include "dem/guard.hpp"

#include "common/errors.hpp"
#include "dem/world.hpp"
#include "geometry/distance.hpp"

#include <cmath>
#include <fmt/format.h>

namespace thermodem::dem {

namespace {

bool finite(const Vec2& v) {
    return std::isfinite(v.x()) && std::isfinite(v.y());
}

/// True when p lies inside the convex core of grain g (counter-clockwise vertices).
bool inside_core(const Grains& g, int grain, const Vec2& p) {
    for (int v = g.vertex_begin[grain]; v < g.vertex_begin[grain + 1]; ++v) {
        const Vec2& a = g.world_vertex[v];
        const Vec2& b = g.world_vertex[g.next_vertex(grain, v)];
        if (cross(b - a, p - a) < 0.0) return false;
    }
    return true;
}

} // namespace

void Guard::check(const World& world) {
    if (!settings_.enabled) return;
    check_finite(world);
    check_displacement(world);
    check_overlap(world);
    check_energy(world);
}

void Guard::check_finite(const World& world) const {
    const Grains& g = world.grains();
    for (int i = 0; i < g.size(); ++i) {
        const char* what = !finite(g.position[i])                  ? "position"
                           : !finite(g.velocity[i])                ? "velocity"
                           : !std::isfinite(g.angle[i])            ? "angle"
                           : !std::isfinite(g.angular_velocity[i]) ? "angular velocity"
                           : !finite(g.force[i])                   ? "force"
                           : !std::isfinite(g.torque[i])           ? "torque"
                           : !std::isfinite(g.radius[i])           ? "sweep radius"
                                                                   : nullptr;
        if (what)
            throw RunError(fmt::format("step {}: grain {} has a non-finite {} (the time step is "
                                       "too large or the input inconsistent)",
                                       world.step_count(), i, what));
    }
}

void Guard::check_displacement(const World& world) const {
    const Grains& g = world.grains();
    const double dt = world.config().time_step;
    for (int i = 0; i < g.size(); ++i) {
        const double moved = g.velocity[i].norm() * dt;
        const double size = g.bound_radius[i] + g.radius[i];
        if (moved > settings_.max_step_displacement * size)
            throw RunError(fmt::format(
                "step {}: grain {} moved {:.4g} m in one step, more than {:g} x its size {:.4g} m "
                "(speed {:.4g} m/s): the time step is too large for the stiffness, or the grain "
                "was ejected",
                world.step_count(), i, moved, settings_.max_step_displacement, size,
                g.velocity[i].norm()));
    }
}

void Guard::check_overlap(const World& world) const {
    const Grains& g = world.grains();
    const ContactList& c = world.contacts();
    for (int k = 0; k < c.size(); ++k) {
        if (!c.touching[k]) continue;
        const int a = c.vertex_grain[k], b = c.edge_grain[k];
        Vec2 closest;
        double s;
        const double d = std::sqrt(geometry::point_segment_squared(
            g.world_vertex[c.vertex[k]], g.world_vertex[c.edge[k]],
            g.world_vertex[g.next_vertex(b, c.edge[k])], closest, s));
        const double reach = g.radius[a] + g.radius[b];
        // a vertex inside the other core is deeper than any distance to its edges says
        const double overlap =
            inside_core(g, b, g.world_vertex[c.vertex[k]]) ? reach + d : reach - d;
        if (overlap > settings_.max_overlap * reach)
            throw PenetrationError(fmt::format(
                "step {}: grains {} and {} overlap by {:.4g} m, more than {:g} x (r_a + r_b) = "
                "{:.4g} m: a vertex is entering the other core (stiffer contacts, a smaller time "
                "step or a larger sweep radius)",
                world.step_count(), a, b, overlap, settings_.max_overlap,
                settings_.max_overlap * reach));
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
