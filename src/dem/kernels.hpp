// The per-interaction force kernels of one DEM step, templated on the law so that the law
// table (laws/law_table.cpp) instantiates one kernel per keyword. Each kernel writes the
// result of every interaction into that interaction's slot (no accumulation, no atomics); the
// engine's gather (Engine::step, dem/engine_impl.hpp) then sums per grain in a fixed order, so
// results are bitwise identical at any thread count.
#pragma once

#include "dem/bonds.hpp"
#include "dem/broad_phase.hpp"
#include "dem/contacts.hpp"
#include "dem/grains.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/laws/mechsys_bond.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/platen.hpp"
#include "geometry/convex_closest_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace thermodem::dem {

/// Read-only raw pointers to the grain arrays a kernel reads. Kernels work through these
/// rather than the vectors: their byte stores (flags) may alias anything, which would make the
/// compiler reload every vector's data pointer after each store.
struct GrainView {
    const Vec2* position;
    const Vec2* velocity;
    const double* angular_velocity;
    const double* radius;
    const double* mass;
    const int* vertex_begin;
    const Vec2* world_vertex;
    const double* edge_inverse_length;
    const Vec2* rotation;
    const double* travel;

    explicit GrainView(const Grains& g)
        : position(g.position.data()), velocity(g.velocity.data()),
          angular_velocity(g.angular_velocity.data()), radius(g.radius.data()), mass(g.mass.data()),
          vertex_begin(g.vertex_begin.data()), world_vertex(g.world_vertex.data()),
          edge_inverse_length(g.edge_inverse_length.data()), rotation(g.rotation.data()),
          travel(g.travel.data()) {}

    /// Velocity of grain i's material point at p (m/s).
    Vec2 point_velocity(int i, const Vec2& p) const {
        return velocity[i] + cross(angular_velocity[i], p - position[i]);
    }
};

/// Closest point of grain j's core to the world point p, starting from the core edge
/// `start_edge` (global vertex index) found in the previous step. Edge indices are global.
inline geometry::ClosestBoundaryPoint closest_core_point(const GrainView& grains, int j,
                                                         const Vec2& p, int start_edge) {
    const int first = grains.vertex_begin[j];
    const int n = grains.vertex_begin[j + 1] - first;
    const Vec2* v = grains.world_vertex + first;
    geometry::ClosestBoundaryPoint q;
    if (!geometry::walk_to_closest_point(v, grains.edge_inverse_length + first, n,
                                         start_edge - first, p, q))
        q = geometry::closest_point_by_search(v, n, start_edge - first, p);
    q.edge += first;
    return q;
}

/// The guard's overlap of a vertex p against grain j's core, whose closest boundary
/// point is q: r_i + r_j − d outside the core, r_i + r_j + d inside it (deeper than any distance
/// to the boundary says). Only a point the walk could not certify can be inside.
inline double guard_overlap(const GrainView& grains, int j, const Vec2& p,
                            const geometry::ClosestBoundaryPoint& q, double reach) {
    const int first = grains.vertex_begin[j];
    const int n = grains.vertex_begin[j + 1] - first;
    const bool inside = !q.outside && geometry::polygon_contains(grains.world_vertex + first, n, p);
    return inside ? reach + q.distance : reach - q.distance;
}

/// guard_overlap of pair k as the contact kernel saw it (before the next step's world-vertex
/// update, starting from the closest edge it found), for the guard's message.
inline double contact_guard_overlap(const Grains& grain_arrays, const ContactList& c, int k) {
    const GrainView grains(grain_arrays);
    const int i = c.vertex_grain[k], j = c.edge_grain[k];
    const Vec2 p = grains.world_vertex[c.vertex[k]];
    const double reach = grains.radius[i] + grains.radius[j];
    return guard_overlap(grains, j, p, closest_core_point(grains, j, p, c.edge[k]), reach);
}

/// True while a pair found apart cannot touch yet: `travel` (the sum of its two grains'
/// travels) plus the current sweep radii is still below its bound (ContactList::apart_until).
inline bool still_apart(double travel, double ri, double rj, double apart_until) {
    return travel + ri + rj < apart_until;
}

