#include "dem/guard3.hpp"

#include "common/errors.hpp"
#include "dem/world3.hpp"
#include "geometry/distance3.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace thermodem::dem {

namespace {

bool finite(const Vec3& v) {
    return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

const char* non_finite_quantity(const Grains3& g, int i) {
    const Eigen::Quaterniond& q = g.orientation[i];
    return !finite(g.position[i])                             ? "position"
           : !finite(g.velocity[i])                           ? "velocity"
           : !(std::isfinite(q.w()) && finite(Vec3(q.vec()))) ? "orientation"
           : !finite(g.angular_velocity[i])                   ? "angular velocity"
           : !finite(g.force[i])                              ? "force"
           : !finite(g.torque[i])                             ? "torque"
           : !std::isfinite(g.radius[i])                      ? "sweep radius"
                                                              : nullptr;
}

/// Signed distance (m) of point p from the convex core: the largest face-plane distance when
/// inside (negative), else the distance to the nearest face p lies in front of.
double core_distance(const CoreView3& core, const Vec3& p) {
    double outside = std::numeric_limits<double>::infinity();
    double deepest = -std::numeric_limits<double>::infinity();
    for (int f = 0; f < core.face_count; ++f) {
        const int v0 = core.face_begin[f], n = core.face_begin[f + 1] - v0;
        const auto vertex = [&](std::size_t i) -> const Vec3& {
            return core.vertex[core.face_vertex[v0 + static_cast<int>(i)]];
        };
        const double h = (p - vertex(0)).dot(core.face_normal[f]);
        deepest = std::max(deepest, h);
        if (h > 0.0)
            outside =
                std::min(outside, geometry::point_convex_polygon(p, static_cast<std::size_t>(n),
                                                                 vertex, core.face_normal[f])
                                      .distance);
    }
    return deepest <= 0.0 ? deepest : outside;
}

} // namespace

double vertex_overlap(const World3& world, int a, int v, int b) {
    const Grains3& g = world.grains();
    const Vec3& p = g.world_vertex[g.vertex_begin[a] + v];
    return g.radius[a] + g.radius[b] - core_distance(g.core(b), p);
}

void Guard3::check(const World3& world) {
    if (!settings_.enabled) return;
    check_finite(world);
    check_displacement(world);
    check_overlap(world);
    energy_.observe(world.kinetic_energy(), world.step_count(), settings_);
}

void Guard3::check_finite(const World3& world) const {
    check_finite_state(world.grains(), world.step_count(), non_finite_quantity);
}

void Guard3::check_displacement(const World3& world) const {
    check_step_displacement(world.grains(), world.config().time_step,
                            settings_.max_step_displacement, world.step_count());
}

void Guard3::check_overlap(const World3& world) const {
    const Grains3& g = world.grains();
    const ContactCandidates3& c = world.candidates();
    const auto worst = [&](int k, int& vertex_grain, int& vertex, double& overlap) {
        const int a = c.grain_a[k], b = c.grain_b[k];
        const double reach = g.bound_radius[a] + g.bound_radius[b];
        overlap = -std::numeric_limits<double>::infinity();
        if ((g.position[a] - g.position[b]).squaredNorm() >= reach * reach) return;
        for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}})
            for (int v = 0; v < g.vertex_begin[from + 1] - g.vertex_begin[from]; ++v) {
                const double d = vertex_overlap(world, from, v, to);
                if (d > overlap) overlap = d, vertex_grain = from, vertex = v;
            }
    };
    const auto limit = [&](int k) {
        return settings_.max_overlap * (g.radius[c.grain_a[k]] + g.radius[c.grain_b[k]]);
    };
    const int k = first_failing(c.size(), [&](int k) {
        int grain = 0, vertex = 0;
        double overlap = 0.0;
        worst(k, grain, vertex, overlap);
        return overlap > limit(k);
    });
    if (k == c.size()) return;
    int grain = 0, vertex = 0;
    double overlap = 0.0;
    worst(k, grain, vertex, overlap);
    const int other = grain == c.grain_a[k] ? c.grain_b[k] : c.grain_a[k];
    throw PenetrationError(fmt::format(
        "step {}: grain {} (its core vertex {}) overlaps grain {} by {:.4g} m, more than {:g} x "
        "(r_a + r_b) = {:.4g} m: the vertex is entering the other core (stiffer contacts, a "
        "smaller time step or a larger sweep radius)",
        world.step_count(), grain, vertex, other, overlap, settings_.max_overlap, limit(k)));
}

} // namespace thermodem::dem
