#include "planning/standoff.h"

#include <cmath>

#include "tippick/mechanics/antipodal.h"
#include "tippick/planning/plan.h"

namespace tippick::quasistatic {

Vec2 IdleAt(const Vec2& holder_W, const Vec2& idle_W, double turn) {
  return holder_W + Rotate(turn, Vec2(idle_W - holder_W));
}

std::optional<double> IdleTurn(const Polygon& polygon, const Vec3& pose, const Vec2& holder_B, const Vec2& idle_B,
                               int idle_edge, double delta, double clearance, double finger_radius) {
  const Vec2 h = ToWorld(pose, holder_B), q = ToWorld(pose, idle_B);
  const double rate = Cross(q - h, -Rotate(pose.z(), polygon.InwardNormal(idle_edge)));  // d(distance)/d(turn)
  if (std::abs(rate) < std::sin(3 * kPi / 180) * delta) return std::nullopt;
  const double away = rate > 0 ? 1.0 : -1.0;
  // Signed distance of the idle finger from the boundary (< 0 inside).
  const auto off_by = [&](double turn) {
    const Vec2 p_B = Rotate(-pose.z(), Vec2(IdleAt(h, q, away * turn) - pose.head<2>()));
    const double d = polygon.BoundaryDistance(p_B);
    return polygon.ContainsStrictly(p_B, 0.0) ? -d : d;
  };
  constexpr int kSteps = 400;
  const double step = 10 * kPi / 180 / kSteps;
  std::optional<double> turn;
  double best = 0.0, best_turn = 0.0;
  for (int k = 1; k <= kSteps && !turn; ++k) {
    const double d = off_by(k * step);
    if (d > best) {
      best = d;
      best_turn = k * step;
    }
    if (d >= clearance) {
      double lo = (k - 1) * step, hi = k * step;  // off_by(lo) < clearance <= off_by(hi)
      for (int it = 0; it < 30 && off_by(hi) > 1.05 * clearance; ++it) {
        const double mid = 0.5 * (lo + hi);
        (off_by(mid) >= clearance ? hi : lo) = mid;
      }
      turn = hi;
    }
  }
  if (!turn && best >= 0.25 * clearance) turn = best_turn;
  if (!turn || IdleAt(h, q, away * *turn).y() < finger_radius) return std::nullopt;
  // Standing off slides the finger along its face too, by about clearance x tan(angle
  // between the finger line and the face): where along the face it stands off.
  const Vec2 off_B = Rotate(-pose.z(), Vec2(IdleAt(h, q, away * *turn) - pose.head<2>()));
  const double along = (off_B - polygon.vertex(idle_edge)).dot(polygon.EdgeDirection(idle_edge));
  const double length = polygon.EdgeLength(idle_edge), inset = ContactInset(length);
  if (along < inset || along > length - inset) return std::nullopt;
  return away * *turn;
}

}  // namespace tippick::quasistatic
