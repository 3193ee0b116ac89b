// The fingers' paths of a replay: where each finger centre goes at each waypoint of a
// plan (the point fingers' contacts displaced by the radius, swings about the staying
// finger's centre), the guarded approach under a placement error, and guard turns.

#include "simulation/finger_paths.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "tippick/geometry/polygon.h"
#include "tippick/simulation/physics.h"

namespace tippick {
namespace {

// Signed distance of a world point from the object's boundary at `pose`: < 0 inside.
double SignedDistance(const Polygon& polygon, const Vec3& pose, const Vec2& p_W) {
  const Vec2 p_B = Rotate(-pose.z(), Vec2(p_W - pose.head<2>()));
  const double d = polygon.BoundaryDistance(p_B);
  return polygon.ContainsStrictly(p_B) ? -d : d;
}

// The smallest turn of finger 2 about finger 1 (landed `offset` away) that puts its
// contact point on the boundary, searched in 0.1 mrad steps either way up to 0.05 rad (3 deg)
// and then bisected; nothing when there is none. A larger turn would be another grasp,
// not the planned one placed a little off.
std::optional<double> TouchingTurn(const Plan& plan, const Polygon& polygon, const Vec2& offset) {
  const Waypoint& w = plan.waypoints.front();
  const Vec2 f1 = w.fingers[0] + offset;
  const Vec2 arm = w.fingers[1] - w.fingers[0];
  const auto inside = [&](double turn) { return SignedDistance(polygon, w.object_pose, f1 + Rotate(turn, arm)) < 0; };
  if (std::abs(SignedDistance(polygon, w.object_pose, f1 + arm)) < 1e-12) return 0.0;
  const double step = 1e-4;
  for (int k = 1; k * step <= 0.05; ++k) {
    for (const double sign : {1.0, -1.0}) {
      double a = sign * (k - 1) * step, b = sign * k * step;
      if (inside(a) == inside(b)) continue;
      for (int it = 0; it < 60; ++it) {
        const double mid = (a + b) / 2;
        (inside(mid) == inside(a) ? a : b) = mid;
      }
      return (a + b) / 2;
    }
  }
  return std::nullopt;
}

}  // namespace

GuardedPlacement GuardedApproach(const Plan& plan, const Vec2& offset) {
  // A place starts with the object already held: there is no approach to guard.
  if (offset.isZero(0.0) || plan.waypoints.empty() || plan.task != Task::kPick) return {offset, 0.0};
  const Waypoint& w = plan.waypoints.front();
  if (!FindContact(w, Body::kFinger1) || !FindContact(w, Body::kFinger2)) return {offset, 0.0};
  const Polygon polygon(plan.polygon);
  if (const std::optional<double> turn = TouchingTurn(plan, polygon, offset)) return {offset, *turn};
  // Finger 2 clear of the object with no touch near: the fingers miss, as placed.
  if (SignedDistance(polygon, w.object_pose, w.fingers[1] + offset) >= 0) return {offset, 0.0};
  // No placement there touches without cutting into the object (a straddle on a
  // taper, towards its wide end): the approach stops where the fingers still fit.
  double fits = 0.0, cuts = 1.0;
  for (int it = 0; it < 30; ++it) {
    const double mid = (fits + cuts) / 2;
    (TouchingTurn(plan, polygon, mid * offset) ? fits : cuts) = mid;
  }
  return {fits * offset, TouchingTurn(plan, polygon, fits * offset).value_or(0.0)};
}

// Adds a finger's turn about the other finger from waypoint `from` on to `turns` (one
// per waypoint): it holds while the finger (`name`) stays on that contact, fades out over
// the stretch after where it touches nothing (its next swing), and is gone from its next
// landing on, the plan's own landing; kept to the end if it never lands again.
void AddTurn(const Plan& plan, Body name, std::size_t from, double turn, std::vector<double>& turns) {
  const std::size_t n = turns.size();
  std::size_t k = from;
  while (k < n && FindContact(plan.waypoints[k], name)) turns[k++] += turn;
  std::size_t land = k;
  while (land < n && !FindContact(plan.waypoints[land], name)) ++land;
  for (std::size_t j = k; j < land; ++j)
    turns[j] += land == n ? turn : turn * double(land - j) / double(land - k + 1);
}

// Away from the object for a point p_B (body frame) outside it: the unit direction from
// the nearest boundary point to p_B, or, within `on_boundary` of the boundary, the
// outward normal of the face it is on. Nothing for a point `within` or farther off,
// nor for NaN.
std::optional<Vec2> AwayFrom(const Polygon& polygon, const Vec2& p_B, double on_boundary,
                             double within) {
  const Vec2 d = p_B - polygon.ClosestBoundaryPoint(p_B);
  const double gap = d.norm();
  if (!(gap < within)) return std::nullopt;  // also NaN
  if (gap > on_boundary) return Vec2(d / gap);
  const int edge = polygon.ClosestEdge(p_B);
  if (edge < 0) return std::nullopt;
  return Vec2(-polygon.InwardNormal(edge));
}

namespace {

// For a point finger outside the object but within 1 mm of it (a tip's idle finger
// standing off), the unit direction from the nearest boundary point to it; for one on
// the boundary (a place's finger where the last regrasp leaves it, touching without
// force), the outward normal of the face it is on; nothing otherwise.
std::optional<Vec2> JustOff(const Polygon& polygon, const Waypoint& w, const Vec2& p_W) {
  const Vec2 p_B = Rotate(-w.object_pose.z(), Vec2(p_W - w.object_pose.head<2>()));
  if (polygon.ContainsStrictly(p_B, 1e-7)) return std::nullopt;
  const std::optional<Vec2> away = AwayFrom(polygon, p_B, 1e-7, 1e-3);
  if (!away) return std::nullopt;
  return Rotate(w.object_pose.z(), *away);
}

// A regrasp turns the gripper about the staying finger's axis, its centre: the moving
// finger's centre swings about it. Between the last waypoint where the moving finger is
// placed (`anchored`: a contact, or standing off) and the next, its centre goes round
// the staying one by the plan's swing angle (unwrapped along the waypoints), the
// distance and the angle's small mismatch at the landing blended in by the fraction of
// the swing done. (The plan's point fingers swing about the staying point, and a
// radius displacement blended between two faces shrinks mid-swing: on a swing that
// leaves a face nearly along it, the finger's surface then ran through the face.)
void SwingAboutCentres(const Plan& plan, const std::vector<std::array<bool, 2>>& anchored,
                       std::vector<std::array<Vec2, 2>>& centres) {
  const std::size_t n = plan.waypoints.size();
  for (std::size_t a = 0; a + 1 < n; ++a) {
    const auto index = static_cast<std::size_t>(plan.waypoints[a + 1].step);
    const PlanStep* step = index < plan.steps.size() ? &plan.steps[index] : nullptr;
    if (!step || step->kind != StepKind::kRegrasp || (step->about != Body::kFinger1 && step->about != Body::kFinger2)) continue;
    const std::size_t stay = step->about == Body::kFinger1 ? 0 : 1, move = 1 - stay;
    if (!anchored[a][move] || anchored[a + 1][move]) continue;  // a: the swing's last placed waypoint
    std::size_t b = a + 1;
    while (b < n && !anchored[b][move]) ++b;
    if (b == n) break;
    // The stay finger holds still through the swing; the plan's swing angle per waypoint.
    bool still = true;
    std::vector<double> swung(b - a + 1, 0.0);
    for (std::size_t k = a + 1; k <= b && still; ++k) {
      const Waypoint& w0 = plan.waypoints[k - 1];
      const Waypoint& w1 = plan.waypoints[k];
      still = (centres[k][stay] - centres[a][stay]).norm() < 1e-9;
      const Vec2 r0 = w0.fingers[move] - w0.fingers[stay], r1 = w1.fingers[move] - w1.fingers[stay];
      swung[k - a] = swung[k - a - 1] + std::atan2(Cross(r0, r1), r0.dot(r1));
    }
    const double total = swung.back();
    if (!still || !(std::abs(total) > 1e-9)) {
      a = b - 1;
      continue;
    }
    const Vec2 c = centres[a][stay];
    const Vec2 from = centres[a][move] - c, to = centres[b][move] - c;
    const double mismatch = std::remainder(std::atan2(Cross(from, to), from.dot(to)) - total, 2 * kPi);
    for (std::size_t k = a + 1; k < b; ++k) {
      const double u = swung[k - a] / total;
      const double radius = (1 - u) * from.norm() + u * to.norm();
      centres[k][move] = c + radius * Rotate(swung[k - a] + u * mismatch, Vec2(from.normalized()));
    }
    a = b - 1;
  }
}

}  // namespace

// Finger centres along the plan: each finger's surface on its contact point, or the
// plan's gap off the object for a finger standing just off it; the radius
// displacement blended over the stretches where the finger is away from the object.
// Both fingers are moved by `offset`, and finger 2 is turned by `turn` about finger 1
// (GuardedApproach).
std::vector<std::array<Vec2, 2>> FingerCentres(const Plan& plan, const Vec2& offset,
                                               double clearance, double turn) {
  const std::size_t n = plan.waypoints.size();
  const Polygon polygon(plan.polygon);
  std::vector<std::array<Vec2, 2>> centres(n);
  std::vector<std::array<bool, 2>> anchored(n, {false, false});  // placed by a contact or a standoff
  for (int i = 0; i < 2; ++i) {
    const Body name = FingerBody(i);
    // Finger 2's guarded turn, from its first contact on (GuardedApproach gives a
    // turn only when waypoint 0 lists it).
    std::vector<double> rotation(n, 0.0);
    if (i == 1 && turn != 0.0) AddTurn(plan, name, 0, turn, rotation);
    std::vector<std::optional<Vec2>> shift(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Waypoint& w = plan.waypoints[k];
      const auto step = static_cast<std::size_t>(w.step);
      // A regrasp's swing passes faces and corners on its way: it runs whole from the
      // contact it leaves to the one it lands on (SwingAboutCentres; a displacement off
      // a corner it passes near its landing would swing the finger's surface through it).
      const bool swing = step < plan.steps.size() && plan.steps[step].kind == StepKind::kRegrasp;
      if (const PlanContact* c = FindContact(w, name)) {
        shift[k] = -(plan.finger_radius + clearance) * Rotate(rotation[k], c->normal.normalized());
      } else if (const std::optional<Vec2> away =
                     swing ? std::nullopt : JustOff(polygon, w, w.fingers[static_cast<std::size_t>(i)])) {
        // A finger standing just off the object (a tip's idle finger): its surface
        // keeps that gap, as the plan's point finger does.
        shift[k] = (plan.finger_radius + clearance) * *away;
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      Vec2 s = Vec2::Zero();
      if (shift[k]) {
        s = *shift[k];
      } else {
        std::optional<std::size_t> before, after;
        for (std::size_t j = k; j-- > 0;)
          if (shift[j]) { before = j; break; }
        for (std::size_t j = k + 1; j < n; ++j)
          if (shift[j]) { after = j; break; }
        if (before && after) {
          const double u = double(k - *before) / double(*after - *before);
          s = (1 - u) * *shift[*before] + u * *shift[*after];
        } else if (before) {
          s = *shift[*before];
        } else if (after) {
          s = *shift[*after];
        }
      }
      const std::array<Vec2, 2>& f = plan.waypoints[k].fingers;
      const Vec2 point = i == 0 ? f[0] : Vec2(f[0] + Rotate(rotation[k], Vec2(f[1] - f[0])));
      centres[k][static_cast<std::size_t>(i)] = point + s + offset;
      anchored[k][static_cast<std::size_t>(i)] = shift[k].has_value();
    }
  }
  SwingAboutCentres(plan, anchored, centres);
  return centres;
}

}  // namespace tippick
