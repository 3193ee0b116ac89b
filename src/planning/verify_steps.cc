#include "verify_steps.h"

#include <algorithm>
#include <cmath>

#include "planning/number_text.h"
#include "tippick/planning/limits.h"

namespace tippick {
namespace {

std::string Num(double v) { return NumberText(v, 9); }

std::string Outside(const std::string& what, double v, const limits::Range& r) {
  const std::string unit = *r.unit ? std::string(" ") + r.unit : std::string();
  return what + " " + Num(v) + " is outside [" + Num(r.lo) + ", " + Num(r.hi) + "]" + unit + " (" + r.why + ")";
}

bool PointIn(const Vec2& p) { return limits::kCoordinate.Contains(p.x()) && limits::kCoordinate.Contains(p.y()); }

std::optional<PlanLevelViolation> WaypointOutOfRange(const Waypoint& w, int k) {
  const auto fail = [k](const std::string& what) { return PlanLevelViolation{k, what}; };
  if (!limits::kTime.Contains(w.t)) return fail(Outside("t", w.t, limits::kTime));
  if (!PointIn(w.object_pose.head<2>())) return fail("object position is outside the scene (10 m)");
  if (!limits::kAngle.Contains(w.object_pose.z())) return fail(Outside("object angle", w.object_pose.z(), limits::kAngle));
  if (!PointIn(w.fingers[0]) || !PointIn(w.fingers[1])) return fail("a finger is outside the scene (10 m)");
  if (w.contacts.size() > limits::kMaxContacts) return fail("more than " + std::to_string(limits::kMaxContacts) + " contacts");
  for (const PlanContact& c : w.contacts) {
    if (!PointIn(c.point) || !PointIn(c.normal)) return fail("a contact lies outside the scene (10 m)");
    if (!limits::kFriction.Contains(c.mu)) return fail(Outside("contact mu", c.mu, limits::kFriction));
  }
  return std::nullopt;
}

// The largest change of pose (m, rad) or finger position (m) from a to b.
double Moved(const Waypoint& a, const Waypoint& b) {
  return std::max({(a.object_pose - b.object_pose).cwiseAbs().maxCoeff(), (a.fingers[0] - b.fingers[0]).norm(),
                   (a.fingers[1] - b.fingers[1]).norm()});
}

bool IsMiddle(StepKind kind) { return kind == StepKind::kTip || kind == StepKind::kRegrasp; }

// The kinds in the task's order: first, then tips and regrasps, then last.
std::optional<PlanLevelViolation> CheckKinds(const Plan& plan) {
  const bool pick = plan.task == Task::kPick;
  const StepKind first = pick ? StepKind::kApproach : StepKind::kTouchdown;
  const StepKind last = pick ? StepKind::kLift : StepKind::kRelease;
  const std::size_t n = plan.steps.size();
  if (n < 2) return PlanLevelViolation{-1, "a " + std::string(ToString(plan.task)) + " has " + std::to_string(n) +
                                               " steps; it needs at least " + ToString(first) + " and " + ToString(last)};
  for (std::size_t i = 0; i < n; ++i) {
    const StepKind kind = plan.steps[i].kind;
    const bool ok = i == 0 ? kind == first : i + 1 == n ? kind == last : IsMiddle(kind);
    if (!ok) {
      const std::string want = i == 0 ? ToString(first) : i + 1 == n ? ToString(last) : "tip or regrasp";
      return PlanLevelViolation{-1, "step " + std::to_string(i) + " is a " + ToString(kind) + "; a " +
                                        ToString(plan.task) + "'s step " + std::to_string(i) + " of " +
                                        std::to_string(n) + " is " + want};
    }
  }
  return std::nullopt;
}

std::optional<PlanLevelViolation> CheckIndices(const Plan& plan) {
  const int vertices = static_cast<int>(plan.polygon.size());
  const auto bad = [vertices](int index) { return index < 0 || index >= vertices; };
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const PlanStep& s = plan.steps[i];
    const std::string where = "step " + std::to_string(i) + " (" + ToString(s.kind) + "): ";
    const std::string of = " of a polygon of " + std::to_string(vertices) + " vertices";
    if (s.kind == StepKind::kTip && bad(s.pivot)) {
      return PlanLevelViolation{-1, where + "pivot " + std::to_string(s.pivot) + " is not a vertex" + of};
    }
    if (s.kind == StepKind::kRegrasp && (bad(s.from_edge) || bad(s.to_edge))) {
      return PlanLevelViolation{-1, where + "edges " + std::to_string(s.from_edge) + " -> " + std::to_string(s.to_edge) +
                                        " are not both edges" + of};
    }
    if (s.kind == StepKind::kTip && !PointIn(s.pole)) return PlanLevelViolation{-1, where + "pole outside the scene (10 m)"};
  }
  return std::nullopt;
}

}  // namespace

