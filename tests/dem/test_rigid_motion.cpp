// Rigid motion of one grain (dem/rigid_motion.hpp): the 3D rotation against the conservation
// laws of the free asymmetric top, the analytic precession of a symmetric top, a constant torque
// and a prescribed spin; the 2D step against the 2D engine's formulas.
#include "dem/rigid_motion.hpp"

#include <gtest/gtest.h>
#include <numbers>
#include <random>

using namespace thermodem;
using namespace thermodem::dem;

namespace {

struct Top {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Vec3 w = Vec3::Zero();
    Vec3 moments = Vec3::Ones();
};

void free_steps(Top& top, double dt, long steps) {
    for (long i = 0; i < steps; ++i)
        advance_rotation(Space3{}, top.q, top.w, Vec3::Zero(), top.moments, Vec3::Zero(), 0, dt,
                         0.0);
}

} // namespace

TEST(RigidMotion3D, FreeAsymmetricTopKeepsEnergyAndAngularMomentum) {
    // I = (1, 2, 3) kg m² spinning near its unstable middle axis (the tennis-racket flip):
    // 10^5 steps of Δt = 1e-4 s (|ω| Δt = 2e-4), ten seconds, several flips.
    Top top;
    top.moments = Vec3(1.0, 2.0, 3.0);
    top.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, -0.5).normalized()));
    top.w = top.q * Vec3(0.02, 2.0, 0.03);
    const Vec3 L0 = angular_momentum(top.q, top.w, top.moments);
    const double E0 = rotational_energy(top.q, top.w, top.moments);
    double min_middle = 1.0; // the body's middle axis flips: its projection on L̂ changes sign
    for (int block = 0; block < 100; ++block) {
        free_steps(top, 1e-4, 1000);
        min_middle = std::min(min_middle, (top.q * Vec3::UnitY()).dot(L0.normalized()));
    }
    const Vec3 L = angular_momentum(top.q, top.w, top.moments);
    EXPECT_LT((L - L0).norm() / L0.norm(), 1e-9); // the vector, not only |L| (7e-12)
    EXPECT_LT(std::abs(L.norm() - L0.norm()) / L0.norm(), 1e-10); // 1.4e-12: round-off
    EXPECT_LT(std::abs(rotational_energy(top.q, top.w, top.moments) - E0) / E0, 1e-9); // 2e-12
    EXPECT_LT(min_middle, -0.9); // it did flip
    EXPECT_NEAR(top.q.norm(), 1.0, 1e-14);
}

TEST(RigidMotion3D, SymmetricTopPrecessesAtTheAnalyticRate) {
    // I1 = I2 = 1, I3 = 2.5: torque-free, the symmetry axis ê3 turns about the fixed L at the
    // rate |L|/I1 and keeps its angle to L.
    Top top;
    top.moments = Vec3(1.0, 1.0, 2.5);
    top.w = Vec3(0.6, 0.0, 1.5); // body = world at t = 0
    const Vec3 L = angular_momentum(top.q, top.w, top.moments);
    const double rate = L.norm() / top.moments[0];
    const double dt = 1e-4;
    const long steps = 20000; // 2 s: 2.6 rad of precession
    free_steps(top, dt, steps);
    const double t = dt * steps;
    const Vec3 expected = Eigen::AngleAxisd(rate * t, L.normalized()) * Vec3::UnitZ();
    EXPECT_LT(((top.q * Vec3::UnitZ()) - expected).norm(), 1e-6);
}

TEST(RigidMotion3D, ConstantTorqueAboutAPrincipalAxis) {
    // From rest, T = 0.3 N m about body axis 2 (I2 = 2): ω = T t/I2 after each kick exactly, and
    // the angle Σ Δt ω_n = Δt² T/I2 n(n+1)/2.
    Top top;
    top.moments = Vec3(1.0, 2.0, 3.0);
    const double dt = 1e-3, T = 0.3;
    const int n = 1000;
    for (int i = 0; i < n; ++i)
        advance_rotation(Space3{}, top.q, top.w, Vec3(0.0, T, 0.0), top.moments, Vec3::Zero(), 0,
                         dt, 0.0);
    EXPECT_NEAR(top.w.y(), T * n * dt / 2.0, 1e-12);
    EXPECT_NEAR(top.w.x(), 0.0, 1e-15);
    EXPECT_NEAR(top.w.z(), 0.0, 1e-15);
    const Eigen::AngleAxisd turned(top.q);
    EXPECT_NEAR(turned.angle(), dt * dt * T / 2.0 * n * (n + 1) / 2.0, 1e-10);
    EXPECT_NEAR(std::abs(turned.axis().y()), 1.0, 1e-12);
}

