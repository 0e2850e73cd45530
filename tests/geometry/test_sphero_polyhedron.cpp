// Sphero-polyhedra: half-space intersection and erosion, and the exact mass properties of
// core ⊕ ball against closed forms, quadrature, Monte Carlo and the limits r → 0, core → point.
#include "common/errors.hpp"
#include "geometry/distance3.hpp"
#include "geometry/sphero_polyhedron.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <numbers>
#include <random>

using namespace thermodem;
using namespace thermodem::geometry;

namespace {

constexpr double pi = std::numbers::pi;

ConvexPolyhedron box(double a, double b, double c) {
    std::vector<HalfSpace> planes = {{Vec3::UnitX(), a}, {-Vec3::UnitX(), 0.0},
                                     {Vec3::UnitY(), b}, {-Vec3::UnitY(), 0.0},
                                     {Vec3::UnitZ(), c}, {-Vec3::UnitZ(), 0.0}};
    const Vec3 m = Vec3::Constant(0.1 * std::max({a, b, c}));
    return intersect_half_spaces(planes, -m, Vec3(a, b, c) + m, "box");
}

/// A random convex polytope: `count` planes tangent to the unit sphere about `centre`.
ConvexPolyhedron random_polytope(int count, unsigned seed, const Vec3& centre = Vec3::Zero()) {
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<HalfSpace> planes;
    for (int k = 0; k < count; ++k) {
        const Vec3 n = Vec3(normal(gen), normal(gen), normal(gen)).normalized();
        planes.push_back({n, 1.0 + n.dot(centre)});
    }
    return intersect_half_spaces(planes, centre - Vec3::Constant(10.0),
                                 centre + Vec3::Constant(10.0), "random polytope");
}

ConvexPolyhedron transformed(ConvexPolyhedron p, const Mat3& R, const Vec3& shift) {
    for (Vec3& v : p.vertices)
        v = R * v + shift;
    return p;
}

Mat3 random_rotation(unsigned seed) {
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    return Eigen::Quaterniond(normal(gen), normal(gen), normal(gen), normal(gen))
        .normalized()
        .toRotationMatrix();
}

/// Distance from x to the solid core (0 inside).
double distance_to_core(const ConvexPolyhedron& core, const std::vector<HalfSpace>& planes,
                        const Vec3& x) {
    bool inside = true;
    for (const HalfSpace& h : planes)
        inside = inside && h.normal.dot(x) <= h.offset;
    if (inside) return 0.0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < core.faces.size(); ++f) {
        const auto& face = core.faces[f];
        const auto r = point_convex_polygon(
            x, face.size(), [&](std::size_t i) -> const Vec3& { return core.vertices[face[i]]; },
            planes[f].normal);
        best = std::min(best, r.distance);
    }
    return best;
}

/// Composite Simpson rule on [0, 1] with n (even) intervals.
template <class F> double simpson(F f, int n) {
    double sum = f(0.0) + f(1.0);
    for (int i = 1; i < n; ++i)
        sum += (i % 2 ? 4.0 : 2.0) * f(static_cast<double>(i) / n);
    return sum / (3.0 * n);
}

/// ∫ x² dV over the rounded box (core [−a/2, a/2] × [−b/2, b/2] × [−c/2, c/2] ⊕ ball(r)),
/// from its cross-sections: at |x| ≤ a/2 the rounded rectangle of b × c and r, of area
/// bc + 2r(b + c) + πr²; at |x| = a/2 + h the one of radius ρ = √(r² − h²) (h = r sin t).
double rounded_box_x2(double a, double b, double c, double r) {
    const double section0 = b * c + 2.0 * r * (b + c) + pi * r * r;
    const double inner = 2.0 * section0 * std::pow(0.5 * a, 3) / 3.0;
    const double cap = simpson(
        [&](double u) {
            const double t = 0.5 * pi * u, h = r * std::sin(t), rho = r * std::cos(t);
            const double x = 0.5 * a + h;
            return x * x * (b * c + 2.0 * rho * (b + c) + pi * rho * rho) * r * std::cos(t) * 0.5 *
                   pi;
        },
        4000);
    return inner + 2.0 * cap;
}

