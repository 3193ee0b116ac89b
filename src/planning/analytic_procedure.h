#pragma once
// One run of the paper's counter-clockwise picking procedure from one grasp (the
// analytic planner, analytic_planner.cc, searches over runs; docs/planner.md). Private
// to src/planning.

#include <optional>
#include <string>
#include <vector>

#include "tippick/geometry/polygon.h"
#include "tippick/planning/analytic_planner.h"
#include "tippick/planning/collision.h"
#include "tippick/planning/plan.h"

namespace tippick::analytic {

/// A finger touching the object: body point and the edge it lies on.
struct Finger {
  Vec2 p_B = Vec2::Zero();
  int edge = 0;
};

/// The object and gripper as one run of the procedure sees them.
struct Setup {
  Polygon polygon;
  Vec2 com_B;
  double mass, gravity, delta, finger_radius, mu_ground, mu_finger;
  double max_grip_force;  ///< N, the lift's bound on the fingers' total normal force
  double hold_stiffness;  ///< N m/rad, the hold's give the lift allows for (LiftRise)
  AnalyticPlannerOptions options;
  GripperGeometry gripper_body;
  bool mirrored = false;   ///< the mirror image (clockwise tipping)
  bool obstacles = false;  ///< the scene has obstacles
};

/// How demanding a run of the procedure is about equilibrium (see the file comment).
struct Criteria {
  double lift_tilt = 0.0;     ///< finger 1's normal from the vertical at the lift, rad
  bool squeeze_free = true;   ///< false: the paper's model, both fingers with friction
};

/// Why a run failed.
struct RunFailure {
  std::string reason;      ///< one line
  bool collision = false;  ///< the gripper body hits the ground or an obstacle: reported first
};

/// What a run recorded: the pick's steps and waypoints, or why it failed.
struct ProcedureRun {
  std::optional<RunFailure> failure;
  std::vector<PlanStep> steps;
  std::vector<Waypoint> waypoints;
  int regrasps = 0;
};

/// Runs the counter-clockwise procedure on `setup`'s object resting at `start` on
/// vertex `pivot`, finger 1 at f1 and finger 2 at f2, to the end of the lift.
ProcedureRun RunProcedure(const Setup& setup, const Vec3& start, int pivot, const Finger& f1, const Finger& f2,
                          const Criteria& criteria);

}  // namespace tippick::analytic
