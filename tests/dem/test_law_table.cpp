// The law table: each law reads its own keys, mixes two materials into the world's per-pair
// tables, and refuses parameters that belong to another law.
#include "dem/laws/law_entry.hpp"
#include "dem/laws/law_table.hpp"
#include "dem/laws/tension_shear_bond.hpp"
#include "dem/world.hpp"
#include "world_builder.hpp"

#include <gtest/gtest.h>

using namespace thermodem;
using namespace thermodem::testing;

namespace {

// The worked example of ARCHITECTURE.md ("Adding a law"), as written there: a law is this
// struct; its table row is bond_law_entry<StrengthBond>(). Nothing else is edited.
//
// Strength bond (a stress criterion, as PFC's parallel bond): elastic as Eq. 2,
//   σ_n = M_n ε_n,   τ = M_t ε_t                                            (Pa)
// broken when the tensile stress passes σ_t or the shear stress passes the cohesion c:
//   max(⟨σ_n⟩/σ_t, |τ|/c) > 1
// Parameters (> 0, required): M_n bond_normal_modulus_Pa, M_t bond_tangential_modulus_Pa,
// σ_t bond_tensile_strength_Pa, c bond_cohesion_Pa; two materials: the mean of each.
struct StrengthBond {
    static constexpr const char* keyword = "strength";
    struct Params {
        double normal_modulus, tangential_modulus, tensile_strength, cohesion;
    };
    static Params read(dem::ParameterSource& s) {
        return {s.number("bond_normal_modulus_Pa", Bounds::positive()),
                s.number("bond_tangential_modulus_Pa", Bounds::positive()),
                s.number("bond_tensile_strength_Pa", Bounds::positive()),
                s.number("bond_cohesion_Pa", Bounds::positive())};
    }
    static Params mix(const Params& a, const Params& b) {
        return {0.5 * (a.normal_modulus + b.normal_modulus),
                0.5 * (a.tangential_modulus + b.tangential_modulus),
                0.5 * (a.tensile_strength + b.tensile_strength), 0.5 * (a.cohesion + b.cohesion)};
    }
    static double normal_modulus(const Params& p) { return p.normal_modulus; }
    static double modulus_bound(const Params& p) {
        return std::max(p.normal_modulus, p.tangential_modulus);
    }
    static dem::BondTraction evaluate(double normal_strain, double tangential_strain,
                                      const Params& p) {
        const double sigma = p.normal_modulus * normal_strain;
        const double tau = p.tangential_modulus * tangential_strain;
        const double opening = std::max(sigma, 0.0) / p.tensile_strength;
        return {sigma, tau, std::max(opening, std::abs(tau) / p.cohesion), opening};
    }
};

/// Two bonded unit squares of materials 0 and 1.
dem::World two_materials(const std::vector<dem::Material>& materials,
                         const std::string& bond_law = "strain_threshold") {
    specimen::Tessellation t;
    t.source = "test cells";
    t.nodes = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}, {2, 1}};
    t.add_cell({0, 1, 2, 3});
    t.add_cell({1, 4, 5, 2});
    const specimen::Specimen s = specimen::build_specimen(t, 0.01);
    dem::WorldConfig config;
    config.thickness = 0.1;
    config.bond_law = bond_law;
    return dem::World(s, {0, 1}, materials, config);
}

} // namespace

TEST(LawTable, EachLawNamesTheKeysItReads) {
    using Keys = std::vector<std::string>;
    EXPECT_EQ(dem::parameter_keys(dem::contact_law("linear_spring").read),
              (Keys{"contact_normal_stiffness_N_m", "contact_tangential_stiffness_N_m",
                    "friction_coefficient", "contact_damping_ratio"}));
    const Keys strain = {"bond_normal_modulus_Pa", "bond_tangential_modulus_Pa",
                         "bond_strain_threshold"};
    EXPECT_EQ(dem::parameter_keys(dem::bond_law("strain_threshold").read), strain);
    EXPECT_EQ(dem::parameter_keys(dem::bond_law("mechsys").read), strain);
    Keys tension_shear = strain;
    tension_shear.push_back("bond_shear_strain_threshold");
    EXPECT_EQ(dem::parameter_keys(dem::bond_law("tension_shear").read), tension_shear);
}

TEST(LawTable, TwoMaterialsMixByTheLawsMean) {
    dem::Material a = test_material(), b = test_material();
    a.bond = dem::StrainBond::Params{1e8, 5e7, 0.01};
    b.bond = dem::StrainBond::Params{3e8, 1e8, 0.03};
    const dem::World w = two_materials({a, b});
    const auto& table = w.bond_pair_params<dem::StrainBond>();
    ASSERT_EQ(table.size(), 4u); // a·n + b over 2 materials
    EXPECT_EQ(table[0].normal_modulus, 1e8);
    EXPECT_EQ(table[3].normal_modulus, 3e8);
    for (int pair : {1, 2}) { // a–b and b–a alike
        EXPECT_DOUBLE_EQ(table[pair].normal_modulus, 2e8);
        EXPECT_DOUBLE_EQ(table[pair].tangential_modulus, 7.5e7);
        EXPECT_DOUBLE_EQ(table[pair].strain_threshold, 0.02);
    }
    ASSERT_EQ(w.bonds().size(), 1);
    EXPECT_DOUBLE_EQ(w.bond_normal_modulus(0), 2e8); // what the relaxation's k_b uses
}

