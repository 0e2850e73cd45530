// One time step of a grain's rigid motion, for either space (dem/space.hpp): local damping of
// the net force and torque, then a kick–drift step (velocity first, then position), with
// prescribed degrees of freedom following their velocity.
//
// Translation (both spaces): v += Δt F_d/m, x += Δt v, F_d the locally damped force
// (laws/local_damping.hpp), per component.
// Rotation in 2D: ω += Δt T_d/I, θ += Δt ω (semi-implicit Euler, the 2D engine's arithmetic).
// Rotation in 3D: the world angular momentum L = R I Rᵀ ω takes the kick L += Δt T_d, then
// the body turns freely for Δt under Euler's equations, solved by the splitting of Dullweber,
// Leimkuhler & McLachlan (J. Chem. Phys. 107, 1997): H = Σ L_k²/(2 I_k) is split into three
// rotations about the body's principal axes, each exact (the body turns by φ = L_k h/I_k about
// axis k, the body-frame L by −φ), composed symmetrically (½h about 1, ½h about 2, h about 3,
// ½h about 2, ½h about 1). Each sub-step is a rotation, so |L| is kept to round-off and the
// energy error stays bounded, O(Δt²), with no drift; the gyroscopic torque is part of the
// free motion, not a force term.
#pragma once

#include "dem/laws/local_damping.hpp"
#include "dem/space.hpp"

#include <cstdint>

namespace thermodem::dem {

/// The bit of a grain's DOF mask that prescribes translation component d (2D: x 1, y 2;
/// 3D adds z 8; 4 is the rotation, dem/grains.hpp DofMask).
constexpr std::uint8_t translation_bit(int d) {
    return d < 2 ? static_cast<std::uint8_t>(1 << d) : std::uint8_t{8};
}
constexpr std::uint8_t kRotationBit = 4;
/// A 3D grain's three translations and its rotation: the mask that holds it.
constexpr std::uint8_t kAllDegreesOfFreedom3 =
    translation_bit(0) | translation_bit(1) | translation_bit(2) | kRotationBit;

template <class S>
void advance_translation(typename S::Vector& x, typename S::Vector& v,
                         const typename S::Vector& force, double mass,
                         const typename S::Vector& prescribed, std::uint8_t mask, double dt,
                         double eta) {
    for (int d = 0; d < S::dim; ++d) {
        if (mask & translation_bit(d))
            v[d] = prescribed[d];
        else
            v[d] += dt * locally_damped(force[d], v[d], eta) / mass;
    }
    x += dt * v;
}

/// The free rotation of a body for a time h about its principal axes (DLM splitting): turns
/// the orientation q and the body-frame angular momentum L_b (N m s).
inline void free_rotation(Eigen::Quaterniond& q, Vec3& body_momentum, const Vec3& moments,
                          double h) {
    const auto turn = [&](int k, double fraction) {
        const double phi = fraction * h * body_momentum[k] / moments[k];
        const Eigen::AngleAxisd rotation(phi, Vec3::Unit(k));
        body_momentum = rotation.inverse() * body_momentum;
        q = q * Eigen::Quaterniond(rotation);
    };
    turn(0, 0.5);
    turn(1, 0.5);
    turn(2, 1.0);
    turn(1, 0.5);
    turn(0, 0.5);
    q.normalize();
}

/// 2D rotation: ω += Δt T_d/I, θ += Δt ω.
inline void advance_rotation(Space2, double& angle, double& w, double torque, double inertia,
                             double prescribed, std::uint8_t mask, double dt, double eta) {
    if (mask & kRotationBit)
        w = prescribed;
    else
        w += dt * locally_damped(torque, w, eta) / inertia;
    angle += dt * w;
}

/// 3D rotation: kick of the world angular momentum by the damped torque, then the free
/// rotation for Δt; ω = R I⁻¹ Rᵀ L afterwards. A prescribed rotation turns q about the world
/// axis ω by |ω| Δt.
inline void advance_rotation(Space3, Eigen::Quaterniond& q, Vec3& w, const Vec3& torque,
                             const Vec3& moments, const Vec3& prescribed, std::uint8_t mask,
                             double dt, double eta) {
    if (mask & kRotationBit) {
        w = prescribed;
        const double angle = w.norm() * dt;
        if (angle > 0.0) q = Eigen::Quaterniond(Eigen::AngleAxisd(angle, w.normalized())) * q;
        q.normalize();
        return;
    }
    Vec3 damped;
    for (int d = 0; d < 3; ++d)
        damped[d] = locally_damped(torque[d], w[d], eta);
    const Vec3 momentum = q * moments.cwiseProduct(q.inverse() * w) + dt * damped;
    Vec3 body_momentum = q.inverse() * momentum;
    free_rotation(q, body_momentum, moments, dt);
    w = q * body_momentum.cwiseQuotient(moments);
}

/// 2D rotational kinetic energy ½ I ω² (J).
inline double rotational_energy(Space2, double /*angle*/, double w, double inertia) {
    return 0.5 * inertia * w * w;
}

/// Rotational kinetic energy ½ ω·L (J) and angular momentum L = R I Rᵀ ω (N m s), world frame.
inline Vec3 angular_momentum(const Eigen::Quaterniond& q, const Vec3& w, const Vec3& moments) {
    return q * moments.cwiseProduct(q.inverse() * w);
}
inline double rotational_energy(const Eigen::Quaterniond& q, const Vec3& w, const Vec3& moments) {
    return 0.5 * w.dot(angular_momentum(q, w, moments));
}
inline double rotational_energy(Space3, const Eigen::Quaterniond& q, const Vec3& w,
                                const Vec3& moments) {
    return rotational_energy(q, w, moments);
}

} // namespace thermodem::dem