double steiner_rounded_box(double a, double b, double c, double r) {
    return a * b * c + 2.0 * r * (a * b + b * c + c * a) + pi * r * r * (a + b + c) +
           4.0 / 3.0 * pi * r * r * r;
}

void expect_matrix_near(const Mat3& a, const Mat3& b, double tol) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(a(i, j), b(i, j), tol) << "entry " << i << "," << j;
}

} // namespace

TEST(Polyhedron, BoxFromHalfSpacesHasItsFacesAndVolume) {
    const ConvexPolyhedron p = box(1.0, 2.0, 3.0);
    EXPECT_EQ(p.vertices.size(), 8u);
    ASSERT_EQ(p.faces.size(), 6u);
    EXPECT_EQ(polyhedron_edges(p).size(), 12u);
    EXPECT_NEAR(volume(p), 6.0, 1e-12);
    EXPECT_NEAR(surface_area(p), 22.0, 1e-12);
    // each face lies on the plane it came from, with that plane's outward normal
    const std::vector<Vec3> normals = {Vec3::UnitX(),  -Vec3::UnitX(), Vec3::UnitY(),
                                       -Vec3::UnitY(), Vec3::UnitZ(),  -Vec3::UnitZ()};
    for (std::size_t f = 0; f < p.faces.size(); ++f) {
        ASSERT_GE(p.face_plane[f], 0);
        EXPECT_NEAR((face_normal(p, f) - normals[p.face_plane[f]]).norm(), 0.0, 1e-12);
    }
}

TEST(Polyhedron, ChecksItsInput) {
    ConvexPolyhedron cube = box(1.0, 1.0, 1.0);
    EXPECT_NO_THROW(checked_convex_polyhedron(cube, "cube"));
    ConvexPolyhedron reversed = cube;
    for (auto& f : reversed.faces)
        std::reverse(f.begin(), f.end());
    EXPECT_NEAR(volume(checked_convex_polyhedron(reversed, "reversed")), 1.0, 1e-12);

    ConvexPolyhedron open = cube;
    open.faces.pop_back();
    EXPECT_THROW(checked_convex_polyhedron(open, "open"), InputError);
    ConvexPolyhedron warped = cube;
    warped.vertices[warped.faces[0][0]] += 0.1 * face_normal(cube, 0);
    EXPECT_THROW(checked_convex_polyhedron(warped, "warped"), InputError);
    // The tolerance, 1e-7 of the size: a corner 1e-5 off its face's plane is warped; 1e-8 off
    // is the rounding voro++ leaves in its vertices (5.9e-9 of the cell in a 10^5-cell
    // cylinder), accepted.
    for (const double off : {1e-5, 1e-8}) {
        ConvexPolyhedron lifted = cube;
        lifted.vertices[lifted.faces[0][0]] += off * face_normal(cube, 0);
        if (off > 1e-7)
            EXPECT_THROW(checked_convex_polyhedron(lifted, "lifted"), InputError);
        else
            EXPECT_NO_THROW(checked_convex_polyhedron(lifted, "lifted"));
    }
    ConvexPolyhedron few = cube;
    few.vertices.resize(3);
    EXPECT_THROW(checked_convex_polyhedron(few, "few"), InputError);
    ConvexPolyhedron dented = cube; // a vertex pushed inward: the neighbouring faces bend
    dented.vertices[0] = 0.5 * dented.vertices[0] + 0.5 * Vec3::Constant(0.5);
    EXPECT_THROW(checked_convex_polyhedron(dented, "dented"), InputError);
}

