// The 3D world (dem/world3.hpp): platen contacts and bonded-face contacts against K_n δ, an
// undamped collision that keeps momentum and energy, the elastic modulus of a bonded cubic
// lattice against its closed form at two loading rates, bond breakage leaving cracks, bitwise
// identical runs at 1 and 2 threads, and exact restarts from a saved state (in memory and
// through an HDF5 checkpoint).
#include "common/errors.hpp"
#include "dem/kernels3.hpp"
#include "dem/rigid_motion.hpp"
#include "dem/world3.hpp"
#include "io/checkpoint.hpp"
#include "specimen/specimen_builder3d.hpp"
#include "specimen/square_grid.hpp"
#include "specimen/voronoi3d.hpp"
#include "world_builder.hpp"

#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>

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

/// A top platen at z = height moving down at 3 m/s and a fixed bottom one at z = 0 (added in
/// that order): the squeeze of the thread and restart tests.
void add_squeezing_platens(World3& w, double height) {
    Platen3 top, bottom;
    top.normal = Vec3(0, 0, -1);
    top.point = Vec3(0, 0, height);
    top.velocity = Vec3(0, 0, -3.0);
    bottom.normal = Vec3(0, 0, 1);
    bottom.point = Vec3(0, 0, 0);
    w.add_platen(top);
    w.add_platen(bottom);
}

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
        w.prescribe(0, kAllDegreesOfFreedom3, Vec3::Zero(), Vec3::Zero());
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

// Two bonded cubes side by side along x, both held, grain 1 pushed δ = 0.3 r toward grain 0 and
// turned about the face normal (x) by `turn`: the bonded face's four quadrature points all
// overlap by δ (weights 1/4), so the contact pushes grain 0 by K_n δ along −x, whatever the
// turn. The feature-pair search (the option off, or the bond broken) finds the same K_n δ for
// the aligned faces: their 4 vertex–face and 4 face–vertex pairs have δ each. The bond made
// from grain 1 to grain 0 instead (the other order of the candidate pair) gives the same.
Vec3 bonded_cubes_contact_force(double turn, bool bonded_face_contact, bool break_bond,
                                int* bonded_pairs, bool reversed_bond = false) {
    specimen::Specimen3 spec =
        specimen::build_specimen3(specimen::cubic_grid(2, 1, 1, kSide, Vec3::Zero()), kRadius);
    if (reversed_bond) { // the bond from grain 1 to grain 0: the other order of the candidate's
        specimen::BondSeed3& seed = spec.bonds.at(0);
        std::swap(seed.grain_a, seed.grain_b);
        seed.normal = -seed.normal;
        std::reverse(seed.polygon.begin(), seed.polygon.end());
    }
    World3Config config;
    config.bonded_face_contact = bonded_face_contact;
    World3 w(spec, {0, 0}, {rock()}, config);
    w.set_time_step(w.stable_time_step(0.1));
    for (int i = 0; i < 2; ++i)
        w.prescribe(i, kAllDegreesOfFreedom3, Vec3::Zero(), Vec3::Zero());
    if (break_bond) w.break_bond(0);
    Grains3& g = w.grains();
    g.position[1].x() -= 0.3 * kRadius;
    g.orientation[1] =
        Eigen::Quaterniond(Eigen::AngleAxisd(turn, Vec3::UnitX())) * g.orientation[1];
    w.step();
    *bonded_pairs = 0;
    for (const FeatureContacts3::Key& k : w.contacts().key)
        *bonded_pairs += k.kind == FeaturePair::bonded_face;
    EXPECT_EQ(w.candidates().size(), 1);
    return w.candidates().wrench[0].force;
}

