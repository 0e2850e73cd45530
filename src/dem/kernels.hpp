// The per-interaction force kernels of one DEM step, templated on the law so that the law
// table (laws/law_table.cpp) instantiates one kernel per keyword. Each kernel writes the
// result of every interaction into that interaction's slot (no accumulation, no atomics);
// World::gather_forces then sums per grain in a fixed order, so results are bitwise identical
// at any thread count.
#pragma once

#include "dem/bonds.hpp"
#include "dem/broad_phase.hpp"
#include "dem/contacts.hpp"
#include "dem/grains.hpp"
#include "dem/laws/contact_params.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/platen.hpp"
#include "geometry/convex_closest_point.hpp"

#include <cmath>
#include <vector>

namespace thermodem::dem {

/// Velocity of grain g's material point at p (m/s).
inline Vec2 point_velocity(const Grains& g, int i, const Vec2& p) {
    return g.velocity[i] + cross(g.angular_velocity[i], p - g.position[i]);
}

/// A pair that does not touch: no force, no spring. Writes only when it touched before.
inline void clear_contact(ContactList& c, int k) {
    if (!c.touching[k]) return;
    c.touching[k] = 0;
    c.spring[k] = Vec2::Zero();
    c.wrench[2 * k] = c.wrench[2 * k + 1] = Wrench{};
}

/// Closest point of grain j's core to the world point p, starting from the core edge
/// `start_edge` (global vertex index) found in the previous step. Edge indices are global.
inline geometry::ClosestBoundaryPoint closest_core_point(const Grains& grains, int j, const Vec2& p,
                                                         int start_edge) {
    const int first = grains.vertex_begin[j];
    const int n = grains.vertex_begin[j + 1] - first;
    const Vec2* v = &grains.world_vertex[first];
    geometry::ClosestBoundaryPoint q;
    if (!geometry::walk_to_closest_point(v, &grains.edge_inverse_length[first], n,
                                         start_edge - first, p, q))
        q = geometry::closest_point_by_search(v, n, start_edge - first, p);
    q.edge += first;
    return q;
}

template <class Law>
void contact_kernel(const Grains& grains, ContactList& c, const std::vector<ContactParams>& params,
                    double dt) {
    const int n = c.size();
#pragma omp parallel for schedule(static)
    for (int k = 0; k < n; ++k) {
        const int i = c.vertex_grain[k], j = c.edge_grain[k];
        const Vec2& p = grains.world_vertex[c.vertex[k]];
        const double ri = grains.radius[i], rj = grains.radius[j];
        // Cheap rejection: the vertex is farther from j's centre than j's core can reach.
        const double reach = grains.bound_radius[j] + ri + rj;
        if ((p - grains.position[j]).squaredNorm() >= reach * reach) {
            clear_contact(c, k);
            continue;
        }
        const geometry::ClosestBoundaryPoint q = closest_core_point(grains, j, p, c.edge[k]);
        c.edge[k] = q.edge;
        const double overlap = ri + rj - q.distance;
        if (overlap <= 0.0) {
            clear_contact(c, k);
            continue;
        }
        const Vec2 point = 0.5 * (p + q.point) + 0.5 * (rj - ri) * q.normal;
        const Vec2 vrel = point_velocity(grains, i, point) - point_velocity(grains, j, point);
        const ContactParams& law_params = params[c.pair_params[k]];
        // The reduced mass only enters viscous damping; skip its division when there is none.
        double reduced_mass = 0.0;
        if (law_params.damping_ratio > 0.0) {
            const double mi = grains.mass[i], mj = grains.mass[j];
            reduced_mass = mi * mj / (mi + mj);
        }
        const ContactKinematics<2> kin{q.normal, overlap, vrel, reduced_mass, dt};
        const auto out = Law::evaluate(kin, law_params, c.spring[k]);
        c.touching[k] = 1;
        c.point[k] = point;
        c.wrench[2 * k] = {out.force, cross(point - grains.position[i], out.force)};
        c.wrench[2 * k + 1] = {-out.force, cross(point - grains.position[j], -out.force)};
    }
}

template <class Law>
void platen_kernel(const Grains& grains, PlatenContactList& c, const std::vector<Platen>& platens,
                   double dt) {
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
        const Vec2 vrel = point_velocity(grains, g, point) - pl.velocity;
        const ContactKinematics<2> kin{pl.normal, overlap, vrel, grains.mass[g], dt};
        const auto out = Law::evaluate(kin, pl.params, c.spring[k]);
        c.touching[k] = 1;
        c.force[k] = out.force;
        c.point[k] = point;
        c.torque[k] = cross(point - grains.position[g], out.force);
    }
}

/// Bond kernel: strains at the two Gauss points, tractions from the law, breakage flag.
/// `just_broken[b]` is set to 1 for bonds that break in this step (their force is zero).
template <class Law>
void bond_kernel(const Grains& grains, Bonds& b, const std::vector<BondParams>& params,
                 std::vector<std::uint8_t>& just_broken) {
    const int n = b.size();
#pragma omp parallel for schedule(static)
    for (int k = 0; k < n; ++k) {
        just_broken[k] = 0;
        if (b.broken[k]) continue;
        const int ia = b.grain_a[k], ib = b.grain_b[k];
        // cos θ, sin θ of this step (World::update_world_vertices)
        const double ca = grains.rotation[ia].x(), sa = grains.rotation[ia].y();
        const double cb = grains.rotation[ib].x(), sb = grains.rotation[ib].y();
        const Vec2 normal =
            (rotate(b.normal_a[k], ca, sa) - rotate(b.normal_b[k], cb, sb)).normalized();
        const Vec2 tangent = perp(normal);
        const double rest_gap = grains.radius[ia] + grains.radius[ib];
        const double inverse_length0 = b.inverse_length0[k];
        const BondParams& p = params[b.pair_params[k]];
        double criterion = 0.0;
        double torque_a = 0.0, torque_b = 0.0;
        for (int q = 0; q < 2; ++q) {
            const Vec2 pa = grains.position[ia] + rotate(b.anchor_a[k][q], ca, sa);
            const Vec2 pb = grains.position[ib] + rotate(b.anchor_b[k][q], cb, sb);
            const Vec2 gap = pb - pa;
            const double en = (gap.dot(normal) - rest_gap) * inverse_length0;
            const double et = gap.dot(tangent) * inverse_length0;
            const BondTraction t = Law::evaluate(en, et, p);
            criterion = std::max(criterion, t.criterion);
            const Vec2 f = -0.5 * b.area[k] * (t.normal * normal + t.tangential * tangent);
            const Vec2 point = 0.5 * (pa + pb);
            b.normal_strain[k][q] = en;
            b.tangential_strain[k][q] = et;
            b.point[k][q] = point;
            b.force[k][q] = f;
            torque_a += cross(point - grains.position[ia], -f);
            torque_b += cross(point - grains.position[ib], f);
        }
        if (criterion > 1.0) {
            just_broken[k] = 1;
            b.force[k] = {Vec2::Zero(), Vec2::Zero()};
            b.wrench[2 * k] = b.wrench[2 * k + 1] = Wrench{};
            continue;
        }
        const Vec2 on_b = b.force[k][0] + b.force[k][1];
        b.wrench[2 * k] = {-on_b, torque_a};
        b.wrench[2 * k + 1] = {on_b, torque_b};
    }
}

} // namespace thermodem::dem