/// Contact kernel. Also the guard's overlap check (Guard::check_overlap) on the steps it checks,
/// where `overlap_limit` is finite: returns the lowest pair index whose overlap exceeds
/// overlap_limit × (r_i + r_j), counting a vertex inside the other core as r_i + r_j + depth,
/// or the pair count when none does (a min reduction: the same at any thread count).
template <class Law>
int contact_kernel(const Grains& grain_arrays, ContactList& c,
                   const std::vector<typename Law::Params>& params, double dt,
                   double overlap_limit) {
    const GrainView grains(grain_arrays);
    // Raw pointers for the same reason as GrainView (the touching flags are bytes).
    const int* vertex_grain = c.vertex_grain.data();
    const int* edge_grain = c.edge_grain.data();
    const int* vertex = c.vertex.data();
    const int* pair_params = c.pair_params.data();
    int* edge = c.edge.data();
    Vec2* spring = c.spring.data();
    double* apart_until = c.apart_until.data();
    std::uint8_t* touching = c.touching.data();
    Vec2* contact_point = c.point.data();
    Wrench* wrench = c.wrench.data();
    // A pair that does not touch: no force, no spring. Writes only when it touched before.
    const auto clear = [&](int k) {
        if (!touching[k]) return;
        touching[k] = 0;
        spring[k] = Vec2::Zero();
        wrench[2 * k] = wrench[2 * k + 1] = Wrench{};
    };
    const int n = c.size();
    const bool check_overlap = overlap_limit < std::numeric_limits<double>::infinity();
    int first_overlapping = n;
#pragma omp parallel for schedule(static) reduction(min : first_overlapping)
    for (int k = 0; k < n; ++k) {
        const int i = vertex_grain[k], j = edge_grain[k];
        const double ri = grains.radius[i], rj = grains.radius[j];
        // A pair found apart by d − (r_i + r_j) cannot touch before the two grains have
        // travelled that far between them: skip it (it stays cleared, as evaluating it would
        // leave it). The guard's overlap of such a pair is negative as well.
        const double travel = grains.travel[i] + grains.travel[j];
        if (still_apart(travel, ri, rj, apart_until[k])) continue;
        const Vec2 p = grains.world_vertex[vertex[k]];
        // No bounding-circle rejection first: the broad phase keeps only pairs within the
        // Verlet skin of touching (or inside), so it would hardly ever reject.
        const geometry::ClosestBoundaryPoint q = closest_core_point(grains, j, p, edge[k]);
        edge[k] = q.edge;
        // Before the touching test: a vertex deeper inside than r_i + r_j does not touch.
        if (check_overlap && guard_overlap(grains, j, p, q, ri + rj) > overlap_limit * (ri + rj))
            first_overlapping = std::min(first_overlapping, k);
        const double overlap = ri + rj - q.distance;
        if (overlap <= 0.0) {
            clear(k);
            // Only a distance the walk certified as outside the core bounds the approach. The
            // factor keeps the bound safe from rounding in the sums (relative 1e-16).
            if (q.outside) apart_until[k] = (1.0 - 1e-9) * (travel + q.distance);
            continue;
        }
        const Vec2 point = 0.5 * (p + q.point) + 0.5 * (rj - ri) * q.normal;
        const Vec2 vrel = grains.point_velocity(i, point) - grains.point_velocity(j, point);
        const typename Law::Params& law_params = params[pair_params[k]];
        // Skip the reduced mass's division when the law does not read it.
        double reduced_mass = 0.0;
        if (Law::uses_effective_mass(law_params)) {
            const double mi = grains.mass[i], mj = grains.mass[j];
            reduced_mass = mi * mj / (mi + mj);
        }
        const ContactKinematics<2> kin{q.normal, overlap, vrel, reduced_mass, dt};
        const auto out = Law::evaluate(kin, law_params, spring[k]);
        touching[k] = 1;
        contact_point[k] = point;
        wrench[2 * k] = {out.force, cross(point - grains.position[i], out.force)};
        wrench[2 * k + 1] = {-out.force, cross(point - grains.position[j], -out.force)};
    }
    return first_overlapping;
}

