// A 3D cohesive bond at a shared polygonal face: the strains at the face's four quadrature
// points (geometry/face_quadrature.hpp) and the bond law's tractions there.
//
// At each point q, with anchors p_a,q on a's core and p_b,q on b's core (world frame) and the
// bond normal n from a to b (the mean of the two grains' rotated face normals, as in 2D):
//   g = p_b,q − p_a,q,  ε_n = (g·n − (r_a + r_b))/L0,  ε_t = (g − (g·n) n)/L0  (a vector)
//   f_q = −(A/4) (σ_n n + τ ε_t/|ε_t|)   on b (and −f_q on a), at the midpoint of the anchors,
// with σ_n, τ the law's tractions for ε_n and |ε_t| (laws/strain_bond.hpp: the same laws as in
// 2D, which take the tangential strain's magnitude) and L0 = r_a0 + r_b0. Opening, sliding,
// bending and twisting are all resisted through the four points, with the face's exact area
// and second moments. The bond breaks when the law's criterion exceeds 1 at any point; a law
// evaluated at the face centre (MechSysBond) takes the mean strains at every point.
#pragma once

#include "dem/laws/contact_lanes.hpp"
#include "dem/laws/mechsys_bond.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/wrench.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>

namespace thermodem::dem {

/// One intact bond as its evaluation sees it, in the world frame.
struct FaceBondState3 {
    std::array<Vec3, 4> anchor_a; ///< anchors on a's core (m)
    std::array<Vec3, 4> anchor_b; ///< anchors on b's core (m)
    Vec3 normal;                  ///< unit, from a to b
    double rest_gap;              ///< r_a + r_b (m)
    double inverse_length0;       ///< 1/L0 (1/m)
    double weight;                ///< A/4 (m²)
};

struct FaceBondResult3 {
    std::array<Vec3, 4> point;             ///< application points (m)
    std::array<Vec3, 4> force;             ///< on b at each point (N)
    std::array<double, 4> normal_strain;   ///< ε_n
    std::array<Vec3, 4> tangential_strain; ///< ε_t
    double criterion = 0.0;                ///< the largest of the law's criteria
    bool tensile = false; ///< opening made at least half the criterion at that point
    Wrench3 on_a, on_b;   ///< about the grains' mass centres
};

/// The four points are evaluated side by side: each per-point quantity is an array of four
/// (one lane per point), so the loops over q vectorise (the four points fill one AVX
/// register). Every lane does the arithmetic of the equations above in their written order
/// (dot products as (x x' + y y') + z z', as Eigen sums them), and the wrenches sum the points
/// in the order of q: the bits are those of a point-by-point evaluation
/// (FaceBond3.LanesGiveThePointByPointBits).
template <class Law>
FaceBondResult3 evaluate_face_bond(const FaceBondState3& s, const Vec3& centre_a,
                                   const Vec3& centre_b, const typename Law::Params& params) {
    using Lanes = Lanes4;
    const Vec3& n = s.normal;
    const double inverse_l0 = s.inverse_length0;
    VectorLanes4 point;              // the anchors' midpoints
    Lanes normal_strain, tx, ty, tz; // ε_n, ε_t
    for (int q = 0; q < 4; ++q) {
        const Vec3 &a = s.anchor_a[q], &b = s.anchor_b[q];
        const double gx = b.x() - a.x(), gy = b.y() - a.y(), gz = b.z() - a.z();
        const double along = (gx * n.x() + gy * n.y()) + gz * n.z();
        normal_strain[q] = (along - s.rest_gap) * inverse_l0;
        tx[q] = (gx - along * n.x()) * inverse_l0;
        ty[q] = (gy - along * n.y()) * inverse_l0;
        tz[q] = (gz - along * n.z()) * inverse_l0;
        point.x[q] = 0.5 * (a.x() + b.x());
        point.y[q] = 0.5 * (a.y() + b.y());
        point.z[q] = 0.5 * (a.z() + b.z());
    }
    if constexpr (evaluated_at_face_centre<Law>) {
        double en = 0.0, ex = 0.0, ey = 0.0, ez = 0.0;
        for (int q = 0; q < 4; ++q) {
            en += 0.25 * normal_strain[q];
            ex += 0.25 * tx[q];
            ey += 0.25 * ty[q];
            ez += 0.25 * tz[q];
        }
        normal_strain.fill(en);
        tx.fill(ex);
        ty.fill(ey);
        tz.fill(ez);
    }
    VectorLanes4 force; // on b
    Lanes criterion, opening;
    const double minus_weight = -s.weight;
    for (int q = 0; q < 4; ++q) {
        const double t_norm = std::sqrt((tx[q] * tx[q] + ty[q] * ty[q]) + tz[q] * tz[q]);
        const BondTraction t = Law::evaluate(normal_strain[q], t_norm, params);
        criterion[q] = t.criterion;
        opening[q] = t.opening;
        // the sliding direction ε_t/|ε_t| (zero without sliding), divided in every lane and
        // then selected, so that the loop has no branch
        const bool sliding = t_norm > 0.0;
        const double sx = tx[q] / t_norm, sy = ty[q] / t_norm, sz = tz[q] / t_norm;
        force.x[q] = minus_weight * (t.normal * n.x() + t.tangential * (sliding ? sx : 0.0));
        force.y[q] = minus_weight * (t.normal * n.y() + t.tangential * (sliding ? sy : 0.0));
        force.z[q] = minus_weight * (t.normal * n.z() + t.tangential * (sliding ? sz : 0.0));
    }
    // torques about the centres: (p − c_a) × (−f) on a, (p − c_b) × f on b
    const VectorLanes4 torque_a = cross_lanes(minus_lanes(point, centre_a), negated_lanes(force));
    const VectorLanes4 torque_b = cross_lanes(minus_lanes(point, centre_b), force);
    FaceBondResult3 r;
    for (int q = 0; q < 4; ++q) {
        if (criterion[q] > r.criterion) {
            r.criterion = criterion[q];
            r.tensile = opening[q] >= 0.5 * criterion[q];
        }
        r.point[q] = point.at(q);
        r.force[q] = force.at(q);
        r.normal_strain[q] = normal_strain[q];
        r.tangential_strain[q] = Vec3(tx[q], ty[q], tz[q]);
        r.on_b.force += r.force[q];
        r.on_b.torque += torque_b.at(q);
        r.on_a.force -= r.force[q];
        r.on_a.torque += torque_a.at(q);
    }
    return r;
}

} // namespace thermodem::dem