TEST(Polyhedron, ErosionMovesEveryFaceInwardByR) {
    const ConvexPolyhedron cell = random_polytope(14, 3);
    const double r = 0.05;
    const ConvexPolyhedron core = erode(cell, r, "cell");
    const auto planes = face_planes(cell);
    for (std::size_t f = 0; f < core.faces.size(); ++f) {
        const int k = core.face_plane[f];
        ASSERT_GE(k, 0);
        EXPECT_NEAR((face_normal(core, f) - planes[k].normal).norm(), 0.0, 1e-9);
        for (int v : core.faces[f])
            EXPECT_NEAR(planes[k].normal.dot(core.vertices[v]), planes[k].offset - r, 1e-12);
    }
    // every core vertex is at least r inside every cell face
    for (const Vec3& v : core.vertices)
        for (const HalfSpace& h : planes)
            EXPECT_LE(h.normal.dot(v), h.offset - r + 1e-12);
    // the cube: side 1 − 2r
    EXPECT_NEAR(volume(erode(box(1.0, 1.0, 1.0), 0.1, "cube")), 0.512, 1e-12);
    EXPECT_THROW(erode(box(1.0, 1.0, 1.0), 0.5, "cube"), InputError);
    EXPECT_THROW(erode(box(1.0, 1.0, 1.0), -0.1, "cube"), InputError);
}

TEST(Polyhedron, ErosionDropsFacesThatVanish) {
    // A cube with one corner cut off by a small triangle: eroding by more than the cut's
    // size removes the small face, leaving a smaller cube (the corner region still bounded
    // by the cube's planes).
    std::vector<HalfSpace> planes = {{Vec3::UnitX(), 1.0}, {-Vec3::UnitX(), 0.0},
                                     {Vec3::UnitY(), 1.0}, {-Vec3::UnitY(), 0.0},
                                     {Vec3::UnitZ(), 1.0}, {-Vec3::UnitZ(), 0.0}};
    const Vec3 n = Vec3::Ones().normalized();
    planes.push_back({n, n.dot(Vec3::Ones()) - 0.02});
    const ConvexPolyhedron cell =
        intersect_half_spaces(planes, Vec3::Constant(-0.1), Vec3::Constant(1.1), "cut cube");
    EXPECT_EQ(cell.faces.size(), 7u);
    const ConvexPolyhedron core = erode(cell, 0.1, "cut cube");
    EXPECT_EQ(core.faces.size(), 6u);
    EXPECT_NEAR(volume(core), 0.512, 1e-12);
}

TEST(SphericalPolygon, OctantInClosedForm) {
    const auto s = spherical_polygon_integrals({Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()});
    EXPECT_NEAR(s.solid_angle, 0.5 * pi, 1e-14);
    EXPECT_NEAR((s.first - Vec3::Constant(0.25 * pi)).norm(), 0.0, 1e-14);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(s.second(i, j), i == j ? pi / 6.0 : 1.0 / 3.0, 1e-14);
}

TEST(SphericalPolygon, RandomPolygonsAgainstQuadrature) {
    // The integrals over a spherical polygon as the radial projection of a flat fan of
    // triangles (x = a + s(b − a) + s t (c − b), u = x/|x|, dΩ = x·((b − a) × (c − b)) s/|x|³
    // ds dt), by Simpson's rule: independent of the arc sums.
    std::mt19937_64 gen(11);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int trial = 0; trial < 4; ++trial) {
        const Vec3 axis = Vec3(normal(gen), normal(gen), normal(gen)).normalized();
        const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
        const int k = 3 + trial;
        std::vector<Vec3> polygon; // on a circle about the axis: convex
        const double tilt = 0.4 + 0.5 * std::abs(std::tanh(normal(gen)));
        for (int i = 0; i < k; ++i) {
            const double phi = 2.0 * pi * (i + 0.3 * std::tanh(normal(gen))) / k;
            polygon.push_back(
                (axis + std::tan(tilt) * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized());
        }
        SphericalPolygonIntegrals q;
        for (int i = 1; i + 1 < k; ++i) {
            const Vec3 a = polygon[0], b = polygon[i], c = polygon[i + 1];
            const double jac = a.dot((b - a).cross(c - b));
            auto integrand = [&](double s, double t, int which, int row, int col) {
                const Vec3 x = a + s * (b - a) + s * t * (c - b);
                const double w = jac * s / std::pow(x.norm(), 3);
                const Vec3 u = x.normalized();
                return which == 0 ? w : which == 1 ? w * u(row) : w * u(row) * u(col);
            };
            auto integral = [&](int which, int row, int col) {
                return simpson(
                    [&](double s) {
                        return simpson([&](double t) { return integrand(s, t, which, row, col); },
                                       200);
                    },
                    200);
            };
            q.solid_angle += integral(0, 0, 0);
            for (int r = 0; r < 3; ++r) {
                q.first(r) += integral(1, r, 0);
                for (int c2 = 0; c2 < 3; ++c2)
                    q.second(r, c2) += integral(2, r, c2);
            }
        }
        const auto s = spherical_polygon_integrals(polygon);
        EXPECT_NEAR(s.solid_angle, q.solid_angle, 1e-9) << "trial " << trial;
        EXPECT_NEAR((s.first - q.first).norm(), 0.0, 1e-9) << "trial " << trial;
        expect_matrix_near(s.second, q.second, 1e-9);
    }
}

