#pragma once
// Helpers shared by the planning tests.

#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tippick/geometry/object_model.h"
#include "tippick/mechanics/grip_force.h"
#include "tippick/planning/plan.h"
#include "tippick/planning/problem.h"

namespace tippick::test {

/// An object from a polygon, CoM at its area centroid unless given.
inline ObjectModel MakeObject(const std::string& name, std::vector<Vec2> polygon, double mass,
                              const Vec2* com = nullptr) {
  Polygon p(std::move(polygon));
  const Vec2 c = com ? *com : p.AreaCentroid();
  return ObjectModel{name, p, mass, c, com ? ComSource::kGiven : ComSource::kAreaCentroid,
                     std::nullopt, std::nullopt, std::string(), std::nullopt, std::string()};
}

/// A pick problem with the usual friction (ground 0.9 rubber, fingers 0.5).
inline PlanningProblem MakeProblem(const ObjectModel& object, double delta, double mu_ground = 0.9,
                                   double mu_finger = 0.5) {
  PlanningProblem problem{object, GripperSpec{delta, 0.004}};
  problem.mu_ground = mu_ground;
  problem.mu_finger = mu_finger;
  return problem;
}

/// The largest total normal force the plan's lifted waypoints (the lift step's) need
/// between the fingers, by the exact LP with both fingers at the plan's finger
/// friction: independent of the planners' own test. -1 when a lifted waypoint does
/// not list exactly two finger contacts.
inline double LiftGripForce(const Plan& plan) {
  double worst = 0;
  for (const Waypoint& w : plan.waypoints) {
    if (plan.steps[static_cast<std::size_t>(w.step)].kind != StepKind::kLift) continue;
    std::vector<Contact> fingers;
    for (const PlanContact& c : w.contacts) {
      if (c.with != Body::kGround) fingers.push_back(Contact{c.point, c.normal, plan.mu_finger});
    }
    if (fingers.size() != 2) return -1;
    worst = std::max(worst, MinimumNormalForceLP(fingers, {true, true}, plan.mass,
                                                 ToWorld(w.object_pose, plan.com), plan.gravity));
  }
  return worst;
}

/// The lowest vertex height of a held object at `pose`, m: as held, and turned about
/// the grasp point by gravity's moment there over `stiffness` (by Eigen's rotation, not
/// LiftRise's own sums).
struct HeldHeights {
  double held = INFINITY;
  double turned = INFINITY;
};
inline HeldHeights LowestHeld(const Plan& plan, const Vec3& pose, const Vec2& grasp_W, double stiffness) {
  const Vec2 com_W = ToWorld(pose, plan.com);
  const Eigen::Rotation2Dd turn((grasp_W.x() - com_W.x()) * plan.mass * plan.gravity / stiffness);
  HeldHeights out;
  for (const Vec2& v : plan.polygon) {
    const Vec2 p = ToWorld(pose, v);
    out.held = std::min(out.held, p.y());
    out.turned = std::min(out.turned, (grasp_W + turn * (p - grasp_W)).y());
  }
  return out;
}

}  // namespace tippick::test
