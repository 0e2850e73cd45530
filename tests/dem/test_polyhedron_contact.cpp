// Contacts between sphero-polyhedra (dem/polyhedron_contact.hpp): the feature pairs against
// analytic vertex–face and edge–edge configurations, a flat face contact whose stiffness does
// not depend on how many feature pairs sample it, and an undamped collision of two grains that
// keeps energy and momentum.
#include "common/random.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/polyhedron_contact.hpp"
#include "dem/rigid_motion.hpp"
#include "geometry/distance3.hpp"
#include "geometry/sphero_polyhedron.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <limits>
#include <numbers>

using namespace thermodem;
using namespace thermodem::dem;
using geometry::ConvexPolyhedron;

namespace {

constexpr double pi = std::numbers::pi;

/// A core with its own arrays, placed in the world by a rotation and a translation.
struct OwnedCore {
    std::vector<Vec3> local, world, normal_local, normal;
    std::vector<int> face_begin{0}, face_vertex;
    std::vector<std::array<int, 2>> edge, edge_face;
    std::vector<std::array<int, 3>> neighbours;
    double radius = 0.0;

    OwnedCore(const ConvexPolyhedron& p, double r, const Vec3& centre) : radius(r) {
        for (const Vec3& v : p.vertices)
            local.push_back(v - centre);
        for (std::size_t f = 0; f < p.faces.size(); ++f) {
            face_vertex.insert(face_vertex.end(), p.faces[f].begin(), p.faces[f].end());
            face_begin.push_back(static_cast<int>(face_vertex.size()));
            normal_local.push_back(geometry::face_normal(p, f));
        }
        for (const auto& e : geometry::polyhedron_edges(p)) {
            edge.push_back({e.a, e.b});
            edge_face.push_back({e.left, e.right});
        }
        neighbours = vertex_neighbours(static_cast<int>(local.size()), edge);
        place(Eigen::Quaterniond::Identity(), Vec3::Zero());
    }
    void place(const Eigen::Quaterniond& q, const Vec3& x) {
        world.clear();
        normal.clear();
        for (const Vec3& v : local)
            world.push_back(x + q * v);
        for (const Vec3& n : normal_local)
            normal.push_back(q * n);
    }
    CoreView3 view() const {
        return {world.data(),
                static_cast<int>(world.size()),
                face_begin.data(),
                face_vertex.data(),
                normal.data(),
                static_cast<int>(normal.size()),
                edge.data(),
                static_cast<int>(edge.size()),
                radius,
                edge_face.data(),
                neighbours.data()};
    }
};

ConvexPolyhedron box(const Vec3& lo, const Vec3& hi) {
    const std::vector<geometry::HalfSpace> planes = {
        {Vec3::UnitX(), hi.x()},   {-Vec3::UnitX(), -lo.x()}, {Vec3::UnitY(), hi.y()},
        {-Vec3::UnitY(), -lo.y()}, {Vec3::UnitZ(), hi.z()},   {-Vec3::UnitZ(), -lo.z()}};
    const Vec3 m = Vec3::Constant(0.1 * (hi - lo).maxCoeff());
    return geometry::intersect_half_spaces(planes, lo - m, hi + m, "box");
}

std::vector<FeatureContact> contacts(const OwnedCore& a, const OwnedCore& b) {
    std::vector<FeatureContact> out;
    touching_features(a.view(), b.view(), out);
    return out;
}

/// The distance along the unit `dir` from a's centre at which b (turned by qb) just touches a,
/// bisected between 0 and `farthest` (where they must be apart); b is left there.
double first_touch(const OwnedCore& a, OwnedCore& b, const Eigen::Quaterniond& qb, const Vec3& dir,
                   double farthest) {
    double lo = 0.0, hi = farthest;
    for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        b.place(qb, mid * dir);
        (contacts(a, b).empty() ? hi : lo) = mid;
    }
    return lo;
}

/// Σ w_k K δ_k n_k: the normal force of the grain pair for a contact stiffness K.
Vec3 weighted_normal_force(const std::vector<FeatureContact>& c, double K) {
    std::vector<double> w;
    feature_weights(c, w);
    Vec3 f = Vec3::Zero();
    for (std::size_t k = 0; k < c.size(); ++k)
        f += w[k] * K * c[k].overlap * c[k].normal;
    return f;
}

int count_kind(const std::vector<FeatureContact>& c, FeaturePair kind) {
    return static_cast<int>(
        std::count_if(c.begin(), c.end(), [&](const FeatureContact& f) { return f.kind == kind; }));
}