TEST(SpheroPolyhedronMass, RoundedBoxInClosedForm) {
    const double a = 0.3, b = 0.5, c = 0.8, r = 0.12;
    const double x2 = rounded_box_x2(a, b, c, r), y2 = rounded_box_x2(b, c, a, r),
                 z2 = rounded_box_x2(c, a, b, r);
    const Mat3 expected = Vec3(y2 + z2, z2 + x2, x2 + y2).asDiagonal();
    const MassProperties3 m = sphero_polyhedron_mass(box(a, b, c), r);
    const double V = steiner_rounded_box(a, b, c, r);
    EXPECT_NEAR(m.volume, V, 1e-14 * V);
    EXPECT_NEAR((m.centroid - 0.5 * Vec3(a, b, c)).norm(), 0.0, 1e-14);
    expect_matrix_near(m.inertia, expected, 1e-12 * expected.norm());

    // Rotated and moved 100 m away: the same body, I → R I Rᵀ. The vertex sectors are then
    // generic spherical triangles, so this checks their harmonic terms too.
    const Mat3 R = random_rotation(5);
    const Vec3 shift(100.0, -37.0, 12.0);
    const MassProperties3 moved = sphero_polyhedron_mass(transformed(box(a, b, c), R, shift), r);
    EXPECT_NEAR(moved.volume, V, 1e-12 * V);
    EXPECT_NEAR((moved.centroid - (R * 0.5 * Vec3(a, b, c) + shift)).norm(), 0.0, 1e-11);
    expect_matrix_near(moved.inertia, R * expected * R.transpose(), 1e-9 * expected.norm());
}

TEST(SpheroPolyhedronMass, SteinerPolynomialOfAnIrregularCore) {
    // V(r) = V + S r + M r² + 4/3 π r³ for any convex core: the cubic through four radii has
    // the core's volume and surface area and the ball's 4π/3 (the normal cones of all vertices
    // tile the sphere).
    const ConvexPolyhedron core = random_polytope(17, 7);
    const std::vector<double> radii = {0.1, 0.2, 0.4, 0.8};
    Eigen::Matrix4d A;
    Eigen::Vector4d v;
    for (int i = 0; i < 4; ++i) {
        const double r = radii[i];
        A.row(i) << 1.0, r, r * r, r * r * r;
        v(i) = sphero_polyhedron_mass(core, r).volume;
    }
    const Eigen::Vector4d coeff = A.fullPivLu().solve(v);
    EXPECT_NEAR(coeff(0), volume(core), 1e-10);
    EXPECT_NEAR(coeff(1), surface_area(core), 1e-10);
    EXPECT_NEAR(coeff(3), 4.0 / 3.0 * pi, 1e-10);
}

