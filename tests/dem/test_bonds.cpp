// A bonded pair of squares: force = M A ε below the threshold, breakage exactly above it.
#include "dem/kernels.hpp"
#include "dem/laws/tension_shear_bond.hpp"
#include "dem/world.hpp"
#include "world_builder.hpp"

#include <gtest/gtest.h>

using namespace thermodem;
using namespace thermodem::testing;

namespace {
constexpr double r = 0.01, L0 = 2 * r, area = 1.0 * 0.1; // face length 1 m × thickness 0.1 m

/// A = [0,1]², B = [0,1]×[1,2], bonded along y = 1; B then displaced rigidly by d.
dem::World bonded_pair(const Vec2& d, const dem::Material& m = test_material(),
                       const std::string& bond_law = "strain_threshold") {
    dem::World w = make_world({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1, 2}, {0, 2}},
                              {{0, 1, 2, 3}, {3, 2, 4, 5}}, r, m, 0.0, 1e-6, bond_law);
    EXPECT_EQ(w.bonds().size(), 1);
    shift(w, 1, d);
    return w;
}
} // namespace

TEST(Bond, NormalForceIsModulusTimesAreaTimesStrain) {
    const double eps = 0.004; // criterion 0.4
    dem::World w = bonded_pair({0, eps * L0});
    w.step();
    EXPECT_EQ(w.bonds_intact(), 1);
    EXPECT_NEAR(w.grains().force[1].y(), -1e8 * area * eps, 1e-9 * 1e8 * area * eps);
    EXPECT_NEAR(w.grains().force[1].x(), 0.0, 1e-6);
    EXPECT_NEAR(w.grains().torque[1], 0.0, 1e-6);
    EXPECT_NEAR(w.bonds().normal_strain[0][0], eps, 1e-12);
    EXPECT_NEAR(w.bonds().normal_strain[0][1], eps, 1e-12);
}

TEST(Bond, TangentialForceIsModulusTimesAreaTimesStrain) {
    const double eps = 0.003;
    dem::World w = bonded_pair({eps * L0, 0});
    w.step();
    EXPECT_NEAR(w.grains().force[1].x(), -5e7 * area * eps, 1e-9 * 5e7 * area * eps);
    EXPECT_NEAR(w.grains().force[0].x(), 5e7 * area * eps, 1e-9 * 5e7 * area * eps);
}

TEST(Bond, RigidRotationOfThePairLeavesNoStrain) {
    dem::World w = bonded_pair({0, 0});
    // Rotate the pair about A's centre (0.5, 0.5) by 0.3 rad.
    const double c = std::cos(0.3), s = std::sin(0.3);
    for (int g = 0; g < 2; ++g) {
        const Vec2 rel = w.grains().position[g] - Vec2(0.5, 0.5);
        w.grains().position[g] = Vec2(0.5, 0.5) + rotate(rel, c, s);
        w.grains().orientation[g] = 0.3;
    }
    w.step();
    EXPECT_NEAR(w.bonds().normal_strain[0][0], 0.0, 1e-12);
    EXPECT_NEAR(w.bonds().tangential_strain[0][1], 0.0, 1e-12);
}

TEST(Bond, BreaksExactlyWhenTheCriterionExceedsOne) {
    // (|ε_n| + |ε_t|)/ε_th with ε_th = 0.01: 0.006 + 0.0039 = 0.99 holds, 0.006 + 0.0041 breaks.
    dem::World holds = bonded_pair({0.0039 * L0, 0.006 * L0});
    holds.step();
    EXPECT_EQ(holds.bonds_intact(), 1);
    EXPECT_TRUE(holds.cracks().empty());

    dem::World breaks = bonded_pair({0.0041 * L0, 0.006 * L0});
    breaks.step();
    EXPECT_EQ(breaks.bonds_intact(), 0);
    ASSERT_EQ(breaks.cracks().size(), 1u);
    const dem::Crack& crack = breaks.cracks().front();
    EXPECT_EQ(crack.mode, dem::CrackMode::tensile);
    EXPECT_EQ(crack.grain_a + crack.grain_b, 1);
    EXPECT_NEAR(crack.position.x(), 0.5 + 0.5 * 0.0041 * L0, 1e-9);
    EXPECT_NEAR(crack.position.y(), 1.0 + 0.5 * 0.006 * L0, 1e-9);
    // A broken bond carries no force, now or later.
    EXPECT_NEAR(breaks.grains().force[1].norm(), 0.0, 1e-9);
    breaks.step();
    EXPECT_NEAR(breaks.grains().force[1].norm(), 0.0, 1e-9);
}

TEST(Bond, ShearDominatedFailureIsShearMode) {
    dem::World w = bonded_pair({0.009 * L0, 0.002 * L0});
    w.step();
    ASSERT_EQ(w.cracks().size(), 1u);
    EXPECT_EQ(w.cracks().front().mode, dem::CrackMode::shear);
}

