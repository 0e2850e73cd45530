#include "dem/guard3.hpp"

#include "common/errors.hpp"
#include "dem/world3.hpp"
#include "geometry/distance3.hpp"

#include <algorithm>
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

/// The face of a core that the overlap check tries first: the one whose outward normal
/// points most nearly from the core's mass centre toward the other grain's. Between two
/// grains that shared a face, that face: its plane separates most of the other grain's
/// vertices from this core.
struct FirstFace {
    int index;
    Vec3 on_plane, normal;
    /// Whether p lies on the outer side of the face's plane by at least `distance` (m).
    bool beyond(const Vec3& p, double distance) const {
        return (p - on_plane).dot(normal) >= distance;
    }
};

FirstFace face_toward(const CoreView3& core, const Vec3& centre, const Vec3& toward) {
    const Vec3 d = toward - centre;
    int best = 0;
    double most = -std::numeric_limits<double>::infinity();
    for (int f = 0; f < core.face_count; ++f) {
        const double along = core.face_normal[f].dot(d);
        if (along > most) most = along, best = f;
    }
    return {best, core.vertex[core.face_vertex[core.face_begin[best]]], core.face_normal[best]};
}

/// Whether point p is nearer than `limit` (m) to the convex core, or inside it: the
/// question of the overlap check, answered by core_distance only where it must be. The
/// distance from a convex core is at least every face-plane distance h_f (a point outside
/// the plane of f is at least h_f from every point behind it), so a face with h_f >= limit
/// settles "no" exactly after one dot product. The caller has tried the face `tried` (the
/// FirstFace, which settles most vertices of a candidate pair at once); the others follow in
/// order, and the answer does not depend on the order. A negative limit (max_overlap > 1: a
/// depth inside is allowed) is settled the same way: inside, the distance is the largest h_f.
bool core_nearer_than(const CoreView3& core, const Vec3& p, double limit, int tried) {
    for (int f = 0; f < core.face_count; ++f)
        if (f != tried &&
            (p - core.vertex[core.face_vertex[core.face_begin[f]]]).dot(core.face_normal[f]) >=
                limit)
            return false;
    return core_distance(core, p) < limit;
}

/// Whether the segment [p, q] has points with h_f < offset for every face plane of the core
/// (h_f the signed distance along the outward normal): the segment clipped by the planes moved out
/// by `offset` (Cyrus–Beck), non-empty. For offset <= 0 those planes bound exactly the points at
/// depth more than −offset inside the core.
bool clip_is_inside(const CoreView3& core, const Vec3& p, const Vec3& q, double offset) {
    double enter = 0.0, leave = 1.0;
    for (int f = 0; f < core.face_count; ++f) {
        const Vec3& on_plane = core.vertex[core.face_vertex[core.face_begin[f]]];
        const double hp = (p - on_plane).dot(core.face_normal[f]) - offset;
        const double hq = (q - on_plane).dot(core.face_normal[f]) - offset;
        if (hp >= 0.0 && hq >= 0.0) return false;
        if (hp >= 0.0)
            enter = std::max(enter, hp / (hp - hq));
        else if (hq >= 0.0)
            leave = std::min(leave, hp / (hp - hq));
        if (enter >= leave) return false;
    }
    return true;
}