Eigen::Quaterniond about(const Vec3& axis, double angle) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

} // namespace

TEST(PolyhedronContact, CornerOnAFace) {
    // A unit cube with its (1,1,1) corner turned straight down, above a slab's top face z = 0.
    const double r = 0.1, h = 0.15;
    OwnedCore cube(box(Vec3::Zero(), Vec3::Ones()), r, Vec3::Constant(0.5));
    OwnedCore slab(box(Vec3(-3, -3, -1), Vec3(3, 3, 0)), r, Vec3::Zero());
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Vec3::Ones(), -Vec3::UnitZ());
    const double half_diagonal = 0.5 * std::sqrt(3.0);
    const Vec3 centre(0.2, -0.3, h + half_diagonal);
    cube.place(q, centre);
    const auto c = contacts(cube, slab);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].kind, FeaturePair::vertex_face);
    EXPECT_NEAR(c[0].overlap, 2.0 * r - h, 1e-14);
    EXPECT_NEAR((c[0].normal - Vec3::UnitZ()).norm(), 0.0, 1e-14);
    EXPECT_NEAR((c[0].point - Vec3(0.2, -0.3, 0.5 * h)).norm(), 0.0, 1e-14);
    // the slab against the cube: the same contact seen from the other side
    const auto back = contacts(slab, cube);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].kind, FeaturePair::face_vertex);
    EXPECT_NEAR((back[0].normal + Vec3::UnitZ()).norm(), 0.0, 1e-14);
    // lifted beyond r_a + r_b: nothing
    cube.place(q, centre + Vec3(0, 0, 0.06));
    EXPECT_TRUE(contacts(cube, slab).empty());
}

TEST(PolyhedronContact, CrossingEdges) {
    // Two unit cubes, one with an edge along x pointing down, the other with an edge along y
    // pointing up, the edges crossing at a gap g: one edge–edge pair along z.
    const double r = 0.05, g = 0.06;
    OwnedCore upper(box(Vec3::Zero(), Vec3::Ones()), r, Vec3::Constant(0.5));
    OwnedCore lower(box(Vec3::Zero(), Vec3::Ones()), r, Vec3::Constant(0.5));
    const double half_diagonal = 0.5 * std::sqrt(2.0);
    upper.place(about(Vec3::UnitX(), pi / 4), Vec3(0.1, 0.05, g + half_diagonal));
    lower.place(about(Vec3::UnitY(), pi / 4), Vec3(0.1, 0.05, -half_diagonal));
    const auto c = contacts(upper, lower);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].kind, FeaturePair::edge_edge);
    EXPECT_NEAR(c[0].overlap, 2.0 * r - g, 1e-13);
    EXPECT_NEAR((c[0].normal - Vec3::UnitZ()).norm(), 0.0, 1e-13);
    EXPECT_NEAR((c[0].point - Vec3(0.1, 0.05, 0.5 * g)).norm(), 0.0, 1e-13);
}

TEST(PolyhedronContact, FlatFaceStiffnessDoesNotDependOnTheFeatureCount) {
    // A unit cube pressed flat (overlap δ) on a face, turned about the face normal: on a larger
    // slab (4 vertex–face pairs) and on an equal cube (4 vertex–vertex pairs aligned, the 8
    // edge crossings of the octagon at 45°), the normal force is K δ each time; the plain sum
    // of the pairs' forces would be 4 K δ or 8 K δ.
    const double r = 0.02, delta = 0.004, K = 1e7;
    OwnedCore cube(box(Vec3::Zero(), Vec3::Ones()), r, Vec3::Constant(0.5));
    OwnedCore slab(box(Vec3(-3, -3, -1), Vec3(3, 3, 0)), r, Vec3::Zero());
    OwnedCore base(box(Vec3::Zero(), Vec3::Ones()), r, Vec3::Constant(0.5));
    base.place(Eigen::Quaterniond::Identity(), Vec3(0, 0, -0.5));
    const Vec3 centre(0, 0, 0.5 + 2 * r - delta);
    std::vector<int> counts;
    for (double angle : {0.0, 0.2, 0.5, pi / 4}) {
        cube.place(about(Vec3::UnitZ(), angle), centre);
        const auto on_slab = contacts(cube, slab);
        EXPECT_EQ(on_slab.size(), 4u);
        EXPECT_NEAR((weighted_normal_force(on_slab, K) - K * delta * Vec3::UnitZ()).norm(), 0.0,
                    1e-9 * K * delta)
            << "slab, angle " << angle;
        const auto on_cube = contacts(cube, base);
        EXPECT_NEAR((weighted_normal_force(on_cube, K) - K * delta * Vec3::UnitZ()).norm(), 0.0,
                    1e-9 * K * delta)
            << "cube, angle " << angle;
        counts.push_back(static_cast<int>(on_cube.size()));
    }
    EXPECT_EQ(counts.front(), 4);
    EXPECT_EQ(counts.back(), 8);
    cube.place(Eigen::Quaterniond::Identity(), centre);
    EXPECT_EQ(count_kind(contacts(cube, base), FeaturePair::vertex_vertex), 4);
    cube.place(about(Vec3::UnitZ(), pi / 4), centre);
    EXPECT_EQ(count_kind(contacts(cube, base), FeaturePair::edge_edge), 8);
    // a smaller cube (half size) turned on the unit cube: its 4 corners on the face
    cube.place(about(Vec3::UnitZ(), 0.3), centre);
    OwnedCore small(box(Vec3::Zero(), Vec3::Constant(0.5)), r, Vec3::Constant(0.25));
    small.place(about(Vec3::UnitZ(), 0.3), Vec3(0, 0, 0.25 + 2 * r - delta));
    const auto on_small = contacts(base, small);
    EXPECT_EQ(count_kind(on_small, FeaturePair::face_vertex), 4);
    EXPECT_NEAR((weighted_normal_force(on_small, K) + K * delta * Vec3::UnitZ()).norm(), 0.0,
                1e-9 * K * delta);
}

