// 3D bonds at shared faces (dem/face_bond3.hpp): two bonded cubes pulled, sheared, twisted and
// bent against the face's closed-form stiffnesses; a rigid rotation of the pair strains nothing;
// the bond breaks at its threshold.
#include "dem/face_bond3.hpp"
#include "dem/laws/tension_shear_bond.hpp"
#include "geometry/face_quadrature.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace thermodem;
using namespace thermodem::dem;

namespace {

/// Cells a = [0,s]² × [0,s] and b = [0,s]² × [s,2s] bonded at their face z = s, eroded by r.
/// Anchors in the body frames (about the cells' centres), then placed by a motion of b.
struct BondedCubes {
    double s = 0.01, r = 1e-4;
    StrainBond::Params law{2e10, 1e10, 0.01};
    geometry::FaceQuadrature face;
    std::array<Vec3, 4> body_a, body_b;
    Vec3 centre_a{0.5 * s, 0.5 * s, 0.5 * s}, centre_b{0.5 * s, 0.5 * s, 1.5 * s};

    BondedCubes() {
        face = geometry::face_quadrature(
            {Vec3(0, 0, s), Vec3(s, 0, s), Vec3(s, s, s), Vec3(0, s, s)}, Vec3::UnitZ());
        for (int q = 0; q < 4; ++q) {
            body_a[q] = face.point[q] - r * face.normal - centre_a;
            body_b[q] = face.point[q] + r * face.normal - centre_b;
        }
    }
    double L0() const { return 2 * r; }

