#include "tippick/trajectory/joint_torque.h"

#include <algorithm>
#include <cmath>

#include "tippick/mechanics/grip_force.h"
#include "trajectory/fixed_text.h"

namespace tippick {

FingerForces WaypointFingerForces(const Plan& plan, int k) {
  const Waypoint& w = plan.waypoints[static_cast<std::size_t>(k)];
  std::vector<Contact> contacts;
  std::vector<bool> counted;
  for (const PlanContact& c : w.contacts) {
    contacts.push_back(Contact{c.point, c.normal, c.mu});
    counted.push_back(IsFinger(c.with));
  }
  const GripForces grip =
      MinimumNormalForces(contacts, counted, plan.mass, ToWorld(w.object_pose, plan.com), plan.gravity);
  FingerForces out;
  out.balanced = grip.balanced;
  out.normal_total = grip.normal_total;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    if (!counted[c]) continue;
    out.with.push_back(w.contacts[c].with);
    out.p_W.push_back(contacts[c].p_W);
    out.f_W.push_back(grip.f_W[c]);
  }
  return out;
}

Wrench ObjectWrenchOnEndEffector(const FingerForces& forces, const Vec2& p_WF1) {
  Wrench F = Wrench::Zero();
  for (std::size_t f = 0; f < forces.f_W.size(); ++f) {
    const Vec2 reaction = -forces.f_W[f];
    F.head<2>() += reaction;
    F[2] += Cross(forces.p_W[f] - p_WF1, reaction);
  }
  return F;
}

PlanTorques PlanJointTorques(const Plan& plan, const DdArm& arm, const std::vector<Vec2>& q) {
  PlanTorques out;
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k) {
    const int index = static_cast<int>(k);
    const FingerForces forces = WaypointFingerForces(plan, index);
    if (!forces.balanced) {
      out.reason = WaypointLabel(plan, index) +
                   ": no finger forces inside the friction cones hold the object, so the arm's torques are unknown";
      out.tau.clear();
      return out;
    }
    const Vec2 p_WF1 = DdArmForward(arm, q[k]).p_WF1;
    out.tau.push_back(DdArmHoldingTorque(arm, q[k], ObjectWrenchOnEndEffector(forces, p_WF1)) +
                      DdArmGravityTorque(arm, q[k], plan.gravity));
  }
  out.ok = true;
  return out;
}

std::optional<TorqueExcess> FindTorqueExcess(const Plan& plan, const DdArm& arm, const std::vector<Vec2>& tau) {
  const double limit = arm.motors.torque_limit;
  std::optional<TorqueExcess> out;
  int worst_waypoint = -1, worst_motor = 0;
  for (std::size_t k = 0; k < tau.size(); ++k) {
    const int motor = std::abs(tau[k][1]) > std::abs(tau[k][0]) ? 1 : 0;
    if (!(std::abs(tau[k][motor]) > limit)) continue;
    if (!out) {
      out = TorqueExcess{static_cast<int>(k), motor, tau[k][motor], 0, ""};
      worst_waypoint = static_cast<int>(k);
      worst_motor = motor;
    }
    ++out->count;
    if (std::abs(tau[k][motor]) > std::abs(tau[static_cast<std::size_t>(worst_waypoint)][worst_motor])) {
      worst_waypoint = static_cast<int>(k);
      worst_motor = motor;
    }
  }
  if (!out) return out;
  const auto needs = [&](int k, int motor) {
    return "M" + std::to_string(motor + 1) + " needs " +
           FixedText("%.3g", std::abs(tau[static_cast<std::size_t>(k)][motor])) + " N m";
  };
  out->reason = WaypointLabel(plan, out->waypoint) + ": " + needs(out->waypoint, out->motor) + ", over the arm's " +
                FixedText("%.3g", limit) + " N m limit; " + std::to_string(out->count) + " of " +
                std::to_string(tau.size()) + " waypoints are over it, the worst " +
                WaypointLabel(plan, worst_waypoint) + ", where " + needs(worst_waypoint, worst_motor);
  return out;
}

Vec2 PeakTorques(const std::vector<Vec2>& tau) {
  Vec2 peak = Vec2::Zero();
  for (const Vec2& t : tau) peak = peak.cwiseMax(t.cwiseAbs());
  return peak;
}

}  // namespace tippick
