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

/// The kinematics of four contacts with one normal (ContactKinematics<3> lane by lane).
struct ContactLanes4 {
    Vec3 normal;                 ///< unit, shared
    Lanes4 overlap;              ///< δ (m)
    VectorLanes4 velocity;       ///< relative velocity of the receiving grain (m/s)
    double effective_mass = 0.0; ///< kg; read only when the law uses it
    double dt = 0.0;             ///< s
};

} // namespace thermodem::dem
