// The law table: each law reads its own keys, mixes two materials into the world's per-pair
// tables, and refuses parameters that belong to another law.
#include "dem/laws/law_table.hpp"
#include "dem/laws/tension_shear_bond.hpp"
#include "dem/world.hpp"
#include "world_builder.hpp"

#include <gtest/gtest.h>

using namespace thermodem;
using namespace thermodem::testing;

namespace {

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
    EXPECT_THROW(two_materials({test_material(), test_material()}, "tension_shear"),
                 std::logic_error);
    dem::Material m = test_material();
    m.bond = dem::TensionShearBond::Params{1e8, 5e7, 0.01, 0.02};
    EXPECT_NO_THROW(two_materials({m, m}, "tension_shear"));
    EXPECT_THROW(dem::bond_law("no_such_law"), InputError);
}
