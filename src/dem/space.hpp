// The space a DEM world lives in: the types and the few operations that differ between 2D and
// 3D. The engine's generic parts (wrenches, damping, integration) take a Space parameter;
// Space2 reproduces the 2D engine's arithmetic exactly (its outputs stay byte-identical).
//
//              Space2                         Space3
//   Vector     Vec2                           Vec3
//   Angular    double (ω, torque about ẑ)     Vec3 (ω, torque, world frame)
//   Orientation θ (rad)                       unit quaternion q (body → world)
//   Inertia    I (kg m²)                      principal moments (I1, I2, I3) in the body
//                                             frame (the body frame is the principal frame)
#pragma once

#include "common/vec.hpp"

#include <Eigen/Geometry>

namespace thermodem::dem {

struct Space2 {
    static constexpr int dim = 2;
    using Vector = Vec2;
    using Angular = double;
    using Orientation = double;
    using Inertia = double;

    static Angular zero_angular() { return 0.0; }
    static Orientation identity() { return 0.0; }
    /// r × f: the torque of a force f applied at r from the mass centre (N m).
    static Angular moment(const Vector& r, const Vector& f) { return cross(r, f); }
    /// ω × r: the velocity of a point at r from the mass centre (m/s).
    static Vector velocity_at(const Angular& w, const Vector& r) { return cross(w, r); }
    /// A body-frame vector in the world frame.
    static Vector to_world(const Orientation& q, const Vector& body) {
        return rotate(body, std::cos(q), std::sin(q));
    }
};

struct Space3 {
    static constexpr int dim = 3;
    using Vector = Vec3;
    using Angular = Vec3;
    using Orientation = Eigen::Quaterniond;
    using Inertia = Vec3;

    static Angular zero_angular() { return Vec3::Zero(); }
    static Orientation identity() { return Eigen::Quaterniond::Identity(); }
    static Angular moment(const Vector& r, const Vector& f) { return r.cross(f); }
    static Vector velocity_at(const Angular& w, const Vector& r) { return w.cross(r); }
    static Vector to_world(const Orientation& q, const Vector& body) { return q * body; }
};

} // namespace thermodem::dem
