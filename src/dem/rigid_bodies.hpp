// The rigid-body state of the grains, for either space (dem/space.hpp), as structure-of-arrays:
// what the gather, local damping and integration read and write. The 2D grains
// (dem/grains.hpp) and the 3D grains (dem/state3.hpp) add their shapes to it; both worlds
// advance a grain by RigidBodies::advance, the one integration of the engine.
#pragma once

#include "dem/rigid_motion.hpp"
#include "dem/space.hpp"
#include "dem/wrench.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace thermodem::dem {

/// Whether a scalar, an Eigen vector or a quaternion has only finite values.
inline bool all_finite(double x) {
    return std::isfinite(x);
}
template <class Derived> bool all_finite(const Eigen::MatrixBase<Derived>& v) {
    return v.allFinite();
}
inline bool all_finite(const Eigen::Quaterniond& q) {
    return q.coeffs().allFinite();
}

template <class S> struct RigidBodies {
    using Vector = typename S::Vector;
    using Angular = typename S::Angular;

    // --- hot state: integrated every step --------------------------------------------------
    std::vector<Vector> position; ///< mass centre x (m)
    std::vector<Vector> velocity; ///< v (m/s)
    /// The body frame's orientation: 2D the angle θ (rad), 3D the unit quaternion q of the
    /// principal frame (body → world).
    std::vector<typename S::Orientation> orientation;
    std::vector<Angular> angular_velocity; ///< ω (rad/s), world frame
    std::vector<Vector> force;             ///< net interaction force of this step (N), undamped
    std::vector<Angular> torque;           ///< net torque about x of this step (N m)
    std::vector<double> radius;            ///< current sweep radius r (m)
    /// Sum over the world-vertex updates, since it was last reset, of the largest displacement
    /// of a core vertex (m): a bound on how far any point of the core has moved (the motion is
    /// rigid, so no core point moves farther than the farthest vertex).
    std::vector<double> travel;

    // --- per-grain constants -----------------------------------------------------------------
    std::vector<double> mass; ///< m (kg), constant under heating
    /// 2D: I = ρ t J s² (kg m²) at the current scale; 3D: the principal moments (I1, I2, I3)
    /// (kg m²) in the body frame.
    std::vector<typename S::Inertia> inertia;
    std::vector<int> material;          ///< index into the materials table
    std::vector<std::uint8_t> dof_mask; ///< translation_bit(d) | kRotationBit (rigid_motion.hpp)
    std::vector<Vector> prescribed_velocity;
    std::vector<Angular> prescribed_angular_velocity;

    int size() const { return static_cast<int>(position.size()); }

    /// Makes the masked degrees of freedom of grain g (translation_bit(d), kRotationBit) follow
    /// the given velocities from now on (its velocities take them at once); the others keep
    /// their prescription.
    void prescribe(int g, std::uint8_t mask, const Vector& v, const Angular& w) {
        dof_mask[g] |= mask;
        for (int d = 0; d < S::dim; ++d)
            if (mask & translation_bit(d)) {
                prescribed_velocity[g][d] = v[d];
                velocity[g][d] = v[d];
            }
        if (mask & kRotationBit) {
            prescribed_angular_velocity[g] = w;
            angular_velocity[g] = w;
        }
    }

    /// Stores grain g's net wrench of this step and advances it by Δt: local damping with η,
    /// then the kick–drift step of dem/rigid_motion.hpp (prescribed degrees of freedom follow
    /// their velocity).
    void advance(int g, const WrenchIn<S> net, double dt, double eta) {
        force[g] = net.force;
        torque[g] = net.torque;
        const std::uint8_t mask = dof_mask[g];
        advance_translation<S>(position[g], velocity[g], net.force, mass[g], prescribed_velocity[g],
                               mask, dt, eta);
        advance_rotation(S{}, orientation[g], angular_velocity[g], net.torque, inertia[g],
                         prescribed_angular_velocity[g], mask, dt, eta);
    }

    /// Translational plus rotational kinetic energy of all grains, Σ ½ m v² + ½ ω·L (J).
    double kinetic_energy() const {
        double e = 0.0;
        for (int g = 0; g < size(); ++g)
            e += 0.5 * mass[g] * velocity[g].squaredNorm() +
                 rotational_energy(S{}, orientation[g], angular_velocity[g], inertia[g]);
        return e;
    }

    /// The name of the first of grain g's quantities that is not finite (position, velocity,
    /// orientation, angular velocity, force, torque, sweep radius), or nullptr.
    const char* non_finite_quantity(int g) const {
        return !all_finite(position[g])           ? "position"
               : !all_finite(velocity[g])         ? "velocity"
               : !all_finite(orientation[g])      ? (S::dim == 2 ? "angle" : "orientation")
               : !all_finite(angular_velocity[g]) ? "angular velocity"
               : !all_finite(force[g])            ? "force"
               : !all_finite(torque[g])           ? "torque"
               : !std::isfinite(radius[g])        ? "sweep radius"
                                                  : nullptr;
    }

    /// The velocity of the point p moving with grain g: v + ω × (p − x) (m/s).
    Vector point_velocity(int g, const Vector& p) const {
        return velocity[g] + S::velocity_at(angular_velocity[g], p - position[g]);
    }
};

} // namespace thermodem::dem