TEST(SpheroPolyhedronMass, LimitsOfZeroRadiusAndPointCore) {
    const ConvexPolyhedron core = random_polytope(12, 21, Vec3(2.0, -1.0, 0.5));
    const MassProperties3 bare = sphero_polyhedron_mass(core, 0.0);
    const MassProperties3 thin = sphero_polyhedron_mass(core, 1e-7);
    EXPECT_NEAR(thin.volume, bare.volume, 1e-6 * bare.volume);
    expect_matrix_near(thin.inertia, bare.inertia, 1e-6 * bare.inertia.norm());
    // r → 0 against the polytope's own tetrahedra from its centroid: V and the tensor
    EXPECT_NEAR(bare.volume, volume(core), 1e-14 * bare.volume);

    // a core ~1e-7 of the radius (1e-8 × a polytope of size ≲ 20): a ball, I = 2/5 V r² 𝟙
    const Mat3 R = random_rotation(9);
    ConvexPolyhedron speck = transformed(random_polytope(9, 4), 1e-8 * R, Vec3(1.0, 2.0, 3.0));
    const MassProperties3 ball = sphero_polyhedron_mass(speck, 1.0);
    const double V = 4.0 / 3.0 * pi;
    EXPECT_NEAR(ball.volume, V, 1e-5 * V);
    EXPECT_NEAR((ball.centroid - Vec3(1.0, 2.0, 3.0)).norm(), 0.0, 1e-5);
    expect_matrix_near(ball.inertia, 0.4 * V * Mat3::Identity(), 1e-5);
}

TEST(SpheroPolyhedronMass, HomotheticScaling) {
    const ConvexPolyhedron core = random_polytope(15, 13);
    const double r = 0.2, s = 1.37;
    const MassProperties3 m = sphero_polyhedron_mass(core, r);
    const MassProperties3 scaled =
        sphero_polyhedron_mass(transformed(core, s * Mat3::Identity(), Vec3::Zero()), s * r);
    EXPECT_NEAR(scaled.volume, s * s * s * m.volume, 1e-12 * scaled.volume);
    expect_matrix_near(scaled.inertia, std::pow(s, 5) * m.inertia, 1e-12 * scaled.inertia.norm());
}

TEST(SpheroPolyhedronMass, IrregularCoreAgainstMonteCarlo) {
    // 10^6 uniform points in the bounding box; each estimate is compared with the exact
    // value within 4.5 of its standard errors (relative errors ~1e-3).
    const ConvexPolyhedron core = random_polytope(11, 17, Vec3(0.3, 0.1, -0.2));
    const double r = 0.35;
    const MassProperties3 exact = sphero_polyhedron_mass(core, r);
    const auto planes = face_planes(core);
    Vec3 lo = core.vertices.front(), hi = lo;
    for (const Vec3& v : core.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
    lo -= Vec3::Constant(r);
    hi += Vec3::Constant(r);
    const double box_volume = (hi - lo).prod();
    std::mt19937_64 gen(2024);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int n = 1000000;
    // samples of g·1_inside: volume, 3 centroid offsets, 6 inertia entries
    Eigen::Matrix<double, 10, 1> sum = Eigen::Matrix<double, 10, 1>::Zero(), sum2 = sum;
    for (int i = 0; i < n; ++i) {
        const Vec3 x = lo + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(hi - lo);
        if (distance_to_core(core, planes, x) > r) continue;
        const Vec3 y = x - exact.centroid;
        const Mat3 I = y.squaredNorm() * Mat3::Identity() - y * y.transpose();
        Eigen::Matrix<double, 10, 1> g;
        g << 1.0, y(0), y(1), y(2), I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2);
        sum += g;
        sum2 += g.cwiseProduct(g);
    }
    const Eigen::Matrix<double, 10, 1> mean = sum / n;
    const Eigen::Matrix<double, 10, 1> err =
        box_volume * ((sum2 / n - mean.cwiseProduct(mean)) / n).cwiseSqrt();
    const Eigen::Matrix<double, 10, 1> estimate = box_volume * mean;
    Eigen::Matrix<double, 10, 1> expected;
    const Mat3& I = exact.inertia;
    expected << exact.volume, 0.0, 0.0, 0.0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2);
    const char* names[] = {"V", "Sx", "Sy", "Sz", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};
    for (int k = 0; k < 10; ++k)
        EXPECT_NEAR(estimate(k), expected(k), 4.5 * err(k)) << names[k];
    EXPECT_LT(err(0) / exact.volume, 2e-3); // the test resolves the volume to 0.2%
}