template <class Law>
void platen_kernel(const Grains& grains, PlatenContactList& c, const std::vector<Platen>& platens,
                   const std::vector<typename Law::Params>& platen_params, double dt) {
    const GrainView view(grains);
    const int n = c.size();
#pragma omp parallel for schedule(static)
    for (int k = 0; k < n; ++k) {
        const int g = c.grain[k];
        const Platen& pl = platens[c.platen[k]];
        const Vec2& p = grains.world_vertex[c.vertex[k]];
        const double overlap = grains.radius[g] - pl.distance(p);
        if (overlap <= 0.0) {
            c.touching[k] = 0;
            c.force[k] = Vec2::Zero();
            c.torque[k] = 0.0;
            c.spring[k] = Vec2::Zero();
            continue;
        }
        const Vec2 point = p - (grains.radius[g] - 0.5 * overlap) * pl.normal;
        const Vec2 vrel = view.point_velocity(g, point) - pl.velocity;
        const ContactKinematics<2> kin{pl.normal, overlap, vrel, grains.mass[g], dt};
        const auto out = Law::evaluate(kin, platen_params[c.platen[k]], c.spring[k]);
        c.touching[k] = 1;
        c.force[k] = out.force;
        c.point[k] = point;
        c.torque[k] = cross(point - grains.position[g], out.force);
    }
}

/// Bond kernel: strains at the two Gauss points, tractions from the law, breakage flag.
/// `just_broken[b]` is set to 1 for bonds that break in this step (their force is zero).
template <class Law>
void bond_kernel(const Grains& grain_arrays, Bonds& b,
                 const std::vector<typename Law::Params>& params,
                 std::vector<std::uint8_t>& just_broken_flags) {
    const GrainView grains(grain_arrays);
    // Raw pointers for the same reason as GrainView (the flags are bytes).
    const std::uint8_t* broken = b.broken.data();
    std::uint8_t* just_broken = just_broken_flags.data();
    const int* grain_a = b.grain_a.data();
    const int* grain_b = b.grain_b.data();
    const Vec2* normal_a = b.normal_a.data();
    const Vec2* normal_b = b.normal_b.data();
    const std::array<Vec2, 2>* anchor_a = b.anchor_a.data();
    const std::array<Vec2, 2>* anchor_b = b.anchor_b.data();
    const double* area = b.area.data();
    const double* inverse_length0 = b.inverse_length0.data();
    const int* pair_params = b.pair_params.data();
    std::array<double, 2>* normal_strain = b.normal_strain.data();
    std::array<double, 2>* tangential_strain = b.tangential_strain.data();
    std::array<Vec2, 2>* bond_point = b.point.data();
    std::array<Vec2, 2>* force = b.force.data();
    Wrench* wrench = b.wrench.data();
    const int n = b.size();
#pragma omp parallel for schedule(static)
    for (int k = 0; k < n; ++k) {
        just_broken[k] = 0;
        if (broken[k]) continue;
        const int ia = grain_a[k], ib = grain_b[k];
        // cos θ, sin θ of this step (World::update_geometry)
        const double ca = grains.rotation[ia].x(), sa = grains.rotation[ia].y();
        const double cb = grains.rotation[ib].x(), sb = grains.rotation[ib].y();
        const Vec2 normal =
            (rotate(normal_a[k], ca, sa) - rotate(normal_b[k], cb, sb)).normalized();
        const Vec2 tangent = perp(normal);
        const double rest_gap = grains.radius[ia] + grains.radius[ib];
        const double inv_length0 = inverse_length0[k];
        const double face_area = area[k];
        const typename Law::Params& p = params[pair_params[k]];
        double criterion = 0.0;
        double torque_a = 0.0, torque_b = 0.0;
        // Two branches rather than one loop of strains then one of tractions: the per-point
        // branch keeps the operation order (and so the rounding) the laws have always had.
        if constexpr (!evaluated_at_face_centre<Law>) {
            // the law at each Gauss point
            for (int q = 0; q < 2; ++q) {
                const Vec2 pa = grains.position[ia] + rotate(anchor_a[k][q], ca, sa);
                const Vec2 pb = grains.position[ib] + rotate(anchor_b[k][q], cb, sb);
                const Vec2 gap = pb - pa;
                const double en = (gap.dot(normal) - rest_gap) * inv_length0;
                const double et = gap.dot(tangent) * inv_length0;
                const BondTraction t = Law::evaluate(en, et, p);
                criterion = std::max(criterion, t.criterion);
                const Vec2 f = -0.5 * face_area * (t.normal * normal + t.tangential * tangent);
                const Vec2 point = 0.5 * (pa + pb);
                normal_strain[k][q] = en;
                tangential_strain[k][q] = et;
                bond_point[k][q] = point;
                force[k][q] = f;
                torque_a += cross(point - grains.position[ia], -f);
                torque_b += cross(point - grains.position[ib], f);
            }
        } else {
            // the law at the face centre: both Gauss points take the mean of their strains
            std::array<Vec2, 2> point;
            for (int q = 0; q < 2; ++q) {
                const Vec2 pa = grains.position[ia] + rotate(anchor_a[k][q], ca, sa);
                const Vec2 pb = grains.position[ib] + rotate(anchor_b[k][q], cb, sb);
                const Vec2 gap = pb - pa;
                normal_strain[k][q] = (gap.dot(normal) - rest_gap) * inv_length0;
                tangential_strain[k][q] = gap.dot(tangent) * inv_length0;
                point[q] = bond_point[k][q] = 0.5 * (pa + pb);
            }
            const BondTraction t =
                Law::evaluate(0.5 * (normal_strain[k][0] + normal_strain[k][1]),
                              0.5 * (tangential_strain[k][0] + tangential_strain[k][1]), p);
            criterion = t.criterion;
            const Vec2 f = -0.5 * face_area * (t.normal * normal + t.tangential * tangent);
            for (int q = 0; q < 2; ++q) {
                force[k][q] = f;
                torque_a += cross(point[q] - grains.position[ia], -f);
                torque_b += cross(point[q] - grains.position[ib], f);
            }
        }
        if (criterion > 1.0) {
            just_broken[k] = 1;
            force[k] = {Vec2::Zero(), Vec2::Zero()};
            wrench[2 * k] = wrench[2 * k + 1] = Wrench{};
            continue;
        }
        const Vec2 on_b = force[k][0] + force[k][1];
        wrench[2 * k] = {-on_b, torque_a};
        wrench[2 * k + 1] = {on_b, torque_b};
    }
}

