#include "geometry/face_quadrature.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

namespace thermodem::geometry {

FaceQuadrature face_quadrature(const std::vector<Vec3>& polygon, const Vec3& normal) {
    FaceQuadrature q;
    q.normal = normal;
    // In-plane coordinates about the first vertex: u = (x − x_0)·t1, v = (x − x_0)·t2.
    const Vec3 t1 = normal.unitOrthogonal();
    const Vec3 t2 = normal.cross(t1);
    const Vec3 origin = polygon.front();
    const auto uv = [&](const Vec3& x) { return Vec2((x - origin).dot(t1), (x - origin).dot(t2)); };
    // Area, first and second moments of the polygon (signed, counter-clockwise about normal):
    // A = ½Σc, S = ⅙Σ(p_i + p_j)c, ∫uuᵀ = 1/12 Σ c (p_i p_iᵀ + p_j p_jᵀ + ½(p_i p_jᵀ + p_j p_iᵀ)),
    // c = p_i × p_j (the triangle fan from the origin, each triangle's exact moments).
    double area = 0.0;
    Vec2 first = Vec2::Zero();
    Mat2 second = Mat2::Zero();
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 p = uv(polygon[i]);
        const Vec2 r = uv(polygon[(i + 1) % n]);
        const double c = cross(p, r);
        area += 0.5 * c;
        first += c * (p + r) / 6.0;
        second +=
            c / 12.0 *
            (p * p.transpose() + r * r.transpose() + 0.5 * (p * r.transpose() + r * p.transpose()));
    }
    const Vec2 centre = first / area;
    const Mat2 central = second - area * centre * centre.transpose();
    const Eigen::SelfAdjointEigenSolver<Mat2> principal(central);
    q.area = area;
    q.weight = 0.25 * area;
    q.centroid = origin + centre.x() * t1 + centre.y() * t2;
    for (int k = 0; k < 2; ++k) {
        const Vec2 e = principal.eigenvectors().col(k);
        q.axis[k] = e.x() * t1 + e.y() * t2;
        q.moment[k] = principal.eigenvalues()[k];
    }
    if (q.axis[0].cross(q.axis[1]).dot(normal) < 0.0) q.axis[1] = -q.axis[1];
    for (int k = 0; k < 2; ++k) {
        const double reach = std::sqrt(2.0 * std::max(q.moment[k], 0.0) / area);
        q.point[2 * k] = q.centroid + reach * q.axis[k];
        q.point[2 * k + 1] = q.centroid - reach * q.axis[k];
    }
    return q;
}

} // namespace thermodem::geometry