TEST(PolyhedronContact, TiltedFaceFeelsARestoringMoment) {
    // Tilted by 2 mrad about x on the slab: the pairs on the deeper side weigh more, and the
    // moment of the contact forces about the cube's centre turns it back (−x).
    const double r = 0.02, delta = 0.004, K = 1e7;
    OwnedCore cube(box(Vec3::Zero(), Vec3::Ones()), r, Vec3::Constant(0.5));
    OwnedCore slab(box(Vec3(-3, -3, -1), Vec3(3, 3, 0)), r, Vec3::Zero());
    const Vec3 centre(0, 0, 0.5 + 2 * r - delta);
    cube.place(about(Vec3::UnitX(), 0.002), centre);
    const auto c = contacts(cube, slab);
    ASSERT_EQ(c.size(), 4u);
    std::vector<double> w;
    feature_weights(c, w);
    Vec3 moment = Vec3::Zero();
    for (std::size_t k = 0; k < c.size(); ++k)
        moment += (c[k].point - centre).cross(w[k] * K * c[k].overlap * c[k].normal);
    EXPECT_LT(moment.x(), 0.0);
    EXPECT_NEAR(moment.y(), 0.0, 1e-9 * std::abs(moment.x()));
    EXPECT_NEAR(moment.z(), 0.0, 1e-9 * std::abs(moment.x()));
}

namespace {

/// A free grain: its core, mass properties (ρ = 2600 kg/m³) and state.
struct Body {
    OwnedCore core;
    double mass;
    Vec3 moments;
    Eigen::Quaterniond frame; ///< principal frame in the core's frame
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Vec3 x = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero();