    /// b moved by a rotation R about the point `pivot` and a translation u; a fixed.
    FaceBondResult3 evaluate(const Mat3& R, const Vec3& pivot, const Vec3& u,
                             const Mat3& Ra = Mat3::Identity(), const Vec3& pivot_a = Vec3::Zero(),
                             bool move_a = false) const {
        const auto moved = [&](const Vec3& x, const Mat3& rot, const Vec3& p, const Vec3& t) {
            return Vec3(p + rot * (x - p) + t);
        };
        FaceBondState3 st;
        const Vec3 ca = move_a ? moved(centre_a, Ra, pivot_a, Vec3::Zero()) : centre_a;
        const Mat3 rot_a = move_a ? Ra : Mat3::Identity();
        const Vec3 cb = moved(centre_b, R, pivot, u);
        for (int q = 0; q < 4; ++q) {
            st.anchor_a[q] = ca + rot_a * body_a[q];
            st.anchor_b[q] = cb + R * body_b[q];
        }
        st.normal = (rot_a * face.normal + R * face.normal).normalized();
        st.rest_gap = 2 * r;
        st.inverse_length0 = 1.0 / L0();
        st.weight = face.weight;
        return evaluate_face_bond<StrainBond>(st, ca, cb, law);
    }
};

Mat3 rotation(const Vec3& axis, double angle) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// The moment of the bond forces on b about the point c.
Vec3 moment_about(const FaceBondResult3& r, const Vec3& c) {
    Vec3 m = Vec3::Zero();
    for (int q = 0; q < 4; ++q)
        m += (r.point[q] - c).cross(r.force[q]);
    return m;
}

/// The bond evaluated point by point, as the equations of dem/face_bond3.hpp read: the
/// reference whose bits the lane form must give.
template <class Law>
FaceBondResult3 point_by_point(const FaceBondState3& s, const Vec3& centre_a, const Vec3& centre_b,
                               const typename Law::Params& params) {
    FaceBondResult3 r;
    for (int q = 0; q < 4; ++q) {
        const Vec3 gap = s.anchor_b[q] - s.anchor_a[q];
        const double along = gap.dot(s.normal);
        r.normal_strain[q] = (along - s.rest_gap) * s.inverse_length0;
        r.tangential_strain[q] = (gap - along * s.normal) * s.inverse_length0;
        r.point[q] = 0.5 * (s.anchor_a[q] + s.anchor_b[q]);
    }
    if constexpr (evaluated_at_face_centre<Law>) {
        double en = 0.0;
        Vec3 et = Vec3::Zero();
        for (int q = 0; q < 4; ++q) {
            en += 0.25 * r.normal_strain[q];
            et += 0.25 * r.tangential_strain[q];
        }
        r.normal_strain.fill(en);
        r.tangential_strain.fill(et);
    }
    for (int q = 0; q < 4; ++q) {
        const Vec3& et = r.tangential_strain[q];
        const double et_norm = et.norm();
        const BondTraction t = Law::evaluate(r.normal_strain[q], et_norm, params);
        if (t.criterion > r.criterion) {
            r.criterion = t.criterion;
            r.tensile = t.opening >= 0.5 * t.criterion;
        }
        const Vec3 slide = et_norm > 0.0 ? Vec3(et / et_norm) : Vec3::Zero();
        const Vec3 f = -s.weight * (t.normal * s.normal + t.tangential * slide);
        r.force[q] = f;
        r.on_b.force += f;
        r.on_b.torque += (r.point[q] - centre_b).cross(f);
        r.on_a.force -= f;
        r.on_a.torque += (r.point[q] - centre_a).cross(-f);
    }
    return r;
}

template <class T> bool same_bits(const T& x, const T& y) {
    return std::memcmp(&x, &y, sizeof(T)) == 0;
}

bool same_bits(const FaceBondResult3& x, const FaceBondResult3& y) {
    return same_bits(x.point, y.point) && same_bits(x.force, y.force) &&
           same_bits(x.normal_strain, y.normal_strain) &&
           same_bits(x.tangential_strain, y.tangential_strain) &&
           same_bits(x.criterion, y.criterion) && x.tensile == y.tensile &&
           same_bits(x.on_a.force, y.on_a.force) && same_bits(x.on_a.torque, y.on_a.torque) &&
           same_bits(x.on_b.force, y.on_b.force) && same_bits(x.on_b.torque, y.on_b.torque);
}

/// Random bonds (strains up to 2%, a quarter of them with no sliding at all) evaluated by
/// evaluate_face_bond and point by point; returns how many differ in any bit.
template <class Law> int lane_mismatches(const typename Law::Params& params) {
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto random_vec = [&] { return Vec3(u(rng), u(rng), u(rng)); };
    int mismatches = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const double L0 = 2e-4;
        FaceBondState3 st;
        const bool sliding = trial % 4 != 0;
        st.normal = sliding ? Vec3(random_vec().normalized()) : Vec3::UnitZ();
        for (int q = 0; q < 4; ++q) {
            st.anchor_a[q] = 0.01 * random_vec();
            const Vec3 strain = 0.02 * (sliding ? random_vec() : Vec3(0, 0, u(rng)));
            st.anchor_b[q] = st.anchor_a[q] + L0 * (st.normal + strain);
        }
        st.rest_gap = L0;
        st.inverse_length0 = 1.0 / L0;
        st.weight = 2.5e-5;
        const Vec3 ca = 0.01 * random_vec(), cb = 0.01 * random_vec();
        if (!same_bits(evaluate_face_bond<Law>(st, ca, cb, params),
                       point_by_point<Law>(st, ca, cb, params)))
            ++mismatches;
    }
    return mismatches;
}

} // namespace

TEST(FaceBond3, OpeningAndSlidingGiveTheFaceStiffness) {
    const BondedCubes cubes;
    const double A = cubes.s * cubes.s, u = 1e-7;
    const auto pulled = cubes.evaluate(Mat3::Identity(), Vec3::Zero(), Vec3(0, 0, u));
    // F = −M_n A u/L0 on b, along the normal; nothing else
    EXPECT_NEAR(pulled.on_b.force.z(), -cubes.law.normal_modulus * A * u / cubes.L0(),
                1e-9 * cubes.law.normal_modulus * A * u / cubes.L0());
    EXPECT_NEAR(pulled.on_b.force.head<2>().norm(), 0.0, 1e-12);
    EXPECT_NEAR((pulled.on_a.force + pulled.on_b.force).norm(), 0.0, 1e-15);
    const auto slid = cubes.evaluate(Mat3::Identity(), Vec3::Zero(), Vec3(0.6 * u, -0.8 * u, 0));
    const Vec3 expected =
        -cubes.law.tangential_modulus * A / cubes.L0() * Vec3(0.6 * u, -0.8 * u, 0);
    EXPECT_NEAR((slid.on_b.force - expected).norm(), 0.0, 1e-9 * expected.norm());
}

