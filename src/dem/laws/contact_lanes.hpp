// Four contacts of one grain pair evaluated side by side, one lane each: the four quadrature
// points of a bonded face (dem/kernels3.hpp, bonded_pair_forces), which share the bond's
// normal. Each per-contact quantity is an array of four, so a law's loops over the lanes
// vectorise (the four fill one AVX register).
//
// A law may give its lane form (Law::evaluate_lanes: the bits of Law::evaluate lane by lane,
// as LinearSpringContact's is tested to); the kernels' evaluate_contact_lanes
// (dem/kernels3.hpp) calls it, or else evaluates the lanes one by one.
#pragma once

#include "common/vec.hpp"

#include <array>

namespace thermodem::dem {

using Lanes4 = std::array<double, 4>;

/// Three components of four vectors.
struct VectorLanes4 {
    Lanes4 x, y, z;
    Vec3 at(int q) const { return Vec3(x[q], y[q], z[q]); }
    void set(int q, const Vec3& v) {
        x[q] = v.x();
        y[q] = v.y();
        z[q] = v.z();
    }
};

/// u × w lane by lane, in Eigen's order: (u_y w_z − u_z w_y, u_z w_x − u_x w_z, u_x w_y − u_y w_x).
inline VectorLanes4 cross_lanes(const VectorLanes4& u, const VectorLanes4& w) {
    VectorLanes4 c;
    for (int q = 0; q < 4; ++q) {
        c.x[q] = u.y[q] * w.z[q] - u.z[q] * w.y[q];
        c.y[q] = u.z[q] * w.x[q] - u.x[q] * w.z[q];
        c.z[q] = u.x[q] * w.y[q] - u.y[q] * w.x[q];
    }
    return c;
}

/// x − c for four points x and one point c.
inline VectorLanes4 minus_lanes(const VectorLanes4& x, const Vec3& c) {
    VectorLanes4 d;
    for (int q = 0; q < 4; ++q) {
        d.x[q] = x.x[q] - c.x();
        d.y[q] = x.y[q] - c.y();
        d.z[q] = x.z[q] - c.z();
    }
    return d;
}

/// −x lane by lane.
inline VectorLanes4 negated_lanes(const VectorLanes4& x) {
    VectorLanes4 m;
    for (int q = 0; q < 4; ++q) {
        m.x[q] = -x.x[q];
        m.y[q] = -x.y[q];
        m.z[q] = -x.z[q];
    }
    return m;
}

/// The same vector in the four lanes.
inline VectorLanes4 broadcast_lanes(const Vec3& v) {
    VectorLanes4 b;
    for (int q = 0; q < 4; ++q)
        b.set(q, v);
    return b;
}

/// The kinematics of four contacts with one normal (ContactKinematics<3> lane by lane).
struct ContactLanes4 {
    Vec3 normal;                 ///< unit, shared
    Lanes4 overlap;              ///< δ (m)
    VectorLanes4 velocity;       ///< relative velocity of the receiving grain (m/s)
    double effective_mass = 0.0; ///< kg; read only when the law uses it
    double dt = 0.0;             ///< s
};

} // namespace thermodem::dem