    Body(const ConvexPolyhedron& p, double r)
        : core(p, r, geometry::sphero_polyhedron_mass(p, r).centroid) {
        const auto mp = geometry::sphero_polyhedron_mass(p, r);
        const auto principal = geometry::principal_inertia(mp.inertia);
        mass = 2600.0 * mp.volume;
        moments = 2600.0 * principal.moments;
        frame = Eigen::Quaterniond(principal.axes);
        // the core in the principal frame: body-frame vertices
        for (Vec3& v : core.local)
            v = frame.inverse() * v;
        for (Vec3& n : core.normal_local)
            n = frame.inverse() * n;
    }
    void place() { core.place(q, x); }
    double energy() const {
        return 0.5 * mass * v.squaredNorm() + rotational_energy(q, w, moments);
    }
};

struct CollisionErrors {
    double momentum, angular_momentum, energy; ///< relative changes over the collision
    int touching_steps;
    double struck_speed; ///< of the body that was at rest (m/s)
};

/// A 1 cm cube, spinning, thrown at a resting irregular polytope (frictionless, no damping),
/// with Δt = 1/steps_per_period of the contact's period √(m/K).
CollisionErrors collide(double steps_per_period) {
    const double r = 5e-4;
    std::vector<geometry::HalfSpace> planes;
    const Vec3 dirs[] = {Vec3(1, 0.2, 0.1),  Vec3(-1, 0.1, 0.3), Vec3(0.1, 1, -0.2),
                         Vec3(0.2, -1, 0.1), Vec3(0.3, 0.1, 1),  Vec3(-0.1, 0.2, -1),
                         Vec3(1, 1, 1),      Vec3(-1, -1, 1)};
    for (const Vec3& d : dirs)
        planes.push_back({d.normalized(), 0.005});
    const ConvexPolyhedron rock = geometry::intersect_half_spaces(planes, Vec3::Constant(-0.02),
                                                                  Vec3::Constant(0.02), "rock");
    Body a(box(Vec3::Zero(), Vec3::Constant(0.01)), r);
    Body b(rock, r);
    a.x = Vec3(-0.02, 0.002, 0.001);
    a.v = Vec3(0.5, 0.0, 0.0);
    a.w = Vec3(3.0, -2.0, 5.0);
    a.q = about(Vec3(0.3, 1.0, 0.2), 0.8);
    LinearSpringContact::Params law;
    law.normal_stiffness = 1e5;
    law.tangential_stiffness = 1e5;
    law.friction = 0.0;
    const double dt = std::sqrt(std::min(a.mass, b.mass) / law.normal_stiffness) / steps_per_period;
    const auto momentum = [&]() -> Vec3 { return a.mass * a.v + b.mass * b.v; };
    const auto angular = [&]() -> Vec3 {
        return a.x.cross(a.mass * a.v) + angular_momentum(a.q, a.w, a.moments) +
               b.x.cross(b.mass * b.v) + angular_momentum(b.q, b.w, b.moments);
    };
    const double E0 = a.energy() + b.energy();
    const Vec3 P0 = momentum(), L0 = angular();
    std::vector<FeatureContact> c;
    std::vector<double> wts;
    std::vector<Vec3> springs(64, Vec3::Zero());
    int touching_steps = 0;
    bool separated_after_touch = false;
    for (int step = 0; step < 200000 && !separated_after_touch; ++step) {
        a.place();
        b.place();
        c.clear();
        touching_features(a.core.view(), b.core.view(), c);
        feature_weights(c, wts);
        Vec3 fa = Vec3::Zero(), ta = Vec3::Zero(), tb = Vec3::Zero();
        for (std::size_t k = 0; k < c.size(); ++k) {
            const Vec3 va = a.v + a.w.cross(c[k].point - a.x);
            const Vec3 vb = b.v + b.w.cross(c[k].point - b.x);
            const ContactKinematics<3> kin{c[k].normal, c[k].overlap, va - vb, 0.0, dt};
            Vec3 spring = Vec3::Zero();
            const Vec3 f = wts[k] * LinearSpringContact::evaluate<3>(kin, law, spring).force;
            fa += f;
            ta += (c[k].point - a.x).cross(f);
            tb += (c[k].point - b.x).cross(-f);
        }
        if (!c.empty()) ++touching_steps;
        if (touching_steps > 0 && c.empty()) separated_after_touch = true;
        advance_translation<Space3>(a.x, a.v, fa, a.mass, Vec3::Zero(), 0, dt, 0.0);
        advance_translation<Space3>(b.x, b.v, -fa, b.mass, Vec3::Zero(), 0, dt, 0.0);
        advance_rotation(Space3{}, a.q, a.w, ta, a.moments, Vec3::Zero(), 0, dt, 0.0);
        advance_rotation(Space3{}, b.q, b.w, tb, b.moments, Vec3::Zero(), 0, dt, 0.0);
    }
    EXPECT_TRUE(separated_after_touch);
    return {(momentum() - P0).norm() / P0.norm(), (angular() - L0).norm() / L0.norm(),
            std::abs(a.energy() + b.energy() - E0) / E0, touching_steps, b.v.norm()};
}

} // namespace

TEST(PolyhedronContact, UndampedCollisionKeepsEnergyAndMomentum) {
    // Linear momentum to round-off, angular momentum about the origin to round-off (the two
    // forces are opposite and act at one point), energy to the time step's accuracy (measured:
    // 67 steps in contact, 2e-5 at Δt = T/50, 1.5e-7 at T/100; P 4e-17, L 6e-14).
    const CollisionErrors coarse = collide(50.0), fine = collide(100.0);
    EXPECT_GT(coarse.touching_steps, 30);
    EXPECT_GT(coarse.struck_speed, 0.05); // a real collision: the struck body moves
    EXPECT_LT(coarse.momentum, 1e-14);
    EXPECT_LT(coarse.angular_momentum, 1e-12);
    EXPECT_LT(coarse.energy, 1e-4);
    EXPECT_GT(coarse.energy / fine.energy, 3.0); // converges at least as Δt²
}

