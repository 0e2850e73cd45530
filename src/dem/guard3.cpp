#include "dem/guard3.hpp"

#include "common/errors.hpp"
#include "dem/world3.hpp"
#include "geometry/distance3.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace thermodem::dem {

namespace {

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

/// The face of `core` whose outward normal points most nearly toward `toward` from `from`
/// (two mass centres): between two grains that shared a face, that face; the plane that
/// separates most of the other grain's vertices from this core.
int face_toward(const CoreView3& core, const Vec3& from, const Vec3& toward) {
    const Vec3 d = toward - from;
    int best = 0;
    double most = -std::numeric_limits<double>::infinity();
    for (int f = 0; f < core.face_count; ++f) {
        const double along = core.face_normal[f].dot(d);
        if (along > most) most = along, best = f;
    }
    return best;
}

/// Whether point p is nearer than `limit` (m) to the convex core, or inside it: the
/// question of the overlap check, answered by core_distance only where it must be. The
/// distance from a convex core is at least every face-plane distance h_f (a point outside
/// the plane of f is at least h_f from every point behind it), so a face with h_f >= limit
/// settles "no" exactly after one dot product. The faces are tried from `first` on (the
/// face toward p's grain, which settles most vertices of a candidate pair at once); the
/// answer does not depend on the order. A negative limit (max_overlap > 1: a depth inside
/// is allowed) is settled the same way: inside, the distance is the largest h_f.
bool core_nearer_than(const CoreView3& core, const Vec3& p, double limit, int first) {
    const auto separates = [&](int f) {
        return (p - core.vertex[core.face_vertex[core.face_begin[f]]]).dot(core.face_normal[f]) >=
               limit;
    };
    if (separates(first)) return false;
    for (int f = 0; f < core.face_count; ++f)
        if (f != first && separates(f)) return false;
    return core_distance(core, p) < limit;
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
    check_finite_state(world.grains(), world.step_count(),
                       [](const Grains3& g, int i) { return g.non_finite_quantity(i); });
}

void Guard3::check_displacement(const World3& world) const {
    check_step_displacement(world.grains(), world.config().time_step,
                            settings_.max_step_displacement, world.step_count());
}

void Guard3::check_overlap(const World3& world) const {
    const Grains3& g = world.grains();
    const ContactCandidates3& c = world.candidates();
    const auto spheres_apart = [&](int k) {
        const int a = c.grain_a[k], b = c.grain_b[k];
        const double reach = g.bound_radius[a] + g.bound_radius[b];
        return (g.position[a] - g.position[b]).squaredNorm() >= reach * reach;
    };
    // The deepest vertex of a failing pair (its spheres overlap), for the message.
    const auto worst = [&](int k, int& vertex_grain, int& vertex, double& overlap) {
        const int a = c.grain_a[k], b = c.grain_b[k];
        overlap = -std::numeric_limits<double>::infinity();
        for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}})
            for (int v = 0; v < g.vertex_begin[from + 1] - g.vertex_begin[from]; ++v) {
                const double d = vertex_overlap(world, from, v, to);
                if (d > overlap) overlap = d, vertex_grain = from, vertex = v;
            }
    };
    const auto limit = [&](int k) {
        return settings_.max_overlap * (g.radius[c.grain_a[k]] + g.radius[c.grain_b[k]]);
    };
    // δ > max_overlap (r_a + r_b) ⇔ d < (1 − max_overlap)(r_a + r_b): the exact test of
    // core_nearer_than, without the distance of every vertex; `worst` then names the vertex.
    const auto fails = [&](int k) {
        if (spheres_apart(k)) return false;
        const int a = c.grain_a[k], b = c.grain_b[k];
        const double nearer = g.radius[a] + g.radius[b] - limit(k);
        for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
            const CoreView3 core = g.core(to);
            const int first = face_toward(core, g.position[to], g.position[from]);
            for (int v = g.vertex_begin[from]; v < g.vertex_begin[from + 1]; ++v)
                if (core_nearer_than(core, g.world_vertex[v], nearer, first)) return true;
        }
        return false;
    };
    const int k = first_failing(c.size(), fails);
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