TEST(PrincipalInertia, RightHandedAxesThatDiagonalise) {
    const MassProperties3 m = sphero_polyhedron_mass(random_polytope(10, 31), 0.1);
    const PrincipalInertia p = principal_inertia(m.inertia);
    EXPECT_NEAR(p.axes.determinant(), 1.0, 1e-12);
    expect_matrix_near(p.axes.transpose() * m.inertia * p.axes, Mat3(p.moments.asDiagonal()),
                       1e-12 * m.inertia.norm());
    EXPECT_LE(p.moments(0), p.moments(1));
    EXPECT_LE(p.moments(1), p.moments(2));
}

TEST(Distance3, PointAgainstConvexPolygon) {
    const std::vector<Vec3> square = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
    auto at = [&](std::size_t i) -> const Vec3& { return square[i]; };
    auto above = point_convex_polygon(Vec3(0.3, 0.6, 0.25), 4, at, Vec3::UnitZ());
    EXPECT_TRUE(above.interior);
    EXPECT_NEAR(above.distance, 0.25, 1e-15);
    EXPECT_NEAR((above.closest - Vec3(0.3, 0.6, 0.0)).norm(), 0.0, 1e-15);
    auto beside = point_convex_polygon(Vec3(1.3, 0.5, -0.4), 4, at, Vec3::UnitZ());
    EXPECT_FALSE(beside.interior);
    EXPECT_NEAR(beside.distance, 0.5, 1e-15);
    EXPECT_NEAR((beside.closest - Vec3(1.0, 0.5, 0.0)).norm(), 0.0, 1e-15);
    auto corner = point_convex_polygon(Vec3(-0.3, -0.4, 0.0), 4, at, Vec3::UnitZ());
    EXPECT_NEAR(corner.distance, 0.5, 1e-15);
}

TEST(Distance3, SegmentAgainstSegment) {
    // crossing skew segments: the common perpendicular
    auto skew =
        segment_segment(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.2, -1, 0.7), Vec3(0.2, 1, 0.7));
    EXPECT_NEAR(skew.distance, 0.7, 1e-15);
    EXPECT_NEAR(skew.s, 0.6, 1e-15);
    EXPECT_NEAR(skew.t, 0.5, 1e-15);
    // the perpendicular falls beyond an end: end point against segment
    auto end = segment_segment(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, -1, 1), Vec3(2, 1, 1));
    EXPECT_NEAR(end.distance, std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(end.s, 1.0, 1e-15);
    // parallel, overlapping: distance between the lines
    auto parallel = segment_segment(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0.5, 0), Vec3(3, 0.5, 0));
    EXPECT_NEAR(parallel.distance, 0.5, 1e-15);
    // brute force on random pairs: no pair of points is closer than the result
    std::mt19937_64 gen(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 50; ++trial) {
        const Vec3 p1(u(gen), u(gen), u(gen)), q1(u(gen), u(gen), u(gen)),
            p2(u(gen), u(gen), u(gen)), q2(u(gen), u(gen), u(gen));
        const auto res = segment_segment(p1, q1, p2, q2);
        double brute = 1e9;
        for (int i = 0; i <= 400; ++i)
            for (int j = 0; j <= 400; ++j)
                brute = std::min(
                    brute, (p1 + (q1 - p1) * (i / 400.0) - p2 - (q2 - p2) * (j / 400.0)).norm());
        EXPECT_LE(res.distance, brute + 1e-15);
        EXPECT_GE(res.distance, brute - 2e-2);
    }
}