namespace {

/// A random unit vector (components drawn in order x, y, z).
Vec3 random_direction(SplitMix64& random) {
    Vec3 v;
    for (int d = 0; d < 3; ++d)
        v[d] = random.uniform() - 0.5;
    return v.normalized();
}

/// A random convex core: the intersection of 14 half-spaces tangent to the unit sphere
/// (scaled by `size`), about the origin.
ConvexPolyhedron random_core(SplitMix64& random, double size) {
    std::vector<geometry::HalfSpace> planes;
    for (int k = 0; k < 14; ++k) {
        const Vec3 n = random_direction(random);
        planes.push_back({n, size * (0.8 + 0.4 * random.uniform())});
    }
    for (int d = 0; d < 3; ++d) { // keep it bounded whatever the draw
        planes.push_back({Vec3::Unit(d), 1.3 * size});
        planes.push_back({-Vec3::Unit(d), 1.3 * size});
    }
    return geometry::intersect_half_spaces(planes, Vec3::Constant(-2 * size),
                                           Vec3::Constant(2 * size), "random core");
}

Eigen::Quaterniond random_turn(SplitMix64& random, double angle) {
    const Vec3 axis = random_direction(random);
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
}

/// Two random cores of about `size` with sweep radius r: a turned at random (qa) about the
/// origin, b turned by qb and placed along the random unit `dir` where it just touches a
/// (`touch`, first_touch).
struct RandomPair {
    OwnedCore a, b;
    Eigen::Quaterniond qa, qb;
    Vec3 dir;
    double touch;
};
/// ρ, the farthest core vertex from the mass centre (m): a turn by θ moves no point of the core
/// more than ρ θ.
double farthest(const OwnedCore& core) {
    double rho = 0.0;
    for (const Vec3& v : core.local)
        rho = std::max(rho, v.norm());
    return rho;
}

RandomPair random_touching_pair(SplitMix64& random, double size, double r) {
    const ConvexPolyhedron pa = random_core(random, size), pb = random_core(random, size);
    RandomPair p{OwnedCore(pa, r, Vec3::Zero()), OwnedCore(pb, r, Vec3::Zero()), {}, {}, {}, 0.0};
    p.qa = random_turn(random, 3.0 * random.uniform());
    p.a.place(p.qa, Vec3::Zero());
    p.dir = random_direction(random);
    p.qb = random_turn(random, 3.0 * random.uniform());
    p.touch = first_touch(p.a, p.b, p.qb, p.dir, 4 * size);
    return p;
}

} // namespace

// The feature-level Verlet list (candidate_features) against the full search: after moving
// both cores by translations and turns that move their points by up to 4 × step × skin
// between them (0.96 skin, the most the world allows, and 0.2 skin, where many of the listed
// near misses are skipped by their build distance), the candidates give exactly the pairs of
// the full search (same kinds, features, overlaps).
TEST(PolyhedronContact, CandidatesFindTheSamePairsAsTheFullSearch) {
    SplitMix64 random{11};
    const double size = 1e-3, r = 5e-5, skin = 2.5e-5;
    int touching_trials = 0, pairs = 0;
    std::size_t skipped = 0, listed_items = 0;
    for (int trial = 0; trial < 600; ++trial) {
        const double step = trial % 2 ? 0.24 : 0.05;
        // b placed along a random direction, about touching a
        auto [a, b, qa, qb, dir, lo] = random_touching_pair(random, size, r);
        const Vec3 xb = (lo - r * random.uniform()) * dir; // overlaps up to r
        b.place(qb, xb);
        FeatureCandidates3 c;
        candidate_features(a.view(), b.view(), skin, c);
        const CandidateRange range{0, static_cast<int>(c.queries.size()), 0,
                                   static_cast<int>(c.edge_pairs.size())};
        // Move both: each by a translation of step × skin and a turn that moves none of its
        // points more than that (ρ its farthest vertex): together up to 4 × step × skin, at
        // most 0.96 skin, inside what the world allows (each grain's travel below half the skin).
        const double turn_a = step * skin / farthest(a), turn_b = step * skin / farthest(b);
        a.place(random_turn(random, turn_a) * qa, step * skin * random_direction(random));
        b.place(random_turn(random, turn_b) * qb, xb + step * skin * random_direction(random));
        const std::vector<FeatureContact> full = contacts(a, b);
        std::vector<FeatureContact> listed;
        const double moved = 4 * step * skin; // bounds the two cores' displacements together
        for (double d : c.query_distance)
            skipped += d > 2 * r + moved;
        for (double d : c.edge_pair_distance)
            skipped += d > 2 * r + moved;
        touching_features(a.view(), b.view(), c, range, moved, listed);
        listed_items += c.queries.size() + c.edge_pairs.size();
        ASSERT_EQ(full.size(), listed.size()) << "trial " << trial;
        for (std::size_t k = 0; k < full.size(); ++k) {
            EXPECT_EQ(full[k].kind, listed[k].kind);
            EXPECT_EQ(full[k].feature_a, listed[k].feature_a);
            EXPECT_EQ(full[k].feature_b, listed[k].feature_b);
            EXPECT_EQ(full[k].overlap, listed[k].overlap);
        }
        touching_trials += !full.empty();
        pairs += static_cast<int>(full.size());
    }
    EXPECT_GT(touching_trials, 400) << "most trials must touch for the test to mean something";
    EXPECT_GT(pairs, 800);
    // The skip of near misses (build distance beyond 2r + moved) must have been exercised.
    EXPECT_GT(skipped, listed_items / 10) << skipped << " of " << listed_items;
}