TEST(FaceBond3, TwistAndBendingGiveThePolarAndAxialMoments) {
    // b turned by θ about an axis through the face centroid: the moment about the centroid is
    // −M_t J θ/L0 for a twist (J = I1 + I2 = s⁴/6) and −M_n I θ/L0 for bending (I = s⁴/12),
    // up to O(θ) and the slide θ r of the anchors above the face.
    const BondedCubes cubes;
    const double theta = 1e-6, s4 = std::pow(cubes.s, 4);
    const Vec3 c = cubes.face.centroid;
    const auto twisted = cubes.evaluate(rotation(Vec3::UnitZ(), theta), c, Vec3::Zero());
    const double twist = cubes.law.tangential_modulus * (s4 / 6.0) * theta / cubes.L0();
    EXPECT_NEAR(moment_about(twisted, c).z(), -twist, 1e-6 * twist);
    EXPECT_NEAR(twisted.on_b.force.norm(), 0.0, 1e-8 * twist / cubes.s); // round-off
    const auto bent = cubes.evaluate(rotation(Vec3::UnitX(), theta), c, Vec3::Zero());
    const double bend = cubes.law.normal_modulus * (s4 / 12.0) * theta / cubes.L0();
    EXPECT_NEAR(moment_about(bent, c).x(), -bend, 1e-6 * bend);
    // about a face diagonal: the square's second moment is the same in every direction
    const auto diagonal = cubes.evaluate(rotation(Vec3(1, 1, 0), theta), c, Vec3::Zero());
    EXPECT_NEAR(moment_about(diagonal, c).dot(Vec3(1, 1, 0).normalized()), -bend, 1e-6 * bend);
}

TEST(FaceBond3, RigidRotationOfThePairStrainsNothing) {
    const BondedCubes cubes;
    const Mat3 R = rotation(Vec3(0.3, -1.0, 0.5), 0.9);
    const Vec3 pivot(0.2, 0.1, -0.3);
    const auto r = cubes.evaluate(R, pivot, Vec3::Zero(), R, pivot, /*move_a=*/true);
    for (int q = 0; q < 4; ++q) {
        EXPECT_NEAR(r.normal_strain[q], 0.0, 1e-10);
        EXPECT_NEAR(r.tangential_strain[q].norm(), 0.0, 1e-10);
    }
    EXPECT_LT(r.criterion, 1e-8);
}

TEST(FaceBond3, BreaksAtTheStrainThreshold) {
    const BondedCubes cubes;
    const double at_threshold = cubes.law.strain_threshold * cubes.L0();
    EXPECT_LT(
        cubes.evaluate(Mat3::Identity(), Vec3::Zero(), Vec3(0, 0, 0.999 * at_threshold)).criterion,
        1.0);
    EXPECT_GT(
        cubes.evaluate(Mat3::Identity(), Vec3::Zero(), Vec3(0, 0, 1.001 * at_threshold)).criterion,
        1.0);
    // sliding: |ε_t| = ε_th at 45° in the plane
    const double d = at_threshold / std::sqrt(2.0);
    EXPECT_NEAR(cubes.evaluate(Mat3::Identity(), Vec3::Zero(), Vec3(d, d, 0)).criterion, 1.0, 1e-9);
}

TEST(FaceBond3, LanesGiveThePointByPointBits) {
    // The four points evaluated side by side (vectorised) give every bit of the plain loop,
    // for each built-in law (this unit is compiled without fused multiply-add contraction, as
    // the kernels' is).
    EXPECT_EQ(lane_mismatches<StrainBond>({2e10, 1e10, 0.01}), 0);
    EXPECT_EQ(lane_mismatches<TensionShearBond>({2e10, 1e10, 0.01, 0.02}), 0);
    EXPECT_EQ(lane_mismatches<MechSysBond>({2e10, 1e10, 0.01}), 0);
}
