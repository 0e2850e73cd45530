// Four contacts evaluated side by side (dem/laws/contact_lanes.hpp): LinearSpringContact's
// vectorised lane form, and the lane-by-lane form of a law without one, give every bit of
// LinearSpringContact::evaluate, in sticking, slipping, damped and undamped contacts, with a
// spring new, along the normal (only rounding left of its tangential part: a large rescale),
// or any; the contact across an intact bond (bonded_pair_forces) gives every bit of the
// feature-pair path it replaced. (This unit is compiled without fused multiply-add
// contraction, as the kernels' is.)
#include "dem/kernels3.hpp"

#include <gtest/gtest.h>

#include <bit>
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
            // a new spring, one along the normal (only rounding left of its tangential part, so
            // a large rescale), or any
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
        counts.mismatches +=
            !same_bits(lane_force, force) || !same_bits(lane_spring, expected_spring);
        // lane by lane: the touching lanes (δ > 0) as evaluate(), the others left alone
        std::uint8_t touching = 0;
        VectorLanes4 generic_expected_force{}, generic_expected_spring = spring;
        for (int q = 0; q < 4; ++q) {
            if (k.overlap[q] <= 0.0) continue;
            touching |= static_cast<std::uint8_t>(1 << q);
            generic_expected_force.set(q, force.at(q));
            generic_expected_spring.set(q, expected_spring.at(q));
        }
        const VectorLanes4 generic_force =
            detail::evaluate_contact_lanes<ScalarOnlySpring>(k, p, generic_spring, touching);
        counts.generic_mismatches += !same_bits(generic_force, generic_expected_force) ||
                                     !same_bits(generic_spring, generic_expected_spring);
        ++counts.compared;
    }
    return counts;
}

/// The contact across an intact bond as the feature-pair path made it before the lanes
/// (bonded_face_features, then weighted_feature_forces, with the same springs): the reference
/// for bonded_pair_forces. Flattened for the reason of reference_force.
[[gnu::flatten]] void bonded_pair_by_features(const Grains3& g, Bonds3& bonds, int k, int a, int b,
                                              const LinearSpringContact::Params& p, double dt,
                                              Wrench3& on_a, Wrench3& on_b) {
    BondedFaceContacts3& bc = bonds.contact;
    const std::uint8_t touched = bc.touching[k];
    bc.touching[k] = 0;
    const FaceBondState3& bond = bonds.world[k];
    const bool same_order = bonds.grain_a[k] == a;
    const Vec3 n = same_order ? Vec3(-bond.normal) : bond.normal;
    const double reach = g.radius[a] + g.radius[b];
    std::vector<FeatureContact> features;
    for (int q = 0; q < 4; ++q) {
        const Vec3& pa = same_order ? bond.anchor_a[q] : bond.anchor_b[q];
        const Vec3& pb = same_order ? bond.anchor_b[q] : bond.anchor_a[q];
        const double overlap = reach - (pa - pb).dot(n);
        if (overlap <= 0.0) continue;
        const Vec3 point = 0.5 * (pa + pb) + 0.5 * (g.radius[b] - g.radius[a]) * n;
        features.push_back({FeaturePair::bonded_face, q, q, point, n, overlap});
    }
    if (features.empty()) return;
    std::vector<double> weights;
    detail::weighted_feature_forces<LinearSpringContact>(
        features, weights, g.position[a], &g.position[b], p,
        effective_mass<LinearSpringContact>(g, a, b, p), dt,
        [&](const Vec3& x) { return Vec3(g.point_velocity(a, x) - g.point_velocity(b, x)); },
        [&](std::size_t f) {
            const int q = features[f].feature_a;
            return (touched >> q) & 1 ? bc.spring[k][q] : Vec3(Vec3::Zero());
        },
        [&](std::size_t f, const Vec3& spring, const Vec3& force) {
            const int q = features[f].feature_a;
            bc.touching[k] |= static_cast<std::uint8_t>(1 << q);
            bc.spring[k][q] = spring;
            bc.point[k][q] = features[f].point;
            bc.force[k][q] = force;
        },
        on_a, &on_b);
}

bool same_bits(const Wrench3& x, const Wrench3& y) {
    return std::memcmp(x.force.data(), y.force.data(), sizeof(Vec3)) == 0 &&
           std::memcmp(x.torque.data(), y.torque.data(), sizeof(Vec3)) == 0;
}

bool same_contact_bits(const BondedFaceContacts3& x, const BondedFaceContacts3& y) {
    return x.touching == y.touching &&
           std::memcmp(x.spring.data(), y.spring.data(), sizeof(x.spring[0])) == 0 &&
           std::memcmp(x.point.data(), y.point.data(), sizeof(x.point[0])) == 0 &&
           std::memcmp(x.force.data(), y.force.data(), sizeof(x.force[0])) == 0;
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

TEST(ContactLanes, BondedPairForcesGiveTheFeaturePairsBits) {
    // Two grains across an intact bond, stepped four times with new velocities (the springs
    // and touching points carried from step to step), in both orders of the bond's grains,
    // damped and not: bonded_pair_forces (the points in lanes) against the feature-pair path.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto random_vec = [&] { return Vec3(u(rng), u(rng), u(rng)); };
    int mismatches = 0, touching_points = 0, apart_points = 0, compared = 0;
    for (int trial = 0; trial < 1000; ++trial) {
        Grains3 g;
        g.position = {0.01 * random_vec(), 0.01 * random_vec()};
        g.radius = {1e-4 * (1 + 0.5 * u(rng)), 1e-4 * (1 + 0.5 * u(rng))};
        g.mass = {0.02, 0.03};
        g.velocity.resize(2);
        g.angular_velocity.resize(2);
        Bonds3 lanes;
        lanes.grain_a = {trial % 2}; // the bond's grains in either order
        lanes.grain_b = {1 - trial % 2};
        lanes.contact.resize(1);
        FaceBondState3 state;
        state.normal = random_vec().normalized();
        const double reach = g.radius[0] + g.radius[1];
        for (int q = 0; q < 4; ++q) {
            state.anchor_a[q] = 0.01 * random_vec();
            state.anchor_b[q] = state.anchor_a[q] + reach * (1 + 0.02 * u(rng)) * state.normal +
                                2e-6 * random_vec();
        }
        lanes.world = {state};
        Bonds3 features = lanes;
        const LinearSpringContact::Params p{1e7, 5e6, 0.5, trial % 3 == 0 ? 0.3 : 0.0};
        for (int step = 0; step < 4; ++step) {
            for (int i = 0; i < 2; ++i) {
                g.velocity[i] = 0.05 * random_vec();
                g.angular_velocity[i] = 5.0 * random_vec();
            }
            Wrench3 lane_a, lane_b, feature_a, feature_b;
            bonded_pair_forces<LinearSpringContact>(g, lanes, 0, 0, 1, p, 1e-6, lane_a, lane_b);
            bonded_pair_by_features(g, features, 0, 0, 1, p, 1e-6, feature_a, feature_b);
            mismatches += !same_bits(lane_a, feature_a) || !same_bits(lane_b, feature_b) ||
                          !same_contact_bits(lanes.contact, features.contact);
            const int touching = std::popcount(lanes.contact.touching[0]);
            touching_points += touching;
            apart_points += 4 - touching;
            ++compared;
        }
    }
    EXPECT_EQ(mismatches, 0) << "of " << compared << " steps";
    EXPECT_GT(touching_points, 4000); // both kinds of points were met
    EXPECT_GT(apart_points, 4000);
}