// The bounds each search raises (FeatureCandidates3: a vertex's height over the face planes,
// two edges' box gap, plus the travels then): over eight moves, each moving the points of each
// core by up to 0.06 skin (together up to 0.96 skin), the candidates searched after every move give
// exactly the full search's pairs, and the raised bounds skip listed near misses that the build
// distances alone would have searched.
TEST(PolyhedronContact, RaisedBoundsFindTheSamePairsOverManyMoves) {
    SplitMix64 random{29};
    const double size = 1e-3, r = 5e-5, skin = 2.5e-5, step = 0.03 * skin;
    int pairs = 0, touching_moves = 0;
    std::size_t searched_by_build = 0, skipped_by_raise = 0;
    // searched queries that test a face, edge or vertex first
    std::size_t face_first = 0, edge_first = 0, vertex_first = 0;
    for (int trial = 0; trial < 400; ++trial) {
        // b about touching a: overlapping by up to skin/2 or apart by up to skin/2
        auto [a, b, qa, qb, dir, lo] = random_touching_pair(random, size, r);
        Vec3 xa = Vec3::Zero(), xb = (lo + skin * (random.uniform() - 0.5)) * dir;
        b.place(qb, xb);
        FeatureCandidates3 c;
        candidate_features(a.view(), b.view(), skin, c);
        const FeatureCandidates3 built = c;
        const CandidateRange range{0, static_cast<int>(c.queries.size()), 0,
                                   static_cast<int>(c.edge_pairs.size())};
        double moved = 0.0;
        for (int move = 0; move < 8; ++move) {
            // Each core: a translation of `step` and a turn that moves none of its points more.
            qa = random_turn(random, step / farthest(a)) * qa;
            qb = random_turn(random, step / farthest(b)) * qb;
            xa += step * random_direction(random);
            xb += step * random_direction(random);
            a.place(qa, xa);
            b.place(qb, xb);
            moved += 4 * step; // both cores, each its translation and its turn
            const double limit = listed_search_limit(2 * r, moved);
            for (std::size_t q = 0; q < c.queries.size(); ++q) {
                if (built.query_distance[q] <= limit) {
                    ++searched_by_build;
                    skipped_by_raise += c.query_distance[q] > limit;
                }
                const int closest = c.queries[q].closest;
                if (c.query_distance[q] <= limit && closest >= 0)
                    ++(closest % 4 == 0   ? face_first
                       : closest % 4 == 1 ? edge_first
                                          : vertex_first);
            }
            for (std::size_t e = 0; e < c.edge_pairs.size(); ++e)
                if (built.edge_pair_distance[e] <= limit) {
                    ++searched_by_build;
                    skipped_by_raise += c.edge_pair_distance[e] > limit;
                }
            const std::vector<FeatureContact> full = contacts(a, b);
            std::vector<FeatureContact> listed;
            touching_features(a.view(), b.view(), c, range, moved, listed);
            ASSERT_EQ(full.size(), listed.size()) << "trial " << trial << ", move " << move;
            for (std::size_t k = 0; k < full.size(); ++k) {
                EXPECT_EQ(full[k].kind, listed[k].kind);
                EXPECT_EQ(full[k].feature_a, listed[k].feature_a);
                EXPECT_EQ(full[k].feature_b, listed[k].feature_b);
                EXPECT_EQ(full[k].overlap, listed[k].overlap);
            }
            pairs += static_cast<int>(full.size());
            touching_moves += !full.empty();
        }
    }
    // Touching and apart moves both (seed 29: 1622 of 3200 touch, with 1997 pairs).
    EXPECT_GT(touching_moves, 1000);
    EXPECT_LT(touching_moves, 2200);
    EXPECT_GT(pairs, 1200);
    // Of the items the build distances would search, the raised bounds skip some (seed 29:
    // 571 of 7242, 7.9%; without the raise, none).
    EXPECT_GT(skipped_by_raise, searched_by_build / 20)
        << skipped_by_raise << " of " << searched_by_build;
    // The queries' last closest features (Query::closest) are tested first, faces and edges
    // both (seed 29: 767 and 332 of the queries searched), vertices too, and the pairs above
    // are still the full search's.
    EXPECT_GT(face_first, 400u);
    EXPECT_GT(edge_first, 150u);
    EXPECT_GT(vertex_first, 10u); // 21: most random hulls' vertices have over three edges
}