TEST(Bond, RelativeRotationIsResistedByAMoment) {
    // Rotating B about the face midpoint opens one Gauss point and closes the other:
    // the two-point rule gives the moment of a linear traction, M = M_n t L³ θ / (12 L0).
    dem::Material soft_contacts = test_material(); // so that the corner contact adds no moment
    auto& contact = soft_contacts.contact_params<dem::LinearSpringContact>();
    contact.normal_stiffness = contact.tangential_stiffness = 1e-3;
    dem::World w = bonded_pair({0, 0}, soft_contacts);
    const double theta = 1e-4;
    const Vec2 mid(0.5, 1.0);
    const Vec2 rel = w.grains().position[1] - mid;
    w.grains().position[1] = mid + rotate(rel, std::cos(theta), std::sin(theta));
    w.grains().orientation[1] = theta;
    w.step();
    const double moment_about_mid =
        w.grains().torque[1] + cross(w.grains().position[1] - mid, w.grains().force[1]);
    EXPECT_NEAR(moment_about_mid, -1e8 * 0.1 * theta / (12 * L0),
                2e-3 * 1e8 * 0.1 * theta / (12 * L0));
}

namespace {
/// The pair of Bond.RelativeRotationIsResistedByAMoment: B rotated by θ about the face
/// midpoint, contacts made negligible; returns B's moment about the midpoint after one step.
double moment_of_a_relative_rotation(double theta, const std::string& bond_law,
                                     dem::World* out = nullptr) {
    dem::Material soft_contacts = test_material();
    auto& contact = soft_contacts.contact_params<dem::LinearSpringContact>();
    contact.normal_stiffness = contact.tangential_stiffness = 1e-3;
    dem::World w = bonded_pair({0, 0}, soft_contacts, bond_law);
    const Vec2 mid(0.5, 1.0);
    const Vec2 rel = w.grains().position[1] - mid;
    w.grains().position[1] = mid + rotate(rel, std::cos(theta), std::sin(theta));
    w.grains().orientation[1] = theta;
    w.step();
    if (out) *out = w;
    return w.grains().torque[1] + cross(w.grains().position[1] - mid, w.grains().force[1]);
}
} // namespace

// The MechSys bond (laws/mechsys_bond.hpp): tension as the default law, no compression (the
// contacts carry it), no moment, and a rotation does not break it.
TEST(MechSysBond, PullsLikeTheDefaultLawButCarriesNoCompression) {
    const double eps = 0.004;
    dem::World pulled = bonded_pair({0, eps * L0}, test_material(), "mechsys");
    pulled.step();
    EXPECT_NEAR(pulled.grains().force[1].y(), -1e8 * area * eps, 1e-9 * 1e8 * area * eps);
    dem::World squeezed = bonded_pair({0.001 * L0, -eps * L0}, test_material(), "mechsys");
    squeezed.step();
    const dem::Bonds& b = squeezed.bonds();
    for (int q = 0; q < 2; ++q) {
        EXPECT_EQ(b.force[0][q].y(), 0.0); // no normal force in compression
        EXPECT_NEAR(b.force[0][q].x(), -0.5 * 5e7 * area * 0.001, 1e-6); // shear pulls back
    }
    EXPECT_GT(squeezed.grains().force[1].y(), 0.0); // the contacts push B back
}

TEST(MechSysBond, ResistsNoRelativeRotationAndARotationDoesNotBreakIt) {
    // Gauss points at ±L/(2√3) open and close by ±θ/(2√3) L / L0: θ = 1e-3 rad strains them by
    // ±0.0144 > ε_th = 0.01, the face centre not at all.
    const double theta = 1e-3;
    dem::World eq3(bonded_pair({0, 0}));
    const double eq3_moment = moment_of_a_relative_rotation(theta, "strain_threshold", &eq3);
    EXPECT_EQ(eq3.bonds_intact(), 0); // Eq. 3 at each Gauss point: the opened one breaks
    const double held_moment = moment_of_a_relative_rotation(1e-4, "strain_threshold");
    EXPECT_LT(held_moment, 0.0); // M_n t L³ θ / (12 L0) = 4.2 N m at 1e-4 rad
    dem::World mechsys(bonded_pair({0, 0}));
    const double moment = moment_of_a_relative_rotation(theta, "mechsys", &mechsys);
    EXPECT_LT(std::abs(moment), 1e-6 * std::abs(held_moment)) << moment << " " << eq3_moment;
    EXPECT_EQ(mechsys.bonds_intact(), 1);
}

// The crack mode is the active law's: a tension_shear bond whose one Gauss point fails by
// opening is tensile, even where the other Gauss point has the larger |ε_n| + |ε_t|
// (the measure of Eq. 3, which chose the point before).
TEST(BondFailure, ChosenByTheActiveLawsCriterion) {
    dem::Bonds b;
    b.normal_strain = {{0.012, -0.001}};
    b.tangential_strain = {{0.0, 0.02}};
    const dem::TensionShearBond::Params p{2e9, 2e9, 0.0115, 0.053};
    const dem::BondFailure ts = dem::bond_failure<dem::TensionShearBond>(b, 0, p);
    EXPECT_EQ(ts.gauss_point, 0); // criterion 1.04 against 0.38
    EXPECT_TRUE(ts.tensile);
    const dem::StrainBond::Params one_threshold{2e9, 2e9, 0.0115};
    const dem::BondFailure eq3 = dem::bond_failure<dem::StrainBond>(b, 0, one_threshold);
    EXPECT_EQ(eq3.gauss_point, 1); // (|ε_n| + |ε_t|)/ε_th: 1.04 against 1.83
    EXPECT_FALSE(eq3.tensile);
    // compression-dominated failure under Eq. 3 is not tensile
    b.normal_strain = {{-0.02, -0.02}};
    EXPECT_FALSE(dem::bond_failure<dem::StrainBond>(b, 0, one_threshold).tensile);
}
