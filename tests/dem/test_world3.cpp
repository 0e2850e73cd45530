// The 3D world (dem/world3.hpp): platen contacts against K_n δ, an undamped collision that keeps
// momentum and energy, the elastic modulus of a bonded cubic lattice against its closed form
// at two loading rates, bond breakage leaving cracks, and bitwise identical runs at 1 and 2
// threads.
#include "dem/rigid_motion.hpp"
#include "dem/world3.hpp"
#include "specimen/specimen_builder3d.hpp"
#include "specimen/square_grid.hpp"
#include "specimen/voronoi3d.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

using namespace thermodem;
using namespace thermodem::dem;

namespace {

constexpr double kSide = 1e-3;   // cube side s (m)
constexpr double kRadius = 5e-5; // sweep radius r (m)
constexpr double kNormalStiffness = 1e7;
constexpr double kBondModulus = 1e10; // M_n (Pa)

Material rock(double friction = 0.5, double threshold = 0.01) {
    Material m;
    m.name = "rock";
    m.density = 2650.0;
    m.contact = LinearSpringContact::Params{kNormalStiffness, kNormalStiffness, friction, 0.0};
    m.bond = StrainBond::Params{kBondModulus, kBondModulus, threshold};
    return m;
}

World3 make_world(const specimen::Specimen3& spec, double damping = 0.0,
                  Material material = rock()) {
    World3Config config;
    config.local_damping = damping;
    World3 w(spec, std::vector<int>(spec.grains.size(), 0), {std::move(material)}, config);
    w.set_time_step(w.stable_time_step(0.1));
    return w;
}

constexpr std::uint8_t kAll =
    translation_bit(0) | translation_bit(1) | translation_bit(2) | kRotationBit;

// A fixed cube of core side s − 2r, its top face at distance d < r below a fixed platen:
// 4 vertex–face pairs of equal δ = r − d, weights 1/4, so the reaction is K_n δ, whatever the
// cube's turn about the platen normal.
TEST(World3, PlatenPressesAFlatFaceWithKnDelta) {
    for (const double turn : {0.0, 0.3, 0.785}) {
        specimen::Specimen3 spec = specimen::build_specimen3(
            specimen::cubic_grid(1, 1, 1, kSide, Vec3(-0.5, -0.5, -0.5) * kSide), kRadius);
        const Eigen::Quaterniond q(Eigen::AngleAxisd(turn, Vec3::UnitZ()));
        spec.grains[0].orientation = q * spec.grains[0].orientation;
        World3 w = make_world(spec);
        w.prescribe(0, kAll, Vec3::Zero(), Vec3::Zero());
        const double top_face = 0.5 * kSide - kRadius; // of the core
        const double d = 0.4 * kRadius;
        Platen3 p;
        p.normal = Vec3(0, 0, -1);
        p.point = Vec3(0, 0, top_face + d);
        w.add_platen(p);
        w.step();
        const double expected = kNormalStiffness * (kRadius - d);
        EXPECT_NEAR(w.platens()[0].reaction.z(), expected, 1e-9 * expected) << "turn " << turn;
        EXPECT_NEAR(w.platens()[0].reaction.head<2>().norm(), 0.0, 1e-9 * expected);
        EXPECT_EQ(w.platen_contacts().size(), 4);
    }
}

// Two free cubes (no bonds, no damping, no friction loss: μ = 0) collide face on face, off
// centre and with a spin: momentum and angular momentum are kept to rounding, the energy to
// the time step's resolution of the contact (feature pairs enter and leave during it): at a
// tenth of the critical step (about 22 steps a contact) 1.8e-3, at 1/40 of it 2.0e-4, at 1/80
// 5.5e-5. Asserted at 1/40: within 1e-3.
TEST(World3, UndampedCollisionKeepsMomentumAndEnergy) {
    specimen::Specimen3 spec =
        specimen::build_specimen3(specimen::cubic_grid(2, 1, 1, kSide, Vec3::Zero()), kRadius);
    spec.bonds.clear();
    spec.grains[1].centroid.x() += 1e-5;        // a gap (m)
    spec.grains[1].centroid.y() += 0.3 * kSide; // off centre: the impact makes them turn
    World3 w = make_world(spec, 0.0, rock(0.0));
    w.set_time_step(w.stable_time_step(0.025));
    Grains3& g = w.grains();
    // slow enough that the largest overlap stays well below r (δ ≈ v √(m_eff/K_n) ≈ 0.3 r)
    g.velocity[0] = Vec3(0.02, 0.0, 0.0);
    g.velocity[1] = Vec3(-0.02, 0.002, 0.0);
    g.angular_velocity[0] = Vec3(0.0, 0.0, 20.0);
    const auto momentum = [&] {
        return Vec3(g.mass[0] * g.velocity[0] + g.mass[1] * g.velocity[1]);
    };
    const auto angular = [&] {
        Vec3 l = Vec3::Zero();
        for (int i = 0; i < 2; ++i)
            l += g.mass[i] * g.position[i].cross(g.velocity[i]) +
                 angular_momentum(g.orientation[i], g.angular_velocity[i], g.moments[i]);
        return l;
    };
    const Vec3 p0 = momentum(), l0 = angular();
    const double e0 = w.kinetic_energy();
    bool touched = false;
    for (int s = 0; s < 80000; ++s) {
        w.step();
        touched = touched || w.contacts().size() > 0;
    }
    ASSERT_TRUE(touched);
    EXPECT_EQ(w.contacts().size(), 0) << "they separate again";
    EXPECT_LT((momentum() - p0).norm(), 1e-12 * p0.norm() + 1e-15);
    EXPECT_LT((angular() - l0).norm(), 1e-10 * l0.norm());
    EXPECT_NEAR(w.kinetic_energy(), e0, 1e-3 * e0);
}

// A 2 × 2 × 6 column of bonded cubes, the bottom layer fixed and the top layer pulled along z:
// each bond is a spring k = M_n s²/L0 (L0 = 2r) in series along the column and the side bonds
// are not strained (ν = 0), so E = k/s = M_n s/(2r) from the grain centres' strain.
double lattice_modulus(double pull_velocity) {
    constexpr int layers = 6;
    const specimen::Specimen3 spec =
        specimen::build_specimen3(specimen::cubic_grid(2, 2, layers, kSide), kRadius);
    World3 w = make_world(spec, 0.7);
    const auto layer = [](int i) { return i / 4; };
    for (int i = 0; i < w.grains().size(); ++i) {
        if (layer(i) == 0) w.prescribe(i, kAll, Vec3::Zero(), Vec3::Zero());
        if (layer(i) == layers - 1) w.prescribe(i, kAll, Vec3(0, 0, pull_velocity), Vec3::Zero());
    }
    const double height0 = (layers - 1) * kSide; // between the end layers' centres
    const double target_strain = 2e-4;
    const long steps = std::lround(target_strain * height0 / pull_velocity / w.config().time_step);
    for (long s = 0; s < steps; ++s)
        w.step();
    const Grains3& g = w.grains();
    double pull = 0.0, top = 0.0, bottom = 0.0;
    for (int i = 0; i < g.size(); ++i) {
        if (layer(i) == layers - 1) {
            pull -= g.force[i].z(); // what the bonds below hold the top layer back with
            top += g.position[i].z() / 4;
        }
        if (layer(i) == 0) bottom += g.position[i].z() / 4;
    }
    const double strain = (top - bottom - height0) / height0;
    const double stress = pull / (4 * kSide * kSide);
    return stress / strain;
}

TEST(World3, BondedCubeLatticeModulusMatchesClosedFormAtTwoRates) {
    const double expected = kBondModulus * kSide / (2 * kRadius);
    const double fast = lattice_modulus(0.02), slow = lattice_modulus(0.01);
    EXPECT_NEAR(fast, expected, 0.02 * expected);
    EXPECT_NEAR(slow, expected, 0.02 * expected);
    EXPECT_NEAR(fast, slow, 0.02 * slow);
}

// Pulled on further, the bonds of the column break at ε_n = ε_th: the column parts along one
// layer of faces (tensile cracks, with the faces' area and a normal along z).
TEST(World3, TensionBreaksOneLayerOfBondsIntoTensileCracks) {
    const specimen::Specimen3 spec =
        specimen::build_specimen3(specimen::cubic_grid(2, 2, 4, kSide), kRadius);
    World3 w = make_world(spec, 0.7, rock(0.5, 0.01));
    for (int i = 0; i < w.grains().size(); ++i) {
        if (i / 4 == 0) w.prescribe(i, kAll, Vec3::Zero(), Vec3::Zero());
        if (i / 4 == 3) w.prescribe(i, kAll, Vec3(0, 0, 0.05), Vec3::Zero());
    }
    while (w.cracks().empty() && w.step_count() < 200000)
        w.step();
    ASSERT_FALSE(w.cracks().empty());
    for (int s = 0; s < 2000; ++s)
        w.step();
    const auto& cracks = w.cracks();
    EXPECT_EQ(cracks.size(), 4u) << "one layer of the column's four vertical bonds";
    for (const Crack3& c : cracks) {
        EXPECT_NEAR(c.position.z(), cracks[0].position.z(), 1e-9) << "all in one layer";
        EXPECT_EQ(c.mode, CrackMode::tensile);
        EXPECT_NEAR(std::abs(c.normal.z()), 1.0, 1e-6);
        EXPECT_NEAR(c.area, kSide * kSide, 1e-12);
    }
}

// A bonded Voronoi box squeezed by two platens until bonds break: the same bits at 1 and 2
// threads (positions, orientations, cracks).
TEST(World3, OneAndTwoThreadsGiveTheSameBits) {
    specimen::VoronoiSettings settings;
    settings.grain_size = 1e-3;
    settings.seed = 7;
    const specimen::Specimen3 spec = specimen::build_specimen3(
        specimen::voronoi_tessellation3d(specimen::box_domain(4e-3, 4e-3, 6e-3), settings), 2e-5);
    const auto run = [&](int threads) {
        omp_set_num_threads(threads);
        World3 w = make_world(spec, 0.3, rock(0.5, 0.002));
        Platen3 top, bottom;
        top.normal = Vec3(0, 0, -1);
        top.point = Vec3(0, 0, 6e-3);
        top.velocity = Vec3(0, 0, -3.0);
        bottom.normal = Vec3(0, 0, 1);
        bottom.point = Vec3(0, 0, 0);
        w.add_platen(top);
        w.add_platen(bottom);
        for (int s = 0; s < 1000; ++s)
            w.step();
        return w;
    };
    const World3 one = run(1), two = run(2);
    omp_set_num_threads(omp_get_num_procs());
    ASSERT_GT(one.cracks().size(), 0u);
    ASSERT_GT(one.broad_phase_rebuilds(), 1) << "the lists were rebuilt while running";
    EXPECT_EQ(one.broad_phase_rebuilds(), two.broad_phase_rebuilds());
    EXPECT_TRUE(one.contacts().key == two.contacts().key);
    ASSERT_EQ(one.cracks().size(), two.cracks().size());
    for (int i = 0; i < one.grains().size(); ++i) {
        EXPECT_EQ(std::memcmp(one.grains().position[i].data(), two.grains().position[i].data(),
                              sizeof(Vec3)),
                  0);
        EXPECT_EQ(std::memcmp(one.grains().orientation[i].coeffs().data(),
                              two.grains().orientation[i].coeffs().data(), 4 * sizeof(double)),
                  0);
    }
    for (std::size_t c = 0; c < one.cracks().size(); ++c)
        EXPECT_EQ(one.cracks()[c].bond, two.cracks()[c].bond);
}

} // namespace
