// The pure laws alone: linear spring contact, strain bond, local damping.
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/laws/local_damping.hpp"
#include "dem/laws/mechsys_bond.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/laws/tension_shear_bond.hpp"
#include "measure/measurements.hpp"

#include <gtest/gtest.h>

using namespace thermodem;
using namespace thermodem::dem;

TEST(LinearSpringContact, NormalForceIsStiffnessTimesOverlap) {
    Vec2 spring = Vec2::Zero();
    const LinearSpringContact::Params p{2e6, 1e6, 0.3, 0.0};
    const auto f =
        LinearSpringContact::evaluate<2>({Vec2(0, 1), 1e-4, Vec2::Zero(), 1.0, 1e-6}, p, spring);
    EXPECT_DOUBLE_EQ(f.normal_force, 200.0);
    EXPECT_DOUBLE_EQ(f.force.y(), 200.0);
    EXPECT_DOUBLE_EQ(f.force.x(), 0.0);
}

TEST(LinearSpringContact, TangentialSpringGrowsThenSlidesAtCoulombLimit) {
    Vec2 spring = Vec2::Zero();
    const LinearSpringContact::Params p{2e6, 1e6, 0.3, 0.0};
    const ContactKinematics<2> k{Vec2(0, 1), 1e-4, Vec2(0.01, 0), 1.0, 1e-6};
    auto f = LinearSpringContact::evaluate<2>(k, p, spring);
    EXPECT_NEAR(f.force.x(), -1e6 * 0.01 * 1e-6, 1e-15); // -K_t v Δt after one step
    for (int i = 0; i < 10000; ++i)
        f = LinearSpringContact::evaluate<2>(k, p, spring);
    EXPECT_NEAR(f.force.x(), -0.3 * 200.0, 1e-12); // capped at μ F_n
    EXPECT_NEAR(spring.x(), 0.3 * 200.0 / 1e6, 1e-18);
}

TEST(LinearSpringContact, ViscousDampingNeverPulls) {
    Vec2 spring = Vec2::Zero();
    const LinearSpringContact::Params p{1e6, 1e6, 0.5, 0.5};
    // Separating fast: K δ − γ v_n < 0 must give zero force (contacts are compressive only).
    const auto f =
        LinearSpringContact::evaluate<2>({Vec2(0, 1), 1e-6, Vec2(0, 10.0), 1.0, 1e-6}, p, spring);
    EXPECT_EQ(f.normal_force, 0.0);
    EXPECT_NEAR(f.force.norm(), 0.0, 1e-12);
}

TEST(StrainBond, TractionsAndCriterion) {
    const StrainBond::Params p{2e9, 1e9, 0.02};
    const BondTraction t = StrainBond::evaluate(0.01, -0.005, p);
    EXPECT_DOUBLE_EQ(t.normal, 2e7);
    EXPECT_DOUBLE_EQ(t.tangential, -5e6);
    EXPECT_DOUBLE_EQ(t.criterion, 0.75);
}

TEST(StrainBond, CompressionBreaksLikeTension) {
    const StrainBond::Params p{2e9, 1e9, 0.02};
    EXPECT_DOUBLE_EQ(StrainBond::evaluate(-0.03, 0.0, p).criterion, 1.5); // Eq. 3 uses |ε_n|
}

TEST(TensionShearBond, SameTractionsCompressionNeverBreaks) {
    const TensionShearBond::Params p{2e9, 1e9, 0.02, 0.05};
    const BondTraction t = TensionShearBond::evaluate(0.01, -0.01, p);
    EXPECT_DOUBLE_EQ(t.normal, 2e7);
    EXPECT_DOUBLE_EQ(t.tangential, -1e7);
    EXPECT_DOUBLE_EQ(t.criterion, 0.01 / 0.02 + 0.01 / 0.05);
    // Squeezed ten times past the tensile threshold: only the shear part counts.
    const BondTraction c = TensionShearBond::evaluate(-0.2, 0.02, p);
    EXPECT_DOUBLE_EQ(c.normal, -4e8);
    EXPECT_DOUBLE_EQ(c.criterion, 0.02 / 0.05);
    EXPECT_GT(TensionShearBond::evaluate(0.0, 0.051, p).criterion, 1.0);
}

TEST(BrazilianTest, TensileStrengthOfAKnownForce) {
    // Eq. 27 by hand: F = 100 kN on a disc of D = 0.2 m, t = 0.1 m:
    // σt = 2 × 1e5 / (π × 0.2 × 0.1) = 3.18310 MPa.
    EXPECT_NEAR(measure::brazilian_tensile_strength(1e5, 0.2, 0.1), 3.1830989e6, 1.0);
    // Linear in the force, inverse in diameter and thickness.
    EXPECT_DOUBLE_EQ(measure::brazilian_tensile_strength(2e5, 0.4, 0.1),
                     measure::brazilian_tensile_strength(1e5, 0.2, 0.1));
}

TEST(LocalDamping, OpposesMotionByAFractionOfTheForce) {
    EXPECT_DOUBLE_EQ(locally_damped(10.0, 1.0, 0.7), 3.0);
    EXPECT_DOUBLE_EQ(locally_damped(10.0, -1.0, 0.7), 17.0);
    EXPECT_DOUBLE_EQ(locally_damped(-10.0, -1.0, 0.7), -3.0);
    EXPECT_DOUBLE_EQ(locally_damped(10.0, 0.0, 0.7), 10.0);
}

TEST(MechSysBond, ClipsCompressionAndCountsOnlyOpeningAndSliding) {
    const MechSysBond::Params p{2e9, 1e9, 0.02};
    const BondTraction t = MechSysBond::evaluate(0.01, -0.005, p);
    EXPECT_DOUBLE_EQ(t.normal, 2e7);
    EXPECT_DOUBLE_EQ(t.tangential, -5e6);
    EXPECT_DOUBLE_EQ(t.criterion, (0.01 + 0.005) / 0.02); // one threshold, Eq. 3
    EXPECT_DOUBLE_EQ(t.opening, 0.5);
    const BondTraction c = MechSysBond::evaluate(-0.2, 0.004, p);
    EXPECT_EQ(c.normal, 0.0);                    // the bond carries no compression
    EXPECT_DOUBLE_EQ(c.criterion, 0.004 / 0.02); // and compression does not break it
    EXPECT_EQ(c.opening, 0.0);
}