std::optional<PlanLevelViolation> CheckRanges(const Plan& plan) {
  const auto fail = [](const std::string& what) { return PlanLevelViolation{-1, what}; };
  if (!limits::kMass.Contains(plan.mass)) return fail(Outside("mass", plan.mass, limits::kMass));
  if (!limits::kDelta.Contains(plan.delta)) return fail(Outside("delta", plan.delta, limits::kDelta));
  if (!limits::kFingerRadius.Contains(plan.finger_radius)) {
    return fail(Outside("finger_radius", plan.finger_radius, limits::kFingerRadius));
  }
  if (!limits::kFriction.Contains(plan.mu_ground)) return fail(Outside("friction.ground", plan.mu_ground, limits::kFriction));
  if (!limits::kFriction.Contains(plan.mu_finger)) return fail(Outside("friction.finger", plan.mu_finger, limits::kFriction));
  if (!limits::kGravity.Contains(plan.gravity)) return fail(Outside("gravity", plan.gravity, limits::kGravity));
  if (plan.polygon.size() > limits::kMaxVertices) return fail("more than " + std::to_string(limits::kMaxVertices) + " vertices");
  for (const Vec2& p : plan.polygon) {
    if (!PointIn(p)) return fail("object.polygon has a vertex outside the scene (10 m)");
  }
  if (!PointIn(plan.com)) return fail("object.com lies outside the scene (10 m)");
  if (plan.steps.size() > limits::kMaxSteps) return fail("more than " + std::to_string(limits::kMaxSteps) + " steps");
  if (plan.waypoints.size() > limits::kMaxWaypoints) {
    return fail("more than " + std::to_string(limits::kMaxWaypoints) + " waypoints");
  }
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k) {
    if (auto v = WaypointOutOfRange(plan.waypoints[k], static_cast<int>(k))) return v;
  }
  return std::nullopt;
}

std::optional<PlanLevelViolation> CheckSteps(const Plan& plan, double length_tolerance) {
  const std::size_t count = plan.waypoints.size();
  if (count < 2) return PlanLevelViolation{-1, "a solved plan has " + std::to_string(count) + " waypoints, not >= 2"};
  if (auto v = CheckKinds(plan)) return v;
  if (auto v = CheckIndices(plan)) return v;
  const int steps = static_cast<int>(plan.steps.size());
  for (std::size_t k = 0; k < count; ++k) {
    const Waypoint& w = plan.waypoints[k];
    const int at = static_cast<int>(k);
    // Steps 0, 1, ..., steps - 1 in order, each with at least one waypoint.
    const int expected_lo = k == 0 ? 0 : plan.waypoints[k - 1].step;
    if (w.step < expected_lo || w.step > (k == 0 ? 0 : expected_lo + 1) || w.step >= steps) {
      return PlanLevelViolation{at, "names step " + std::to_string(w.step) + " of " + std::to_string(steps) +
                                        (k == 0 ? "; the first waypoint is step 0's"
                                                : " after step " + std::to_string(expected_lo) +
                                                      " (steps run in order, none without waypoints)")};
    }
    if (k > 0) {
      const Waypoint& p = plan.waypoints[k - 1];
      if (!(w.t >= p.t)) {
        return PlanLevelViolation{at, "t " + Num(w.t) + " s is before the previous waypoint's " + Num(p.t) + " s"};
      }
      // A step boundary may repeat its waypoint at the same time; nothing moves in no time.
      if (!(w.t > p.t) && Moved(p, w) > length_tolerance) {
        return PlanLevelViolation{at, "moves " + Num(Moved(p, w)) + " (m or rad) at the same t " + Num(w.t) +
                                          " s as the previous waypoint"};
      }
    }
    const PlanStep& s = plan.steps[w.step];
    if (s.kind == StepKind::kTip) {
      const Vec2 pivot_W = ToWorld(w.object_pose, plan.polygon[s.pivot]);
      const double off = (pivot_W - s.pole).norm();
      if (!(off <= limits::kPoleTolerance)) {
        return PlanLevelViolation{at, "step " + std::to_string(w.step) + "'s pole is " + Num(off) +
                                          " m from its pivot vertex " + std::to_string(s.pivot) +
                                          " (at most " + Num(limits::kPoleTolerance) + " m)"};
      }
    }
  }
  if (plan.waypoints.back().step != steps - 1) {
    return PlanLevelViolation{static_cast<int>(count) - 1, "the last waypoint is step " +
                                                               std::to_string(plan.waypoints.back().step) + "'s; step " +
                                                               std::to_string(steps - 1) + " has no waypoints"};
  }
  return std::nullopt;
}

}  // namespace tippick