TEST(RigidMotion3D, LocalDampingRemovesRotationalEnergy) {
    Top top;
    top.moments = Vec3(1.0, 2.0, 3.0);
    top.w = Vec3(0.5, -1.0, 0.7);
    double energy = rotational_energy(top.q, top.w, top.moments);
    for (int i = 0; i < 200; ++i) {
        // a torque that would drive the rotation, damped by η = 0.7
        advance_rotation(Space3{}, top.q, top.w, -0.5 * top.w, top.moments, Vec3::Zero(), 0, 1e-2,
                         0.7);
        const double e = rotational_energy(top.q, top.w, top.moments);
        EXPECT_LE(e, energy * (1.0 + 1e-12));
        energy = e;
    }
}

TEST(RigidMotion3D, PrescribedSpinTurnsAboutItsAxis) {
    Top top;
    const Vec3 spin(0.0, 0.0, 2.0);
    for (int i = 0; i < 500; ++i)
        advance_rotation(Space3{}, top.q, top.w, Vec3(5.0, 1.0, 3.0), top.moments, spin,
                         kRotationBit, 1e-3, 0.0);
    EXPECT_EQ(top.w, spin);
    const Eigen::AngleAxisd turned(top.q);
    EXPECT_NEAR(turned.angle(), 1.0, 1e-12);
    EXPECT_NEAR(turned.axis().z(), 1.0, 1e-12);
}

TEST(RigidMotion3D, TranslationFollowsPrescribedComponents) {
    Vec3 x = Vec3::Zero(), v(1.0, 2.0, 3.0);
    const std::uint8_t mask = translation_bit(2); // z prescribed
    advance_translation<Space3>(x, v, Vec3(4.0, 0.0, 100.0), 2.0, Vec3(0.0, 0.0, -1.0), mask, 0.1,
                                0.0);
    EXPECT_DOUBLE_EQ(v.x(), 1.0 + 0.1 * 4.0 / 2.0);
    EXPECT_DOUBLE_EQ(v.y(), 2.0);
    EXPECT_DOUBLE_EQ(v.z(), -1.0);
    EXPECT_DOUBLE_EQ(x.z(), -0.1);
}

TEST(RigidMotion2D, IsTheSemiImplicitEulerOfThe2DEngine) {
    // bitwise the formulas the 2D engine always used
    std::mt19937_64 gen(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 100; ++trial) {
        const double dt = 1e-3 * (1.5 + u(gen)), eta = 0.35 * (1.0 + u(gen));
        Vec2 x(u(gen), u(gen)), v(u(gen), u(gen));
        const Vec2 f(u(gen), u(gen)), pv(u(gen), u(gen));
        const double m = 2.0 + u(gen), inertia = 1.0 + 0.5 * u(gen);
        double angle = u(gen), w = u(gen);
        const double torque = u(gen), pw = u(gen);
        const std::uint8_t mask = static_cast<std::uint8_t>(trial % 8);
        Vec2 xr = x, vr = v;
        double angle_r = angle, wr = w;
        for (int d = 0; d < 2; ++d)
            vr[d] = (mask & (1 << d)) ? pv[d] : vr[d] + dt * locally_damped(f[d], vr[d], eta) / m;
        xr += dt * vr;
        wr = (mask & 4) ? pw : wr + dt * locally_damped(torque, wr, eta) / inertia;
        angle_r += dt * wr;
        advance_translation<Space2>(x, v, f, m, pv, mask, dt, eta);
        advance_rotation(Space2{}, angle, w, torque, inertia, pw, mask, dt, eta);
        EXPECT_EQ(x, xr);
        EXPECT_EQ(v, vr);
        EXPECT_EQ(angle, angle_r);
        EXPECT_EQ(w, wr);
    }
}
