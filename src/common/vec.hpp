// Small fixed-size vectors and matrices; generic code takes Vec<D>.
#pragma once

#include <Eigen/Core>

namespace thermodem {

template <int D> using Vec = Eigen::Matrix<double, D, 1>;
using Vec2 = Vec<2>;
using Mat2 = Eigen::Matrix2d;
using Vec3 = Vec<3>;
using Mat3 = Eigen::Matrix3d;

/// z-component of the 2D cross product a × b.
inline double cross(const Vec2& a, const Vec2& b) {
    return a.x() * b.y() - a.y() * b.x();
}
/// ω ẑ × a for a scalar angular velocity ω (2D).
inline Vec2 cross(double w, const Vec2& a) {
    return Vec2(-w * a.y(), w * a.x());
}
/// Left-hand perpendicular (rotation by +90°).
inline Vec2 perp(const Vec2& a) {
    return Vec2(-a.y(), a.x());
}
/// Rotation of a by angle theta (rad).
inline Vec2 rotate(const Vec2& a, double c, double s) {
    return Vec2(c * a.x() - s * a.y(), s * a.x() + c * a.y());
}

} // namespace thermodem