TEST(World3, BondedFaceContactIsKnDeltaWhateverTheTurnAndAsTheFeatureSearch) {
    const double expected = kNormalStiffness * 0.3 * kRadius;
    for (const bool reversed : {false, true})
        for (const double turn : {0.0, 0.3, 0.785}) {
            int bonded = 0;
            const Vec3 f = bonded_cubes_contact_force(turn, true, false, &bonded, reversed);
            EXPECT_EQ(bonded, 4) << "turn " << turn << ", reversed " << reversed;
            EXPECT_NEAR(f.x(), -expected, 1e-9 * expected) << "turn " << turn;
            EXPECT_NEAR(f.tail<2>().norm(), 0.0, 1e-9 * expected) << "turn " << turn;
        }
    for (const bool option_off : {true, false}) {
        int bonded = 0;
        const Vec3 f = bonded_cubes_contact_force(0.0, !option_off, !option_off, &bonded);
        EXPECT_EQ(bonded, 0) << (option_off ? "option off" : "bond broken");
        EXPECT_NEAR(f.x(), -expected, 1e-9 * expected);
        EXPECT_NEAR(f.tail<2>().norm(), 0.0, 1e-9 * expected);
    }
}

// The feature lists of a bonded pair are built only when its bond breaks (World3), here after
// the broad phase's build, with the grains' travels grown: two bonded cubes pressed 2e-6 m
// together (both held), grain 1 turned about y by 7e-3 rad (one side of the face 1.2e-6 m
// apart), the bond broken, then turned back (that side touches again), all within one build
// (travel below skin/2). At every step after the break the
// pair's feature pairs (keys and points, bits) are those of the full search of the two cores.
TEST(World3, BondBrokenAfterTheBuildListsItsPairForTheFullSearchsPairs) {
    specimen::Specimen3 spec =
        specimen::build_specimen3(specimen::cubic_grid(2, 1, 1, kSide, Vec3::Zero()), kRadius);
    World3 w = make_world(spec, 0.0, rock(0.5, /*threshold=*/1.0));
    w.prescribe(0, kAllDegreesOfFreedom3, Vec3::Zero(), Vec3::Zero());
    w.grains().position[1].x() -= 2e-6;
    const double skin = w.config().verlet_skin;
    const double travel_per_step = 0.011 * skin; // of the farthest core vertex: 0.44 skin in all
    const double corner = (0.5 * kSide - kRadius) * std::sqrt(3.0);
    const double omega = travel_per_step / corner / w.config().time_step;
    const auto range_size = [&] {
        const CandidateRange& r = w.candidates().range.at(0);
        return (r.query_end - r.query_begin) + (r.edge_end - r.edge_begin);
    };
    w.prescribe(1, kAllDegreesOfFreedom3, Vec3::Zero(), Vec3(0, omega, 0));
    w.step();
    ASSERT_EQ(w.candidates().size(), 1);
    EXPECT_EQ(range_size(), 0) << "an intact bond's pair is not listed";
    for (int s = 0; s < 19; ++s)
        w.step();
    w.break_bond(0);
    EXPECT_GT(range_size(), 0) << "listed when its bond breaks";
    w.prescribe(1, kAllDegreesOfFreedom3, Vec3::Zero(), Vec3(0, -omega, 0));
    std::size_t fewest = 1000, most = 0;
    for (int s = 0; s < 20; ++s) {
        w.step();
        std::vector<FeatureContact> full;
        touching_features(w.grains().core(0), w.grains().core(1), full);
        std::sort(full.begin(), full.end(), detail::feature_order);
        const FeatureContacts3& listed = w.contacts();
        ASSERT_EQ(static_cast<std::size_t>(listed.size()), full.size()) << "step " << s;
        for (std::size_t k = 0; k < full.size(); ++k) {
            EXPECT_EQ(listed.key[k].kind, full[k].kind);
            EXPECT_EQ(listed.key[k].feature_a, full[k].feature_a);
            EXPECT_EQ(listed.key[k].feature_b, full[k].feature_b);
            EXPECT_EQ(std::memcmp(listed.point[k].data(), full[k].point.data(), sizeof(Vec3)), 0);
        }
        fewest = std::min(fewest, full.size());
        most = std::max(most, full.size());
    }
    EXPECT_EQ(w.broad_phase_rebuilds(), 1) << "the test stays within one build";
    EXPECT_LT(fewest, most) << "the turn back brings vertices into touch";
    EXPECT_GT(w.grains().travel[1], 0.7 * skin * 0.5) << "the grains travelled";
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
                 angular_momentum(g.orientation[i], g.angular_velocity[i], g.inertia[i]);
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
    // grains are numbered along the Z-order curve: a grain's layer from its starting height
    const std::vector<Vec3> start = w.grains().position;
    const auto layer = [&](int i) { return static_cast<int>(std::floor(start[i].z() / kSide)); };
    for (int i = 0; i < w.grains().size(); ++i) {
        if (layer(i) == 0) w.prescribe(i, kAllDegreesOfFreedom3, Vec3::Zero(), Vec3::Zero());
        if (layer(i) == layers - 1)
            w.prescribe(i, kAllDegreesOfFreedom3, Vec3(0, 0, pull_velocity), Vec3::Zero());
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
        const int layer = static_cast<int>(std::floor(w.grains().position[i].z() / kSide));
        if (layer == 0) w.prescribe(i, kAllDegreesOfFreedom3, Vec3::Zero(), Vec3::Zero());
        if (layer == 3) w.prescribe(i, kAllDegreesOfFreedom3, Vec3(0, 0, 0.05), Vec3::Zero());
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
        add_squeezing_platens(w, 6e-3);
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

// --- checkpoints ---------------------------------------------------------------------------

/// A state store in memory; like the HDF5 one it throws on a missing name or a length mismatch.
struct MemoryState : StateSink, StateSource {
    std::map<std::string, std::vector<double>> reals;
    std::map<std::string, std::vector<std::int64_t>> ints;
    void put(const std::string& name, const std::vector<double>& v) override { reals[name] = v; }
    void put(const std::string& name, const std::vector<std::int64_t>& v) override {
        ints[name] = v;
    }
    template <class Map> static auto get(const Map& map, const std::string& name, long expected) {
        const auto it = map.find(name);
        if (it == map.end()) throw RunError("no " + name);
        if (expected >= 0 && static_cast<long>(it->second.size()) != expected)
            throw RunError(name + ": length mismatch");
        return it->second;
    }
    std::vector<double> doubles(const std::string& name, long expected) override {
        return get(reals, name, expected);
    }
    std::vector<std::int64_t> integers(const std::string& name, long expected) override {
        return get(ints, name, expected);
    }
};

/// Same size and the same bytes (for element types without padding).
template <class T>
::testing::AssertionResult same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    if (a.size() != b.size())
        return ::testing::AssertionFailure() << a.size() << " vs " << b.size() << " elements";
    if (!a.empty() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) != 0)
        return ::testing::AssertionFailure() << "different bits";
    return ::testing::AssertionSuccess();
}

