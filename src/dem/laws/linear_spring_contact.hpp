// Linear spring contact with a Coulomb-limited tangential spring (paper Eq. 1; Cundall and
// Strack 1979).
//
//   F_n = max(0, K_n δ − γ_n v_n)               normal, compressive only      (N)
//   ξ  ← ξ rotated into the tangent plane, ξ += v_t Δt                       (m)
//   F_t = −K_t ξ − γ_t v_t,  |F_t| <= μ F_n (slip: ξ = −F_t/K_t)              (N)
//   γ = 2 ζ √(m_eff K)                                                       (kg/s)
//
// δ overlap (m), n unit normal pointing toward the grain that receives +F, v relative
// velocity of that grain at the contact point (m/s), m_eff reduced mass (kg).
//
// Parameters ([[material]] keys): K_n contact_normal_stiffness_N_m (> 0, required), K_t
// contact_tangential_stiffness_N_m (> 0, default K_n), μ friction_coefficient (>= 0, default
// 0.5), ζ contact_damping_ratio (in [0, 1], default 0). Two materials in contact: the arithmetic
// mean of each. Against a platen: the platen's K_n, K_t where it gives them, else the grain
// material's; the platen's μ; the material's ζ. History per pair: the spring ξ.
#pragma once

#include "common/vec.hpp"
#include "dem/laws/contact_lanes.hpp"
#include "dem/laws/law_parameters.hpp"
#include "dem/platen.hpp"

#include <algorithm>
#include <cmath>

namespace thermodem::dem {

template <int D> struct ContactKinematics {
    Vec<D> normal;            ///< unit normal
    double overlap;           ///< δ = r_i + r_j − d > 0 (m)
    Vec<D> relative_velocity; ///< velocity of the receiving grain minus the other (m/s)
    double effective_mass;    ///< m_i m_j/(m_i + m_j) (kg); read only when ζ > 0
    double dt;                ///< time step (s)
};

template <int D> struct ContactForce {
    Vec<D> force;        ///< on the receiving grain (N)
    double normal_force; ///< F_n >= 0 (N)
};

struct LinearSpringContact {
    static constexpr const char* keyword = "linear_spring";

    struct Params {
        double normal_stiffness = 1e8;     ///< K_n (N/m)
        double tangential_stiffness = 1e8; ///< K_t (N/m)
        double friction = 0.5;             ///< μ
        double damping_ratio = 0.0;        ///< ζ, viscous damping γ = 2ζ√(m_eff K)
    };
    /// What the law keeps per pair between steps (and across broad-phase rebuilds and
    /// checkpoints): the tangential spring ξ (m).
    template <int D> using History = Vec<D>;

    static Params read(ParameterSource& s) {
        Params p;
        p.normal_stiffness = s.number("contact_normal_stiffness_N_m", Bounds::positive());
        p.tangential_stiffness =
            s.number("contact_tangential_stiffness_N_m", p.normal_stiffness, Bounds::positive());
        p.friction = s.number("friction_coefficient", 0.5, Bounds::non_negative());
        p.damping_ratio = s.number("contact_damping_ratio", 0.0, {0.0, 1.0, false, false});
        return p;
    }
    static Params mix(const Params& a, const Params& b) {
        return {0.5 * (a.normal_stiffness + b.normal_stiffness),
                0.5 * (a.tangential_stiffness + b.tangential_stiffness),
                0.5 * (a.friction + b.friction), 0.5 * (a.damping_ratio + b.damping_ratio)};
    }
    static Params platen(const Params& material, const PlatenSurface& surface) {
        return {surface.normal_stiffness.value_or(material.normal_stiffness),
                surface.tangential_stiffness.value_or(material.tangential_stiffness),
                surface.friction, material.damping_ratio};
    }
    /// Upper bound of the spring stiffness (N/m), for the critical time step.
    static double stiffness_bound(const Params& p) {
        return std::max(p.normal_stiffness, p.tangential_stiffness);
    }
    /// Whether evaluate() reads the reduced mass (the kernel skips its division otherwise).
    static bool uses_effective_mass(const Params& p) { return p.damping_ratio > 0.0; }

