#pragma once
/// Joint torques along a plan: what the direct-drive arm's motors must exert at each
/// waypoint to hold the end-effector still against the object and its own weight.
///
/// The load is static: the fingers' forces are the gentlest distribution that holds
/// the object (MinimumNormalForces, mechanics/grip_force.h, the fingers counted), the
/// end-effector takes their reaction at each finger's contact point, and the arm's
/// part masses (DdArm::end_effector, link_a_mass) add their weight. Inertial loads are
/// not modelled, so a slower timing does not change these torques.

#include <optional>
#include <string>
#include <vector>

#include "tippick/kinematics/dd_arm.h"
#include "tippick/planning/plan.h"

namespace tippick {

/// The fingers' forces on the object at one waypoint, one per finger contact listed.
struct FingerForces {
  bool balanced = false;      ///< some distribution holds the object
  double normal_total = 0.0;  ///< N, the fingers' normal forces summed
  std::vector<Body> with;     ///< the finger of each contact
  std::vector<Vec2> p_W;      ///< m, its contact point in W
  std::vector<Vec2> f_W;      ///< N, the force it applies to the object, in W
};

/// The gentlest finger forces of waypoint `k` (its listed contacts, the plan's mass,
/// CoM and gravity). Throws InputError(kInvalidData) for non-finite contacts.
FingerForces WaypointFingerForces(const Plan& plan, int k);

/// The object's wrench on the end-effector: minus the fingers' forces, at their contact
/// points, as (Fx, Fy, M about p_WF1) in W; N, N m.
Wrench ObjectWrenchOnEndEffector(const FingerForces& forces, const Vec2& p_WF1);

/// Static joint torques (M1, M2) at every waypoint, the arm (base placed) at joint
/// angles q[k]: DdArmHoldingTorque of the object's wrench plus DdArmGravityTorque, N m.
struct PlanTorques {
  bool ok = false;
  std::string reason;     ///< one line when not ok: the first waypoint nothing holds
  std::vector<Vec2> tau;  ///< N m, one per waypoint
};
PlanTorques PlanJointTorques(const Plan& plan, const DdArm& arm, const std::vector<Vec2>& q);

/// A motor asked for more than the arm's torque_limit.
struct TorqueExcess {
  int waypoint = -1;    ///< the first waypoint over the limit
  int motor = 0;        ///< 0: M1, 1: M2 (the one further over, if both are)
  double torque = 0.0;  ///< N m, signed
  int count = 0;        ///< waypoints over the limit
  std::string reason;   ///< "waypoint 41 (step 3, tip): M2 needs 0.62 N m, over the arm's 0.5 N m limit;
                        ///< 3 of 90 waypoints are over it, the worst waypoint 43 (step 3, tip), where M2 needs 0.7 N m"
};

/// The first waypoint whose |tau| exceeds arm.motors.torque_limit, or nullopt.
/// tau.size() must equal plan.waypoints.size().
std::optional<TorqueExcess> FindTorqueExcess(const Plan& plan, const DdArm& arm, const std::vector<Vec2>& tau);

/// max_k |tau[k]| per motor, N m (zero for no waypoints).
Vec2 PeakTorques(const std::vector<Vec2>& tau);

}  // namespace tippick