// Each query's build distance is its vertex's distance to the other core: the nearest face
// polygon, computed over all faces of the core (no culling), as geometry::point_convex_polygon
// measures it; each edge pair's is the edges' distance.
TEST(PolyhedronContact, CandidateDistancesAreTheBuildDistances) {
    SplitMix64 random{12};
    const double size = 1e-3, r = 5e-5, skin = 2.5e-5;
    int checked = 0;
    for (int trial = 0; trial < 100; ++trial) {
        auto [a, b, qa, qb, dir, lo] = random_touching_pair(random, size, r);
        b.place(qb, (lo - r * random.uniform()) * dir);
        FeatureCandidates3 c;
        candidate_features(a.view(), b.view(), skin, c);
        ASSERT_EQ(c.query_distance.size(), c.queries.size());
        ASSERT_EQ(c.edge_pair_distance.size(), c.edge_pairs.size());
        const CoreView3 va = a.view(), vb = b.view();
        for (std::size_t k = 0; k < c.queries.size(); ++k) {
            const FeatureCandidates3::Query& q = c.queries[k];
            const CoreView3& own = q.of_a ? va : vb;
            const CoreView3& other = q.of_a ? vb : va;
            double nearest = std::numeric_limits<double>::infinity();
            for (int f = 0; f < other.face_count; ++f) {
                const int* loop = other.face_vertex + other.face_begin[f];
                const auto d = geometry::point_convex_polygon(
                    own.vertex[q.vertex], other.face_begin[f + 1] - other.face_begin[f],
                    [&](std::size_t i) -> const Vec3& { return other.vertex[loop[i]]; },
                    other.face_normal[f]);
                nearest = std::min(nearest, d.distance);
            }
            EXPECT_NEAR(c.query_distance[k], nearest, 1e-12 * size) << "trial " << trial;
            ++checked;
        }
        for (std::size_t k = 0; k < c.edge_pairs.size(); ++k) {
            const auto [ea, eb] = c.edge_pairs[k];
            const auto s =
                geometry::segment_segment(va.vertex[va.edge[ea][0]], va.vertex[va.edge[ea][1]],
                                          vb.vertex[vb.edge[eb][0]], vb.vertex[vb.edge[eb][1]]);
            EXPECT_NEAR(c.edge_pair_distance[k], s.distance, 1e-12 * size);
        }
    }
    EXPECT_GT(checked, 100);
}

// has_candidate_features (the broad phase's test for the pairs it lists later) answers whether
// candidate_features lists anything: random pairs placed from r inside to skin + r beyond
// their first touch, on both sides of the reach 2r + skin.
TEST(PolyhedronContact, HasCandidateFeaturesIsWhetherAnyAreListed) {
    SplitMix64 random{13};
    const double size = 1e-3, r = 5e-5, skin = 2.5e-5;
    int with = 0, without = 0;
    for (int trial = 0; trial < 200; ++trial) {
        auto [a, b, qa, qb, dir, lo] = random_touching_pair(random, size, r);
        b.place(qb, (lo - r + (skin + 2 * r) * random.uniform()) * dir);
        FeatureCandidates3 c;
        candidate_features(a.view(), b.view(), skin, c);
        const bool listed = !c.queries.empty() || !c.edge_pairs.empty();
        EXPECT_EQ(has_candidate_features(a.view(), b.view(), skin), listed) << "trial " << trial;
        (listed ? with : without) += 1;
    }
    EXPECT_GT(with, 20);
    EXPECT_GT(without, 20);
}

