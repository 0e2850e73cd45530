// Four contacts evaluated side by side (dem/laws/contact_lanes.hpp): LinearSpringContact's
// vectorised lane form, and the lane-by-lane form of a law without one, give every bit of
// LinearSpringContact::evaluate, in sticking, slipping, damped and undamped contacts, with a
// spring new, tangent, or along the normal. (This unit is compiled without fused multiply-add
// contraction, as the kernels' is.)
#include "dem/kernels3.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace thermodem;
using namespace thermodem::dem;

namespace {

bool same_bits(const VectorLanes4& x, const VectorLanes4& y) {
    return std::memcmp(&x, &y, sizeof(VectorLanes4)) == 0;
}

struct LaneCounts {
    int mismatches = 0, generic_mismatches = 0, slipping = 0, sticking = 0, compared = 0;
};

/// LinearSpringContact::evaluate compiled in this unit. Its out-of-line copy may be taken by
/// the linker from another test unit, compiled with contraction; flatten inlines it here.
[[gnu::flatten]] ContactForce<3>
reference_force(const ContactKinematics<3>& k, const LinearSpringContact::Params& p, Vec3& spring) {
    return LinearSpringContact::evaluate(k, p, spring);
}

/// LinearSpringContact without its lane form: the kernels evaluate it lane by lane.
struct ScalarOnlySpring {
    using Params = LinearSpringContact::Params;
    static ContactForce<3> evaluate(const ContactKinematics<3>& k, const Params& p, Vec3& spring) {
        return reference_force(k, p, spring);
    }
};

/// Random quadruples of contacts, evaluated point by point, by the lane form and lane by lane.
LaneCounts compare_lanes(const LinearSpringContact::Params& p) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto random_vec = [&] { return Vec3(u(rng), u(rng), u(rng)); };
    LaneCounts counts;
    for (int trial = 0; trial < 4000; ++trial) {
        ContactLanes4 k;
        k.normal = random_vec().normalized();
        k.effective_mass = 0.02;
        k.dt = 1e-7;
        VectorLanes4 spring;
        for (int q = 0; q < 4; ++q) {
            k.overlap[q] = 1e-6 * u(rng); // some lanes apart: the kernel discards them
            k.velocity.set(q, 0.5 * random_vec());
            // a new spring, one along the normal (no tangential part left), or any
            const int kind = (trial + q) % 4;
            spring.set(q, kind == 0   ? Vec3(Vec3::Zero())
                          : kind == 1 ? Vec3(1e-8 * u(rng) * k.normal)
                                      : Vec3(1e-8 * (1 + 20 * (trial % 3)) * random_vec()));
        }
        VectorLanes4 expected_spring = spring, force;
        for (int q = 0; q < 4; ++q) {
            Vec3 s = spring.at(q);
            const ContactKinematics<3> kin{k.normal, k.overlap[q], k.velocity.at(q),
                                           k.effective_mass, k.dt};
            const ContactForce<3> f = reference_force(kin, p, s);
            force.set(q, f.force);
            expected_spring.set(q, s);
            const double tangential = (f.force - f.normal_force * k.normal).norm();
            if (f.normal_force > 0.0) {
                tangential >= (1 - 1e-12) * p.friction* f.normal_force ? ++counts.slipping
                                                                       : ++counts.sticking;
            }
        }
        VectorLanes4 lane_spring = spring, generic_spring = spring;
        const VectorLanes4 lane_force = LinearSpringContact::evaluate_lanes(k, p, lane_spring);
        const VectorLanes4 generic_force =
            detail::evaluate_contact_lanes<ScalarOnlySpring>(k, p, generic_spring);
        counts.mismatches +=
            !same_bits(lane_force, force) || !same_bits(lane_spring, expected_spring);
        counts.generic_mismatches +=
            !same_bits(generic_force, force) || !same_bits(generic_spring, expected_spring);
        ++counts.compared;
    }
    return counts;
}

} // namespace

TEST(ContactLanes, LinearSpringLanesGiveTheScalarBits) {
    for (const double damping : {0.0, 0.3}) {
        const LaneCounts c = compare_lanes({1e7, 5e6, 0.5, damping});
        EXPECT_EQ(c.mismatches, 0) << "damping ratio " << damping;
        EXPECT_EQ(c.generic_mismatches, 0) << "damping ratio " << damping;
        // both branches of the Coulomb limit were taken
        EXPECT_GT(c.slipping, 1000) << "damping ratio " << damping;
        EXPECT_GT(c.sticking, 1000) << "damping ratio " << damping;
    }
}
