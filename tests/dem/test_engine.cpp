// The engine both worlds run on (dem/engine.hpp): its constructor's checks, the same in 2D and
// 3D, and the default Verlet skin against its closed form on square and cubic grids.
#include "common/errors.hpp"
#include "dem/world.hpp"
#include "dem/world3.hpp"
#include "specimen/specimen_builder.hpp"
#include "specimen/specimen_builder3d.hpp"
#include "specimen/square_grid.hpp"
#include "world_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

using namespace thermodem;
using namespace thermodem::dem;

namespace {

constexpr double kCell = 1e-3; // cell size h (m)

specimen::Specimen grid2(double r) {
    return specimen::build_specimen(specimen::square_grid(3, 2, kCell), r);
}

specimen::Specimen3 grid3(double r) {
    return specimen::build_specimen3(specimen::cubic_grid(3, 2, 2, kCell), r);
}

/// Builds the 2D and the 3D world of the grids with these grain materials and materials.
struct BothWorlds {
    std::function<std::vector<int>(std::size_t grains)> grain_material = [](std::size_t n) {
        return std::vector<int>(n, 0);
    };
    std::vector<Material> materials{thermodem::testing::test_material()};
    double verlet_skin = 0.0;
    double sweep_radius = 1e-5;

    World world2() const {
        const specimen::Specimen s = grid2(sweep_radius);
        WorldConfig c;
        c.verlet_skin = verlet_skin;
        return World(s, grain_material(s.grains.size()), materials, c);
    }
    World3 world3() const {
        const specimen::Specimen3 s = grid3(sweep_radius);
        World3Config c;
        c.verlet_skin = verlet_skin;
        return World3(s, grain_material(s.grains.size()), materials, c);
    }
};

/// The InputError's message of make(), or "" when it throws none.
template <class Make> std::string input_error(Make make) {
    try {
        make();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

void expect_both_refuse(const BothWorlds& b, const std::string& message) {
    EXPECT_NE(input_error([&] { b.world2(); }).find(message), std::string::npos)
        << "2D: " << input_error([&] { b.world2(); });
    EXPECT_NE(input_error([&] { b.world3(); }).find(message), std::string::npos)
        << "3D: " << input_error([&] { b.world3(); });
}

} // namespace

TEST(Engine, BothWorldsRefuseAMaterialWithTheParametersOfAnotherLaw) {
    BothWorlds b;
    b.materials[0].contact = StrainBond::Params{1e8, 5e7, 0.01}; // a bond law's, as contact
    expect_both_refuse(b, "material 'test': its contact parameters are not those of the contact "
                          "law \"linear_spring\"");
    b.materials[0] = thermodem::testing::test_material();
    b.materials[0].bond = LinearSpringContact::Params{1e6, 5e5, 0.5, 0.0};
    expect_both_refuse(b, "material 'test': its bond parameters are not those of the bond law "
                          "\"strain_threshold\"");
}

TEST(Engine, BothWorldsRefuseGrainMaterialsThatAreNotOneMaterialEach) {
    BothWorlds b;
    b.grain_material = [](std::size_t n) {
        std::vector<int> m(n, 0);
        m[n - 1] = 1; // one material only
        return m;
    };
    expect_both_refuse(b, "grain material 1 is not one of the 1 materials");
    b.grain_material = [](std::size_t n) { return std::vector<int>(n - 1, 0); };
    expect_both_refuse(b, "grains but");
    b.grain_material = [](std::size_t n) { return std::vector<int>(n, 0); };
    b.materials.clear();
    expect_both_refuse(b, "no material defined");
}

// The default skin is max(0.01 b, r/2), b the mean bounding radius of the grains: 2D the core's
// farthest vertex, (h/2 − r)√2 for a square cell eroded by r; 3D the core's plus r, (h/2 − r)√3 +
// r.
TEST(Engine, DefaultVerletSkinIsAHundredthOfTheBoundOrHalfTheSweepRadius) {
    for (const double r : {1e-3 * kCell, 0.05 * kCell}) {
        BothWorlds b;
        b.sweep_radius = r;
        const double bound2 = (0.5 * kCell - r) * std::sqrt(2.0);
        const double bound3 = (0.5 * kCell - r) * std::sqrt(3.0) + r;
        const double skin2 = std::max(0.01 * bound2, 0.5 * r);
        const double skin3 = std::max(0.01 * bound3, 0.5 * r);
        EXPECT_NEAR(b.world2().config().verlet_skin, skin2, 1e-12 * skin2) << "r = " << r;
        EXPECT_NEAR(b.world3().config().verlet_skin, skin3, 1e-12 * skin3) << "r = " << r;
    }
    // r = h/1000 gives 0.01 b (b = 7.06e-4 m in 2D), r = h/20 gives r/2: both branches tested.
    EXPECT_GT(0.01 * (0.5 * kCell - 1e-6) * std::sqrt(2.0), 0.5e-6);
    EXPECT_LT(0.01 * (0.5 * kCell - 5e-5) * std::sqrt(3.0) + 0.01 * 5e-5, 0.5 * 5e-5);
    BothWorlds configured;
    configured.verlet_skin = 3e-6;
    EXPECT_EQ(configured.world2().config().verlet_skin, 3e-6);
    EXPECT_EQ(configured.world3().config().verlet_skin, 3e-6);
}