std::vector<Vec3> platen_field(const World3& w, Vec3 Platen3::*field) {
    std::vector<Vec3> out;
    for (const Platen3& p : w.platens())
        out.push_back(p.*field);
    return out;
}

/// Every piece of state of the two worlds, bitwise.
void expect_same_state(const World3& a, const World3& b, const std::string& when) {
    SCOPED_TRACE(when);
    EXPECT_EQ(a.step_count(), b.step_count());
    EXPECT_TRUE(
        same_bits(std::vector<double>{a.time(), a.config().time_step, a.config().verlet_skin},
                  std::vector<double>{b.time(), b.config().time_step, b.config().verlet_skin}));
    EXPECT_EQ(a.broad_phase_rebuilds(), b.broad_phase_rebuilds());
    EXPECT_EQ(a.bonds_intact(), b.bonds_intact());
    const Grains3 &ga = a.grains(), &gb = b.grains();
    EXPECT_TRUE(same_bits(ga.position, gb.position)) << "position";
    EXPECT_TRUE(same_bits(ga.velocity, gb.velocity)) << "velocity";
    EXPECT_TRUE(same_bits(ga.orientation, gb.orientation)) << "orientation";
    EXPECT_TRUE(same_bits(ga.angular_velocity, gb.angular_velocity)) << "angular velocity";
    EXPECT_TRUE(same_bits(ga.force, gb.force)) << "force";
    EXPECT_TRUE(same_bits(ga.torque, gb.torque)) << "torque";
    EXPECT_TRUE(same_bits(ga.radius, gb.radius)) << "radius";
    EXPECT_TRUE(same_bits(ga.bound_radius, gb.bound_radius)) << "bound radius";
    EXPECT_TRUE(same_bits(ga.rotation, gb.rotation)) << "rotation";
    EXPECT_TRUE(same_bits(ga.travel, gb.travel)) << "travel";
    EXPECT_TRUE(same_bits(ga.world_vertex, gb.world_vertex)) << "world vertices";
    EXPECT_TRUE(same_bits(ga.world_face_normal, gb.world_face_normal)) << "face normals";
    EXPECT_TRUE(same_bits(ga.dof_mask, gb.dof_mask)) << "dof mask";
    EXPECT_TRUE(same_bits(ga.prescribed_velocity, gb.prescribed_velocity));
    EXPECT_TRUE(same_bits(ga.prescribed_angular_velocity, gb.prescribed_angular_velocity));
    const Bonds3 &ba = a.bonds(), &bb = b.bonds();
    EXPECT_TRUE(same_bits(ba.broken, bb.broken)) << "bonds broken";
    EXPECT_TRUE(same_bits(ba.tensile, bb.tensile)) << "bond modes";
    EXPECT_TRUE(same_bits(ba.criterion, bb.criterion)) << "bond criteria";
    EXPECT_TRUE(same_bits(ba.point, bb.point)) << "bond points";
    EXPECT_TRUE(same_bits(ba.force, bb.force)) << "bond forces";
    EXPECT_TRUE(same_bits(ba.wrench, bb.wrench)) << "bond wrenches";
    EXPECT_EQ(ba.contact.candidate, bb.contact.candidate) << "the bonds' candidates";
    EXPECT_TRUE(same_bits(ba.contact.touching, bb.contact.touching)) << "bonds' touching points";
    for (int k = 0; k < ba.size(); ++k) // a point's spring is history only where it touched
        for (int q = 0; q < 4; ++q) {
            if (!((ba.contact.touching[k] >> q) & 1)) continue;
            EXPECT_EQ(std::memcmp(ba.contact.spring[k][q].data(), bb.contact.spring[k][q].data(),
                                  sizeof(Vec3)),
                      0)
                << "bond " << k << " point " << q << "'s spring";
        }
    const ContactCandidates3 &ca = a.candidates(), &cb = b.candidates();
    EXPECT_EQ(ca.grain_a, cb.grain_a);
    EXPECT_EQ(ca.grain_b, cb.grain_b);
    EXPECT_EQ(ca.pair_params, cb.pair_params);
    EXPECT_TRUE(same_bits(ca.range, cb.range)) << "candidate ranges";
    ASSERT_EQ(ca.features.queries.size(), cb.features.queries.size());
    for (std::size_t k = 0; k < ca.features.queries.size(); ++k) {
        const FeatureCandidates3::Query &qa = ca.features.queries[k], &qb = cb.features.queries[k];
        EXPECT_TRUE(qa.vertex == qb.vertex && qa.of_a == qb.of_a && qa.begin == qb.begin &&
                    qa.faces == qb.faces && qa.edges == qb.edges && qa.vertices == qb.vertices)
            << "query " << k;
    }
    EXPECT_EQ(ca.features.ids, cb.features.ids);
    EXPECT_EQ(ca.features.edge_pairs, cb.features.edge_pairs);
    EXPECT_TRUE(same_bits(ca.features.query_distance, cb.features.query_distance));
    EXPECT_TRUE(same_bits(ca.features.edge_pair_distance, cb.features.edge_pair_distance));
    EXPECT_TRUE(same_bits(ca.wrench, cb.wrench)) << "candidate wrenches";
    const FeatureContacts3 contacts_a = a.contacts(), contacts_b = b.contacts();
    for (const auto& [ka, kb] : {std::pair{&contacts_a, &contacts_b},
                                 std::pair{&a.platen_contacts(), &b.platen_contacts()}}) {
        EXPECT_TRUE(ka->key == kb->key) << "contact keys";
        EXPECT_TRUE(same_bits(ka->spring, kb->spring)) << "springs";
        EXPECT_TRUE(same_bits(ka->point, kb->point)) << "contact points";
        EXPECT_TRUE(same_bits(ka->force, kb->force)) << "contact forces";
    }
    EXPECT_TRUE(same_bits(platen_field(a, &Platen3::point), platen_field(b, &Platen3::point)));
    EXPECT_TRUE(
        same_bits(platen_field(a, &Platen3::velocity), platen_field(b, &Platen3::velocity)));
    EXPECT_TRUE(
        same_bits(platen_field(a, &Platen3::reaction), platen_field(b, &Platen3::reaction)));
    ASSERT_EQ(a.cracks().size(), b.cracks().size());
    for (std::size_t k = 0; k < a.cracks().size(); ++k) {
        const Crack3 &x = a.cracks()[k], &y = b.cracks()[k];
        EXPECT_TRUE(x.step == y.step && x.mode == y.mode && x.grain_a == y.grain_a &&
                    x.grain_b == y.grain_b && x.bond == y.bond)
            << "crack " << k;
        EXPECT_TRUE(
            same_bits(std::vector<double>{x.time, x.area}, std::vector<double>{y.time, y.area}));
        EXPECT_TRUE(same_bits(std::vector<Vec3>{x.position, x.normal},
                              std::vector<Vec3>{y.position, y.normal}));
        EXPECT_TRUE(same_bits(x.polygon, y.polygon)) << "crack polygon " << k;
    }
}