// A square pyramid: each base vertex has three edges (its neighbours in edge order), the apex
// four (none kept: a vertex with more than three edges is never certified).
TEST(PolyhedronContact, VertexNeighboursAreKeptForThreeEdgesOnly) {
    const std::vector<std::array<int, 2>> edges = {{0, 1}, {1, 2}, {2, 3}, {0, 3},
                                                   {0, 4}, {1, 4}, {2, 4}, {3, 4}};
    const std::vector<std::array<int, 3>> n = vertex_neighbours(5, edges);
    ASSERT_EQ(n.size(), 5u);
    EXPECT_EQ(n[0], (std::array<int, 3>{1, 3, 4}));
    EXPECT_EQ(n[2], (std::array<int, 3>{1, 3, 4}));
    EXPECT_EQ(n[4], (std::array<int, 3>{-1, -1, -1}));
}

// A certificate accepted: a query that lists no feature at all, given as its last closest
// feature the face, edge or vertex that holds its vertex's closest point, finds that pair with
// the full search's bits (kind, features, overlap, point, normal). Unit cubes, r = 0.1; a's
// corner at the origin of its own frame sits over b's top face, over b's top edge at x = 1
// (outside both of its faces across it) and over b's corner (1, 1, 1).
TEST(PolyhedronContact, CertifiedClosestFeatureGivesTheFullSearchsPair) {
    const double r = 0.1;
    const OwnedCore b(box(Vec3::Zero(), Vec3::Ones()), r, Vec3::Zero());
    const auto index_of = [](const std::vector<Vec3>& points, const Vec3& x) {
        const auto at = std::find_if(points.begin(), points.end(),
                                     [&](const Vec3& y) { return (y - x).norm() < 1e-12; });
        return static_cast<int>(at - points.begin());
    };
    int top = 0;
    for (std::size_t f = 0; f < b.normal.size(); ++f)
        if (b.normal[f].z() > 0.5) top = static_cast<int>(f);
    int edge_x1_z1 = 0; // the top edge at x = 1
    for (std::size_t e = 0; e < b.edge.size(); ++e) {
        const Vec3 &u = b.world[b.edge[e][0]], &v = b.world[b.edge[e][1]];
        if (u.x() > 0.5 && v.x() > 0.5 && u.z() > 0.5 && v.z() > 0.5)
            edge_x1_z1 = static_cast<int>(e);
    }
    const int corner = index_of(b.world, Vec3::Ones());
    struct Case {
        Vec3 at;     // where a's corner goes
        int closest; // Query::closest
        std::array<int, 3> adjacent;
        FeaturePair kind;
    };
    const Case cases[] = {
        {Vec3(0.3, 0.4, 1.15), 4 * top, {-1, -1, -1}, FeaturePair::vertex_face},
        {Vec3(1.05, 0.5, 1.05),
         4 * edge_x1_z1 + 1,
         {b.edge_face[edge_x1_z1][0], b.edge_face[edge_x1_z1][1], -1},
         FeaturePair::vertex_edge},
        {Vec3(1.05, 1.05, 1.15), 4 * corner + 2, b.neighbours[corner], FeaturePair::vertex_vertex}};
    for (const Case& k : cases) {
        OwnedCore a(box(Vec3::Zero(), Vec3::Ones()), r, Vec3::Zero());
        a.place(Eigen::Quaterniond::Identity(), k.at);
        const int v = index_of(a.world, k.at);
        FeatureCandidates3 c;
        c.queries.push_back({v, true, 0, 0, 0, 0, k.closest, k.adjacent});
        c.query_distance.push_back(0.0);
        std::vector<FeatureContact> listed;
        touching_features(a.view(), b.view(), c, {0, 1, 0, 0}, 0.0, listed);
        ASSERT_EQ(listed.size(), 1u) << "the certificate held, with nothing listed";
        const std::vector<FeatureContact> full = contacts(a, b);
        const auto same = std::find_if(full.begin(), full.end(), [&](const FeatureContact& f) {
            return f.kind == k.kind && f.feature_a == v;
        });
        ASSERT_NE(same, full.end());
        EXPECT_EQ(listed[0].kind, k.kind);
        EXPECT_EQ(listed[0].feature_b, same->feature_b);
        EXPECT_EQ(listed[0].overlap, same->overlap);
        EXPECT_EQ(listed[0].point, same->point);
        EXPECT_EQ(listed[0].normal, same->normal);
        EXPECT_EQ(c.queries[0].closest, k.closest) << "kept";
    }
}
