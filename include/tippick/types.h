#pragma once
/// Small vector aliases shared by every module.

#include <cmath>

#include <Eigen/Core>

namespace tippick {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
/// A planar wrench (f_x, f_y, tau_z): force in N, moment about the world origin in N m.
using Wrench = Eigen::Vector3d;

/// Standard gravity, m/s^2.
inline constexpr double kStandardGravity = 9.81;

inline constexpr double kPi = 3.14159265358979323846;

/// v rotated counter-clockwise by theta (rad).
inline Vec2 Rotate(double theta, const Vec2& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

/// The planar cross product a.x b.y - a.y b.x (> 0: b is counter-clockwise of a).
inline double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace tippick