    template <int D>
    static ContactForce<D> evaluate(const ContactKinematics<D>& k, const Params& p,
                                    Vec<D>& spring) {
        const Vec<D>& n = k.normal;
        const double vn = k.relative_velocity.dot(n);
        const Vec<D> vt = k.relative_velocity - vn * n;
        const bool damped = p.damping_ratio > 0.0;
        const double gamma_n =
            damped ? 2.0 * p.damping_ratio * std::sqrt(k.effective_mass * p.normal_stiffness) : 0.0;
        const double fn = std::max(0.0, p.normal_stiffness * k.overlap - gamma_n * vn);

        // Keep the spring in the current tangent plane, preserving its length.
        const double len2 = spring.squaredNorm();
        spring -= spring.dot(n) * n;
        const double len_t2 = spring.squaredNorm();
        if (len_t2 > 0.0) spring *= std::sqrt(len2 / len_t2);
        spring += vt * k.dt;

        const double gamma_t =
            damped ? 2.0 * p.damping_ratio * std::sqrt(k.effective_mass * p.tangential_stiffness)
                   : 0.0;
        Vec<D> ft = -p.tangential_stiffness * spring - gamma_t * vt;
        const double limit = p.friction * fn;
        if (ft.squaredNorm() > limit * limit) { // slip: |F_t| = μ F_n
            const double ft_norm = ft.norm();
            ft *= ft_norm > 0.0 ? limit / ft_norm : 0.0;
            spring = -ft / p.tangential_stiffness;
        }
        return {fn * n + ft, fn};
    }

    /// evaluate() for four contacts with one normal, side by side (dem/laws/contact_lanes.hpp):
    /// each lane does evaluate()'s arithmetic in its order (Eigen's dot products as
    /// (x x' + y y') + z z'), its branches turned into selects, so each lane's force and
    /// spring have the bits evaluate() gives (ContactLanes.LinearSpringLanesGiveTheScalarBits).
    static VectorLanes4 evaluate_lanes(const ContactLanes4& k, const Params& p,
                                       VectorLanes4& spring) {
        const Vec3& n = k.normal;
        const bool damped = p.damping_ratio > 0.0;
        const double gamma_n =
            damped ? 2.0 * p.damping_ratio * std::sqrt(k.effective_mass * p.normal_stiffness) : 0.0;
        const double gamma_t =
            damped ? 2.0 * p.damping_ratio * std::sqrt(k.effective_mass * p.tangential_stiffness)
                   : 0.0;
        const double kn = p.normal_stiffness, kt = p.tangential_stiffness, minus_kt = -kt,
                     mu = p.friction, dt = k.dt;
        const VectorLanes4 v = k.velocity, old = spring; // local copies: no aliasing of the
        const Lanes4 overlap = k.overlap;                // stores below (they vectorise)
        VectorLanes4 force, updated;
        for (int q = 0; q < 4; ++q) {
            const double vx = v.x[q], vy = v.y[q], vz = v.z[q];
            const double vn = (vx * n.x() + vy * n.y()) + vz * n.z();
            const double tx = vx - vn * n.x(), ty = vy - vn * n.y(), tz = vz - vn * n.z();
            const double fn = std::max(0.0, kn * overlap[q] - gamma_n * vn);
            double sx = old.x[q], sy = old.y[q], sz = old.z[q];
            const double len2 = (sx * sx + sy * sy) + sz * sz;
            const double along = (sx * n.x() + sy * n.y()) + sz * n.z();
            sx = sx - along * n.x();
            sy = sy - along * n.y();
            sz = sz - along * n.z();
            const double len_t2 = (sx * sx + sy * sy) + sz * sz;
            const double keep = std::sqrt(len2 / len_t2);
            const bool rotated = len_t2 > 0.0;
            sx = (rotated ? sx * keep : sx) + tx * dt;
            sy = (rotated ? sy * keep : sy) + ty * dt;
            sz = (rotated ? sz * keep : sz) + tz * dt;
            double fx = minus_kt * sx - gamma_t * tx, fy = minus_kt * sy - gamma_t * ty,
                   fz = minus_kt * sz - gamma_t * tz;
            const double limit = mu * fn;
            const double ft_norm2 = (fx * fx + fy * fy) + fz * fz;
            const double ft_norm = std::sqrt(ft_norm2);
            const double to_limit = limit / ft_norm; // divided in every lane, then selected
            const double scale = ft_norm > 0.0 ? to_limit : 0.0;
            const bool slip = ft_norm2 > limit * limit; // slip: |F_t| = μ F_n
            fx = slip ? fx * scale : fx;
            fy = slip ? fy * scale : fy;
            fz = slip ? fz * scale : fz;
            const double slip_x = -fx / kt, slip_y = -fy / kt, slip_z = -fz / kt;
            updated.x[q] = slip ? slip_x : sx;
            updated.y[q] = slip ? slip_y : sy;
            updated.z[q] = slip ? slip_z : sz;
            force.x[q] = fn * n.x() + fx;
            force.y[q] = fn * n.y() + fy;
            force.z[q] = fn * n.z() + fz;
        }
        spring = updated;
        return force;
    }
};

} // namespace thermodem::dem