/// A bonded Voronoi box (about 40 grains) between a fixed platen and one moving down fast
/// enough to break bonds within a few hundred steps.
const specimen::Specimen3& restart_specimen() {
    static const specimen::Specimen3 spec = [] {
        specimen::VoronoiSettings settings;
        settings.grain_size = 1e-3;
        settings.seed = 11;
        return specimen::build_specimen3(
            specimen::voronoi_tessellation3d(specimen::box_domain(3e-3, 3e-3, 4e-3), settings),
            2e-5);
    }();
    return spec;
}

World3 restart_world() {
    World3 w = make_world(restart_specimen(), 0.3, rock(0.5, 0.002));
    add_squeezing_platens(w, 4e-3);
    return w;
}

/// restart_world() after `steps` steps.
World3 restart_world_after(int steps) {
    World3 w = restart_world();
    for (int s = 0; s < steps; ++s)
        w.step();
    return w;
}

std::string temp_checkpoint(const std::string& name) {
    return (std::filesystem::temp_directory_path() /
            ("thermodem_world3_" + name + "_" + std::to_string(::getpid()) + ".h5"))
        .string();
}

constexpr std::uint64_t kDigest = 0x5eed;

// Saved at step N (cracks, contacts with springs and platen contacts there), restored into
// freshly built worlds (from memory and from an HDF5 checkpoint) and stepped M more steps
// together with the original, through broad-phase rebuilds: every array the same bits. The
// original's platen velocity, one grain's prescribed motion and the time step are changed
// before the save, so the restored worlds must take them from the state.
TEST(World3Checkpoint, RestoredWorldStepsOnBitwiseAsTheOriginal) {
    omp_set_num_threads(1);
    World3 original = restart_world();
    constexpr long kSave = 300, kMore = 500;
    for (long s = 0; s < kSave; ++s) {
        if (s == kSave / 2) {
            original.set_platen_velocity(0, Vec3(0.0, 0.1, -2.5));
            original.prescribe(3, kRotationBit, Vec3::Zero(), Vec3(0.0, 0.0, 5.0));
            original.set_time_step(0.9 * original.config().time_step);
        }
        original.step();
    }
    ASSERT_GT(original.cracks().size(), 0u) << "bonds broke before the save";
    ASSERT_GT(original.contacts().size(), 0) << "grain contacts at the save";
    ASSERT_GT(original.platen_contacts().size(), 0) << "platen contacts at the save";
    bool spring = false;
    for (const Vec3& x : original.contacts().spring)
        spring = spring || x.norm() > 0.0;
    ASSERT_TRUE(spring) << "a contact with a tangential spring at the save";

    MemoryState memory;
    original.save(memory);
    const std::string path = temp_checkpoint("restart");
    io::RunLoopState loop;
    loop.scenario_digest = kDigest;
    loop.counters["dem_steps"] = kSave;
    io::write_checkpoint(path, original, loop);

    World3 from_memory = restart_world();
    from_memory.restore(memory);
    World3 from_file = restart_world();
    const io::RunLoopState read = io::read_checkpoint(path, from_file, kDigest);
    std::filesystem::remove(path);
    EXPECT_EQ(read.counter("dem_steps"), kSave);
    expect_same_state(original, from_memory, "restored from memory");
    expect_same_state(original, from_file, "restored from the file");

    const int rebuilds = original.broad_phase_rebuilds();
    const std::size_t cracks = original.cracks().size();
    for (long s = 0; s < kMore; ++s) {
        original.step();
        from_memory.step();
        from_file.step();
    }
    omp_set_num_threads(omp_get_num_procs());
    std::printf("%d grains, %d bonds; at the save: %zu cracks, %d contacts, %d platen contacts, %d "
                "rebuilds; %ld steps on: %zu cracks, %d rebuilds\n",
                original.grains().size(), original.bonds().size(), cracks,
                from_file.contacts().size(), from_file.platen_contacts().size(), rebuilds, kMore,
                original.cracks().size(), original.broad_phase_rebuilds());
    EXPECT_GT(original.broad_phase_rebuilds(), rebuilds) << "rebuilt after the restore";
    EXPECT_GT(original.cracks().size(), cracks) << "bonds broke after the restore";
    expect_same_state(original, from_memory, "memory, M steps on");
    expect_same_state(original, from_file, "file, M steps on");
}

