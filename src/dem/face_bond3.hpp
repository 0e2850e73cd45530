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

#include "dem/laws/mechsys_bond.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/wrench.hpp"

#include <Eigen/Geometry>
#include <array>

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

template <class Law>
FaceBondResult3 evaluate_face_bond(const FaceBondState3& s, const Vec3& centre_a,
                                   const Vec3& centre_b, const typename Law::Params& params) {
    FaceBondResult3 r;
    for (int q = 0; q < 4; ++q) {
        const Vec3 gap = s.anchor_b[q] - s.anchor_a[q];
        const double along = gap.dot(s.normal);
        r.normal_strain[q] = (along - s.rest_gap) * s.inverse_length0;
        r.tangential_strain[q] = (gap - along * s.normal) * s.inverse_length0;
        r.point[q] = 0.5 * (s.anchor_a[q] + s.anchor_b[q]);
    }
    if constexpr (evaluated_at_face_centre<Law>) {
        double en = 0.0;
        Vec3 et = Vec3::Zero();
        for (int q = 0; q < 4; ++q) {
            en += 0.25 * r.normal_strain[q];
            et += 0.25 * r.tangential_strain[q];
        }
        r.normal_strain.fill(en);
        r.tangential_strain.fill(et);
    }
    for (int q = 0; q < 4; ++q) {
        const Vec3& et = r.tangential_strain[q];
        const double et_norm = et.norm();
        const BondTraction t = Law::evaluate(r.normal_strain[q], et_norm, params);
        if (t.criterion > r.criterion) {
            r.criterion = t.criterion;
            r.tensile = t.opening >= 0.5 * t.criterion;
        }
        const Vec3 slide = et_norm > 0.0 ? Vec3(et / et_norm) : Vec3::Zero();
        const Vec3 f = -s.weight * (t.normal * s.normal + t.tangential * slide);
        r.force[q] = f;
        r.on_b.force += f;
        r.on_b.torque += (r.point[q] - centre_b).cross(f);
        r.on_a.force -= f;
        r.on_a.torque += (r.point[q] - centre_a).cross(-f);
    }
    return r;
}

} // namespace thermodem::dem
