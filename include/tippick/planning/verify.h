#pragma once
/// Independent re-check of a plan file: trusts nothing the planner computed.

#include <string>

#include "tippick/planning/plan.h"

namespace tippick {

/// Tolerances of the verifier. Lengths in m, angles in rad.
struct VerifyTolerances {
  double length = 1e-6;           ///< positions, finger distance, on-boundary tests
  double normal = 1e-6;           ///< unit-normal components
  double equilibrium = 1e-7;      ///< equilibrium margin (CoM shift, m) that still passes
  double max_rotation = 0.05235987755982988;  ///< rule 5: 3 degrees
  double max_travel = 0.003;      ///< rule 5, object translation and finger travel
  double lift_clearance = 0.005;  ///< lowest vertex above ground at the end of a pick
};

/// The outcome: valid, or the first violation.
struct VerifyReport {
  bool valid = false;
  int waypoints = 0;
  int waypoint = -1;      ///< index of the first bad waypoint, -1 for plan-level problems
  std::string rule;       ///< "1".."5", "start", "end", "plan", "steps"
  std::string violation;  ///< one line with the numbers; file text in it escaped (PrintableText)
};

/// Checks the plan: solved; every number in its physical range (limits.h; rule
/// "plan"); the polygon, CoM and steps against each other, the task and the
/// waypoints (rule "steps": indices in range, the task's order of kinds, every step
/// with waypoints in order, no motion back in time or in no time, at least two waypoints, a
/// tip's pole on its pivot vertex); then every waypoint by the five rules of the plan
/// format, and the start and end conditions of a solved pick or place. A plan it
/// accepts can be rendered, timed and replayed.
VerifyReport VerifyPlan(const Plan& plan, const VerifyTolerances& tol = {});

}  // namespace tippick