TEST(LawTable, PlatenTakesItsSurfaceAndTheMaterialsRest) {
    dem::Material a = test_material();
    a.contact = dem::LinearSpringContact::Params{1e6, 5e5, 0.5, 0.2};
    dem::World w = two_materials({a, a});
    dem::Platen p;
    p.surface.normal_stiffness = 1e9; // the tangential one left to the material
    p.surface.friction = 0.1;
    w.add_platen(p, 0);
    const auto& q = w.platens().front().contact.get<dem::LinearSpringContact::Params>();
    EXPECT_EQ(q.normal_stiffness, 1e9);
    EXPECT_EQ(q.tangential_stiffness, 5e5);
    EXPECT_EQ(q.friction, 0.1);
    EXPECT_EQ(q.damping_ratio, 0.2);
}

TEST(LawTable, ParametersOfAnotherLawAreRefused) {
    // a material read for strain_threshold handed to a tension_shear world
    try {
        two_materials({test_material(), test_material()}, "tension_shear");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("material 'test': its bond parameters are not those "
                                             "of the bond law \"tension_shear\""),
                  std::string::npos)
            << e.what();
    }
    dem::Material m = test_material();
    m.bond = dem::TensionShearBond::Params{1e8, 5e7, 0.01, 0.02};
    EXPECT_NO_THROW(two_materials({m, m}, "tension_shear"));
    EXPECT_THROW(dem::bond_law("no_such_law"), InputError);
}

TEST(LawTable, APlatenContactSetAfterItWasAddedActsAsSet) {
    // both grains 1e-4 into a platen below them: F_n = K_n δ with the platen's K_n of now
    dem::World w = two_materials({test_material(), test_material()});
    dem::Platen p;
    p.normal = {0, 1};
    p.point = {0, 1e-4}; // the grains' rims reach down to y = 0
    p.surface.normal_stiffness = 1e6;
    w.add_platen(p, 0);
    w.step();
    const double before = w.platens()[0].reaction.y();
    auto stiffer = w.platens()[0].contact.get<dem::LinearSpringContact::Params>();
    stiffer.normal_stiffness = 2e6;
    w.set_platen_contact(0, stiffer);
    w.step();
    EXPECT_LT(before, 0.0);
    EXPECT_NEAR(w.platens()[0].reaction.y(), 2.0 * before, 1e-6 * std::abs(before));
    // another law's Params are refused
    EXPECT_THROW(w.set_platen_contact(0, dem::StrainBond::Params{}), dem::LawParametersError);
}

TEST(LawTable, TheWorkedExampleLawIsOneStructAndOneRow) {
    const dem::BondLawEntry entry = dem::bond_law_entry<StrengthBond>();
    EXPECT_EQ(dem::parameter_keys(entry.read),
              (std::vector<std::string>{"bond_normal_modulus_Pa", "bond_tangential_modulus_Pa",
                                        "bond_tensile_strength_Pa", "bond_cohesion_Pa"}));
    // A = [0,1]², B above it, bonded along y = 1 (face 1 m × 0.1 m, L0 = 2r); B pulled by δ.
    constexpr double r = 0.01, L0 = 2 * r, area = 0.1, delta = 1e-5, mn = 1e9;
    dem::World w = make_world({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1, 2}, {0, 2}},
                              {{0, 1, 2, 3}, {3, 2, 4, 5}}, r);
    w.step(); // the world frame of the grains (rotations) for the kernel
    shift(w, 1, {0, delta});
    dem::Material m = test_material();
    m.bond = StrengthBond::Params{mn, 5e8, 1e6, 2e6};
    const dem::LawParameters table = entry.pair_table({m});
    dem::Bonds bonds = w.bonds();
    std::vector<std::uint8_t> just_broken(bonds.size(), 0);
    entry.bonds(w.grains(), bonds, table, just_broken);
    // σ_n = M_n δ/L0 = 0.5 MPa < σ_t: intact, pulling B back with A σ_n
    EXPECT_EQ(just_broken[0], 0);
    EXPECT_NEAR((bonds.force[0][0] + bonds.force[0][1]).y(), -area * mn * delta / L0,
                1e-9 * area * mn * delta / L0);
    EXPECT_DOUBLE_EQ(entry.normal_modulus(table, 0), mn);
    // three times further: σ_n = 1.5 MPa > σ_t, a tensile crack
    shift(w, 1, {0, 2 * delta});
    entry.bonds(w.grains(), bonds, table, just_broken);
    EXPECT_EQ(just_broken[0], 1);
    EXPECT_TRUE(entry.failure(bonds, 0, table).tensile);
}
