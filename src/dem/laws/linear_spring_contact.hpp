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
#pragma once

#include "common/vec.hpp"
#include "dem/laws/contact_params.hpp"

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

    template <int D>
    static ContactForce<D> evaluate(const ContactKinematics<D>& k, const ContactParams& p,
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
};

} // namespace thermodem::dem
