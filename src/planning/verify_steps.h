#pragma once
// The plan-level checks of VerifyPlan that come before the waypoints' five rules:
// physical ranges (tippick/planning/limits.h) and the steps against the polygon, the
// task and the waypoints. Private to src/planning.

#include <optional>
#include <string>

#include "tippick/planning/plan.h"

namespace tippick {

/// A plan-level violation: the waypoint it is found at (-1: none) and what.
struct PlanLevelViolation {
  int waypoint = -1;
  std::string what;
};

/// The first number of `plan` outside its range of limits.h (mass, delta, finger
/// radius, friction, gravity, times, coordinates, counts), or nothing.
std::optional<PlanLevelViolation> CheckRanges(const Plan& plan);

/// The first problem of the steps, or nothing: at least two waypoints; every step's
/// indices in range (a tip's pivot a vertex, a regrasp's edges edges of the polygon
/// of `vertices` corners); the kinds in the task's order (a pick: approach, then tips
/// and regrasps, then lift; a place: touchdown, tips and regrasps, release, as
/// ReverseIntoPlace makes it); the waypoints' steps running 0, 1, ... through the
/// last step without skipping one; their times never decreasing, and a waypoint at
/// the same time as the one before in the same configuration, within
/// `length_tolerance` (m, rad): the planners repeat a waypoint where a step ends, and
/// reversing a pick into a place can round two times 1e-15 s apart to one; a tip's
/// pole within limits::kPoleTolerance of its pivot vertex's world position at each
/// of the tip's waypoints.
std::optional<PlanLevelViolation> CheckSteps(const Plan& plan, double length_tolerance);

}  // namespace tippick
