// The four-point quadrature of a bonded face: exact for every quadratic over convex polygons.
#include "geometry/face_quadrature.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <numbers>
#include <random>

using namespace thermodem;
using namespace thermodem::geometry;

namespace {

/// ∫ f dA over a convex polygon by a fine fan of triangles, each by the 3-point midpoint rule
/// (exact for quadratics): the reference, independent of the quadrature's moment formulas.
template <class F> double fan_integral(const std::vector<Vec3>& poly, F f) {
    double sum = 0.0;
    const Vec3& a = poly[0];
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
        const Vec3 &b = poly[i], &c = poly[i + 1];
        const double area = 0.5 * (b - a).cross(c - a).norm();
        sum += area / 3.0 * (f(0.5 * (a + b)) + f(0.5 * (b + c)) + f(0.5 * (c + a)));
    }
    return sum;
}

/// A random convex polygon in a random plane: k points on an ellipse at sorted angles.
std::vector<Vec3> random_polygon(std::mt19937_64& gen, int k, Vec3& normal) {
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    normal = Vec3(g(gen), g(gen), g(gen)).normalized();
    const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
    const Vec3 centre(g(gen), g(gen), g(gen));
    const double ax = 0.5 + u(gen), ay = 0.1 + u(gen);
    std::vector<double> angles;
    for (int i = 0; i < k; ++i)
        angles.push_back(2.0 * std::numbers::pi * u(gen));
    std::sort(angles.begin(), angles.end());
    std::vector<Vec3> poly;
    for (double phi : angles)
        poly.push_back(centre + ax * std::cos(phi) * t1 + ay * std::sin(phi) * t2);
    return poly;
}

} // namespace

TEST(FaceQuadrature, SquareInClosedForm) {
    const std::vector<Vec3> square = {Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(2, 2, 1), Vec3(0, 2, 1)};
    const FaceQuadrature q = face_quadrature(square, Vec3::UnitZ());
    EXPECT_NEAR(q.area, 4.0, 1e-14);
    EXPECT_NEAR((q.centroid - Vec3(1, 1, 1)).norm(), 0.0, 1e-14);
    EXPECT_NEAR(q.moment[0], 16.0 / 12.0, 1e-13);
    EXPECT_NEAR(q.moment[1], 16.0 / 12.0, 1e-13);
    for (const Vec3& p : q.point)
        EXPECT_NEAR((p - q.centroid).norm(), 2.0 / std::sqrt(6.0), 1e-13);
    EXPECT_NEAR(q.axis[0].cross(q.axis[1]).dot(Vec3::UnitZ()), 1.0, 1e-14);
}

TEST(FaceQuadrature, ExactForQuadraticsOnRandomPolygons) {
    std::mt19937_64 gen(42);
    for (int trial = 0; trial < 20; ++trial) {
        Vec3 n;
        const auto poly = random_polygon(gen, 3 + trial % 6, n);
        const FaceQuadrature q = face_quadrature(poly, n);
        // the six monomials of degree ≤ 2 in two in-plane coordinates about a point off centre
        const Vec3 origin = poly[0] + Vec3(0.3, -0.2, 0.1);
        const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
        for (int m = 0; m < 6; ++m) {
            const auto f = [&](const Vec3& x) {
                const double u = (x - origin).dot(t1), v = (x - origin).dot(t2);
                const double values[] = {1.0, u, v, u * u, u * v, v * v};
                return values[m];
            };
            double rule = 0.0;
            for (const Vec3& p : q.point)
                rule += q.weight * f(p);
            const double exact = fan_integral(poly, f);
            EXPECT_NEAR(rule, exact, 1e-11 * (1.0 + std::abs(exact)))
                << "trial " << trial << " monomial " << m;
        }
        for (const Vec3& p : q.point)
            EXPECT_NEAR((p - q.centroid).dot(n), 0.0, 1e-12); // in the face's plane
        EXPECT_LE(q.moment[0], q.moment[1]);
    }
}