/// The normal of bond k from grain a to grain b in the world frame, as the bond kernel
/// computes it (the mean of the two rotated face normals).
inline Vec2 bond_normal(const Grains& g, const Bonds& b, int k) {
    const Vec2& ra = g.rotation[b.grain_a[k]];
    const Vec2& rb = g.rotation[b.grain_b[k]];
    return (rotate(b.normal_a[k], ra.x(), ra.y()) - rotate(b.normal_b[k], rb.x(), rb.y()))
        .normalized();
}

/// The Gauss point at which bond k failed and whether its crack is tensile, by the law's own
/// criterion on the strains it saw in its last step (World::record_breakage).
template <class Law>
BondFailure bond_failure(const Bonds& b, int k, const typename Law::Params& params) {
    std::array<double, 2> en = b.normal_strain[k], et = b.tangential_strain[k];
    if constexpr (evaluated_at_face_centre<Law>)
        en[0] = en[1] = 0.5 * (en[0] + en[1]), et[0] = et[1] = 0.5 * (et[0] + et[1]);
    const BondTraction t0 = Law::evaluate(en[0], et[0], params);
    const BondTraction t1 = Law::evaluate(en[1], et[1], params);
    const int q = t1.criterion > t0.criterion ? 1 : 0;
    const BondTraction& t = q ? t1 : t0;
    return {q, t.opening > 0.0 && t.opening >= 0.5 * t.criterion};
}

} // namespace thermodem::dem