/// Whether the segment [p, q] (a core edge of the other grain) has a point nearer than
/// `limit` (m) to the convex core or inside it, for a segment whose end points have none (the
/// vertex check answers for them): two cores crossing edge through edge. For limit <= 0 the
/// clip is the answer. For a positive limit, the planes moved out by `limit` bound a
/// superset of the points within `limit`; what passes is settled exactly: the segment enters
/// the core, or it is nearer than `limit` to one of the core's edges (with its end points
/// farther, a segment outside a convex core is nearest to it at an edge of the core).
bool segment_nearer_than(const CoreView3& core, const Vec3& p, const Vec3& q, double limit) {
    if (!clip_is_inside(core, p, q, limit)) return false;
    if (limit <= 0.0 || clip_is_inside(core, p, q, 0.0)) return true;
    for (int e = 0; e < core.edge_count; ++e)
        if (geometry::segment_segment(p, q, core.vertex[core.edge[e][0]],
                                      core.vertex[core.edge[e][1]])
                .distance < limit)
            return true;
    return false;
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
    // core_nearer_than for the vertices of each grain against the other core, then of
    // segment_nearer_than for its edges (cores crossing edge through edge, no vertex inside),
    // without the distance of every vertex; `worst` then names the vertex. Every vertex beyond
    // the face toward this grain (h >= the distance allowed) puts every point of its edges
    // there too (h is linear along an edge): most pairs have no edge to test.
    const auto nearer = [&](int k) {
        return g.radius[c.grain_a[k]] + g.radius[c.grain_b[k]] - limit(k);
    };
    // The first edge of `from` (its index, or −1) nearer than `near` to the core of `to`;
    // unless `all_edges`, those with both ends beyond the first face are skipped.
    const auto crossing_edge = [&](int from, int to, double near, bool all_edges) {
        const CoreView3 core = g.core(to);
        const FirstFace first = face_toward(core, g.position[to], g.position[from]);
        const Vec3* vertex = g.world_vertex.data() + g.vertex_begin[from];
        for (int e = g.edge_begin[from]; e < g.edge_begin[from + 1]; ++e) {
            const auto [v, w] = g.edge[e];
            if (!all_edges && first.beyond(vertex[v], near) && first.beyond(vertex[w], near))
                continue;
            if (segment_nearer_than(core, vertex[v], vertex[w], near))
                return e - g.edge_begin[from];
        }
        return -1;
    };
    const auto fails = [&](int k) {
        if (spheres_apart(k)) return false;
        const int a = c.grain_a[k], b = c.grain_b[k];
        const double near = nearer(k);
        for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
            const CoreView3 core = g.core(to);
            const FirstFace first = face_toward(core, g.position[to], g.position[from]);
            bool all_beyond_first = true;
            for (int v = g.vertex_begin[from]; v < g.vertex_begin[from + 1]; ++v) {
                if (first.beyond(g.world_vertex[v], near)) continue;
                all_beyond_first = false;
                if (core_nearer_than(core, g.world_vertex[v], near, first.index)) return true;
            }
            if (!all_beyond_first && crossing_edge(from, to, near, false) >= 0) return true;
        }
        return false;
    };
    const int k = first_failing(c.size(), fails);
    if (k == c.size()) return;
    int grain = 0, vertex = 0;
    double overlap = 0.0;
    worst(k, grain, vertex, overlap);
    const int other = grain == c.grain_a[k] ? c.grain_b[k] : c.grain_a[k];
    // The edge that fails, where no vertex does (a vertex at the bound to the last bit, which
    // fails() and `worst` may judge apart, is named as a vertex).
    const int a = c.grain_a[k], b = c.grain_b[k];
    int from = a, to = b, edge = -1;
    if (!(overlap > limit(k))) {
        edge = crossing_edge(a, b, nearer(k), true);
        if (edge < 0) from = b, to = a, edge = crossing_edge(b, a, nearer(k), true);
    }
    if (edge < 0)
        throw PenetrationError(fmt::format(
            "step {}: grain {} (its core vertex {}) overlaps grain {} by {:.4g} m, more than {:g} "
            "x (r_a + r_b) = {:.4g} m: the vertex is entering the other core (stiffer contacts, a "
            "smaller time step or a larger sweep radius)",
            world.step_count(), grain, vertex, other, overlap, settings_.max_overlap, limit(k)));
    const auto [v, w] = g.edge[g.edge_begin[from] + edge];
    throw PenetrationError(fmt::format(
        "step {}: grain {} (its core edge from vertex {} to vertex {}) overlaps grain {} by more "
        "than {:g} x (r_a + r_b) = {:.4g} m, no core vertex of either that far in: the cores "
        "cross edge through edge (stiffer contacts, a smaller time step or a larger sweep "
        "radius)",
        world.step_count(), from, v, w, to, settings_.max_overlap, limit(k)));
}

} // namespace thermodem::dem
