#pragma once
// What the analytic planner and the hybrid model of the OMPL search share: the
// tolerances that decide contact and equilibrium, the nominal speeds that time
// waypoints, and two angle helpers. Private to src/planning.

#include <cmath>

#include "tippick/types.h"

namespace tippick::quasistatic {

inline constexpr double kOnGround = 1e-9;     // m: a vertex this close to y = 0 touches
inline constexpr double kMarginTol = 1e-9;    // m: equilibrium margin that still counts
inline constexpr double kAngularSpeed = 0.5;  // rad/s, nominal, for waypoint times
inline constexpr double kLinearSpeed = 0.02;  // m/s, nominal, for waypoint times

/// The angle in (-pi, pi].
inline double Wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

/// Direction of v, rad.
inline double Angle(const Vec2& v) { return std::atan2(v.y(), v.x()); }

}  // namespace tippick::quasistatic