// The state of one specimen restored into a world of another (other grain counts; the same
// lattice of another grain size: other masses) throws, and leaves that world as it was.
TEST(World3Checkpoint, RestoreIntoAnotherSpecimenThrows) {
    World3 saved = restart_world_after(20);
    MemoryState state;
    saved.save(state);
    const auto cube = [](double side) {
        World3 w =
            make_world(specimen::build_specimen3(specimen::cubic_grid(2, 2, 2, side), kRadius));
        w.step();
        return w;
    };
    World3 other = cube(kSide);
    EXPECT_THROW(other.restore(state), InputError);
    expect_same_state(other, cube(kSide), "after the refused restore");

    MemoryState cube_state;
    cube(kSide).save(cube_state);
    World3 larger = cube(1.1 * kSide);
    EXPECT_THROW(larger.restore(cube_state), InputError);
    expect_same_state(larger, cube(1.1 * kSide), "after the refused restore");

    const std::string path = temp_checkpoint("other");
    io::RunLoopState loop;
    loop.scenario_digest = kDigest;
    io::write_checkpoint(path, saved, loop);
    try {
        io::read_checkpoint(path, other, kDigest);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
}

// A state whose contact lists a step could not have made (a point of a bond's face beyond its
// four, a searched contact out of key order, one at a bond's point, one of grains that are no
// candidate pair) throws an InputError naming what is wrong, and leaves the world as it was.
TEST(World3Checkpoint, RestoreOfInconsistentContactsThrows) {
    World3 saved = restart_world_after(300);
    MemoryState good;
    saved.save(good);
    ASSERT_GE(good.ints.at("contacts3/key").size(), 10u) << "two searched contacts to damage";
    const auto expect_refused = [&](const std::string& why, auto&& damage) {
        SCOPED_TRACE(why);
        MemoryState bad = good;
        damage(bad);
        World3 w = restart_world();
        w.step();
        try {
            w.restore(bad);
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
        }
        World3 untouched = restart_world();
        untouched.step();
        expect_same_state(w, untouched, "after the refused restore");
    };
    expect_refused("touching points 16",
                   [](MemoryState& m) { m.ints.at("bonded_contacts3/touching")[0] = 16; });
    expect_refused("not sorted by key", [](MemoryState& m) {
        std::vector<std::int64_t>& key = m.ints.at("contacts3/key");
        std::swap_ranges(key.begin(), key.begin() + 5, key.begin() + 5);
    });
    expect_refused("at a bond's point", [](MemoryState& m) { // the last key, kept the largest
        std::vector<std::int64_t>& key = m.ints.at("contacts3/key");
        key[key.size() - 3] = static_cast<std::int64_t>(FeaturePair::bonded_face);
    });
    expect_refused("not a candidate pair", [&](MemoryState& m) { // one contact only, kept
        const ContactCandidates3& c = saved.candidates();
        std::int64_t a = 0, b = 1; // the first grain pair that is no candidate
        for (int k = 0; k < c.size() && c.grain_a[k] == a && c.grain_b[k] == b; ++k)
            b == saved.grains().size() - 1 ? (++a, b = a + 1) : ++b;
        m.ints.at("contacts3/key") = {a, b, 0, 0, 0};
        for (const char* name : {"contacts3/spring", "contacts3/point", "contacts3/force"})
            m.reals.at(name).resize(3);
    });
}

// A 2D checkpoint read into a 3D world, and a 3D one into a 2D world (resume, check, inherit):
// an InputError that names the file and the dimension.
TEST(World3Checkpoint, CheckpointOfTheOtherDimensionIsRefused) {
    const auto expect_refused = [](const std::string& path, auto&& read) {
        try {
            read();
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(path), std::string::npos) << m;
            EXPECT_NE(m.find("dimension"), std::string::npos) << m;
        }
    };
    io::RunLoopState loop;
    loop.scenario_digest = kDigest;
    dem::World flat = thermodem::testing::make_world(
        {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1, 0}, {2, 0}, {2, 1}, {1, 1}},
        {{0, 1, 2, 3}, {4, 5, 6, 7}}, 0.01);
    flat.step();
    const std::string path2 = temp_checkpoint("flat");
    io::write_checkpoint(path2, flat, loop);
    World3 solid = restart_world();
    solid.step();
    expect_refused(path2, [&] { io::read_checkpoint(path2, solid, kDigest); });
    expect_refused(path2, [&] { io::check_checkpoint(path2, kDigest, 3); });
    EXPECT_NO_THROW(io::check_checkpoint(path2, kDigest));
    EXPECT_NO_THROW(io::read_checkpoint(path2, flat, kDigest));

    const std::string path3 = temp_checkpoint("solid");
    io::write_checkpoint(path3, solid, loop);
    expect_refused(path3, [&] { io::read_checkpoint(path3, flat, kDigest); });
    expect_refused(path3, [&] { io::check_checkpoint(path3, kDigest); });
    expect_refused(path3, [&] { io::inherit_specimen(path3, flat); });
    EXPECT_NO_THROW(io::check_checkpoint(path3, kDigest, 3));
    std::filesystem::remove(path2);
    std::filesystem::remove(path3);
}

} // namespace
