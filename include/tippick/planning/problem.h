#pragma once
/// What a planner is asked: the object, the gripper, friction and the task.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tippick/geometry/object_model.h"
#include "tippick/kinematics/dd_arm.h"
#include "tippick/planning/collision.h"
#include "tippick/planning/defaults.h"
#include "tippick/planning/plan.h"
#include "tippick/planning/scene.h"

namespace tippick {

/// Two rigid point fingers at a fixed distance.
struct GripperSpec {
  double delta = 0.0;            ///< finger distance, m, > 0
  double finger_radius = defaults::kFingerRadius;  ///< m; fingers keep at least this far above the ground
  /// Largest total normal force the two fingers may need to hold the lifted object, N
  /// (> 0). A lifted state counts only when the gentlest force distribution that holds
  /// it, both fingers with friction (MinimumNormalForce, mechanics/grip_force.h), needs
  /// at most this. +infinity: no bound (the default).
  double max_grip_force = std::numeric_limits<double>::infinity();
  /// How stiffly the gripper and arm resist the held object's turn, N m/rad (> 0).
  /// Fingers that cannot close hold a cantilevered object by the squeeze their own
  /// give produces, so the object turns in the hold under gravity's moment; the lift
  /// raises it far enough to clear the ground even turned by that moment over this
  /// stiffness (LiftRise). The default is below all but one of the simulated holds of
  /// the Table I plans (2.1-10.9 N m/rad, one 1.3; docs/planner.md); +infinity: a
  /// rigid hold.
  double hold_stiffness = 2.0;
};

/// How far (rad, counter-clockwise positive) a held object turns in the hold: gravity's
/// moment about the grasp (the midpoint of the finger contacts) over
/// `hold_stiffness` (GripperSpec); 0 for a rigid hold. Points in the world frame,
/// `weight` in N.
double HoldTurn(const Vec2& grasp_W, const Vec2& com_W, double weight, double hold_stiffness);

/// How far a lift must raise a held object, m: so that its lowest vertex ends at least
/// `height` above the ground both as held and turned about the grasp (the midpoint
/// of the finger contacts) by gravity's moment there over `hold_stiffness`. Vertices
/// and points in the world frame before the lift; `weight` in N. Negative when the
/// object is already higher.
double LiftRise(const std::vector<Vec2>& vertices_W, const Vec2& grasp_W, const Vec2& com_W, double weight,
                double height, double hold_stiffness);

/// A planning query.
struct PlanningProblem {
  PlanningProblem(ObjectModel object_in, GripperSpec gripper_in)
      : object(std::move(object_in)), gripper(gripper_in) {}

  ObjectModel object;
  GripperSpec gripper;
  double mu_ground = defaults::kGroundFriction;  ///< object-ground friction
  double mu_finger = defaults::kFingerFriction;  ///< object-finger friction
  double gravity = kStandardGravity;
  int rest_edge = -1;      ///< resting edge at the start (hull edge index); -1: choose
  Scene scene;             ///< obstacles and the CoM's start x; default: bare ground, x = 0
  GripperGeometry gripper_body;  ///< the gripper beyond the fingers, for collisions
  Task task = Task::kPick;
  /// The arm that executes the plan (OMPL planners: reach and joint limits in every
  /// state; docs/planner.md, "Arm"). None: an ideal arm that takes any finger pose.
  std::optional<DdArm> arm;
};

/// Throws InputError(kInvalidData) naming the first bad field: delta, finger radius,
/// friction, gravity, start x or task (what every planner checks first).
void ValidateProblem(const PlanningProblem& problem);

/// A plan of `problem` with everything but its outcome: task, planner name, seed,
/// object, gripper, friction and gravity; status "solved", no steps or waypoints.
Plan PlanSkeleton(const PlanningProblem& problem, const std::string& planner, std::uint64_t seed);

/// Settings of the analytic planner, with the defaults the CLI uses.
struct AnalyticPlannerOptions {
  double max_rotation = defaults::kMaxRotation;  ///< per waypoint, rad
  double max_travel = defaults::kMaxTravel;     ///< per waypoint, m, fingers and object
  double lift_height = defaults::kLiftHeight;   ///< lowest vertex height after the lift, m, also with
                                               ///< the object turned in the hold (LiftRise)
  bool try_ccw = true;                         ///< tip counter-clockwise (the paper's case)
  bool try_cw = true;                          ///< tip clockwise (its mirror)
  /// While tipping, the finger the object does not need stands this far off its face,
  /// m (the gripper turned about the holding finger); 0 keeps both on the object. Two
  /// fingers on an object at a fixed distance overconstrain it, and a rigid pair on a
  /// chord of parallel faces wedges it (docs/simulation.md).
  double tip_clearance = defaults::kTipClearance;
  /// Fall back to the paper's own model (Lemma 1: tip and lift with both fingers'
  /// friction) where no squeeze-free plan exists. Such a plan may hold only while the
  /// fingers squeeze the object, which a gripper that cannot close cannot promise: the
  /// ABS cone's fails in every replay (docs/simulation.md). Off by default.
  bool allow_squeeze = false;
};

}  // namespace tippick
