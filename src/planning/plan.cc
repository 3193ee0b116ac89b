#include "tippick/planning/plan.h"

#include "tippick/errors.h"
#include "tippick/planning/problem.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace tippick {

const char* ToString(Task task) { return task == Task::kPick ? "pick" : "place"; }

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved: return "solved";
    case PlanStatus::kInfeasible: return "infeasible";
    case PlanStatus::kTimeout: return "timeout";
  }
  return "?";
}

const char* ToString(StepKind kind) {
  switch (kind) {
    case StepKind::kApproach: return "approach";
    case StepKind::kTip: return "tip";
    case StepKind::kRegrasp: return "regrasp";
    case StepKind::kLift: return "lift";
    case StepKind::kTouchdown: return "touchdown";
    case StepKind::kRelease: return "release";
  }
  return "?";
}

const char* ToString(TipType type) { return type == TipType::kI ? "I" : "II"; }

const char* ToString(TurnDirection direction) { return direction == TurnDirection::kCcw ? "ccw" : "cw"; }

const char* ToString(Body body) {
  switch (body) {
    case Body::kGround: return "ground";
    case Body::kFinger1: return "finger1";
    case Body::kFinger2: return "finger2";
  }
  return "?";
}

const PlanContact* FindContact(const Waypoint& w, Body with) {
  for (const PlanContact& c : w.contacts)
    if (c.with == with) return &c;
  return nullptr;
}

std::string WaypointLabel(const Plan& plan, int waypoint) {
  const int step = plan.waypoints[static_cast<std::size_t>(waypoint)].step;
  return "waypoint " + std::to_string(waypoint) + " (step " + std::to_string(step) + ", " +
         ToString(plan.steps[static_cast<std::size_t>(step)].kind) + ")";
}

Vec2 ToWorld(const Vec3& pose, const Vec2& p_B) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  return Vec2(c * p_B.x() - s * p_B.y() + pose.x(), s * p_B.x() + c * p_B.y() + pose.y());
}

double HoldTurn(const Vec2& grasp_W, const Vec2& com_W, double weight, double hold_stiffness) {
  // Gravity's moment about the grasp, counter-clockwise positive, over the stiffness.
  return -(com_W.x() - grasp_W.x()) * weight / hold_stiffness;
}

double LiftRise(const std::vector<Vec2>& vertices_W, const Vec2& grasp_W, const Vec2& com_W, double weight,
                double height, double hold_stiffness) {
  const double turn = HoldTurn(grasp_W, com_W, weight, hold_stiffness);
  const double c = std::cos(turn), s = std::sin(turn);
  double lowest = INFINITY;
  for (const Vec2& v : vertices_W) {
    const Vec2 d = v - grasp_W;
    lowest = std::min({lowest, v.y(), grasp_W.y() + s * d.x() + c * d.y()});
  }
  return height - lowest;
}

void ValidateProblem(const PlanningProblem& p) {
  if (!(std::isfinite(p.gripper.delta) && p.gripper.delta > 0)) {
    char value[32];
    std::snprintf(value, sizeof value, "%.4g", p.gripper.delta);
    ThrowInvalidData(std::string("delta must be a finite distance > 0 m, got ") + value);
  }
  if (!(std::isfinite(p.gripper.finger_radius) && p.gripper.finger_radius >= 0)) {
    ThrowInvalidData("finger radius must be >= 0 m");
  }
  if (!(p.gripper.max_grip_force > 0)) ThrowInvalidData("max grip force must be > 0 N");
  if (!(p.gripper.hold_stiffness > 0)) ThrowInvalidData("hold stiffness must be > 0 N m/rad");
  if (!(std::isfinite(p.mu_ground) && p.mu_ground >= 0)) ThrowInvalidData("ground friction must be >= 0");
  if (!(std::isfinite(p.mu_finger) && p.mu_finger >= 0)) ThrowInvalidData("finger friction must be >= 0");
  if (!(std::isfinite(p.gravity) && p.gravity > 0)) ThrowInvalidData("gravity must be > 0");
  if (!std::isfinite(p.scene.start_x)) ThrowInvalidData("start x must be finite");
  if (p.task != Task::kPick && p.task != Task::kPlace) ThrowInvalidData("task must be pick or place");
  if (p.arm) {
    const DdArm& arm = *p.arm;
    if (!(std::isfinite(arm.link_a) && arm.link_a > 0)) ThrowInvalidData("the arm's link_a must be > 0 m");
    if (!(std::isfinite(arm.reach_tolerance) && arm.reach_tolerance >= 0)) {
      ThrowInvalidData("the arm's reach tolerance must be >= 0 m");
    }
    for (const JointLimits* j : {&arm.theta1, &arm.theta2}) {
      if (!(std::isfinite(j->min) && std::isfinite(j->max) && j->min < j->max)) {
        ThrowInvalidData("the arm's joint ranges must be finite with min < max");
      }
    }
  }
}

Plan PlanSkeleton(const PlanningProblem& problem, const std::string& planner, std::uint64_t seed) {
  Plan plan;
  plan.task = problem.task;
  plan.planner = planner;
  plan.seed = seed;
  plan.object_name = problem.object.name;
  plan.polygon = problem.object.polygon.vertices();
  plan.com = problem.object.com;
  plan.mass = problem.object.mass;
  plan.delta = problem.gripper.delta;
  plan.finger_radius = problem.gripper.finger_radius;
  plan.mu_ground = problem.mu_ground;
  plan.mu_finger = problem.mu_finger;
  plan.gravity = problem.gravity;
  return plan;
}

void ReverseIntoPlace(Plan& plan) {
  const int nsteps = static_cast<int>(plan.steps.size());
  std::vector<PlanStep> steps(plan.steps.rbegin(), plan.steps.rend());
  for (PlanStep& s : steps) {
    if (s.kind == StepKind::kApproach) s.kind = StepKind::kRelease;
    else if (s.kind == StepKind::kLift) s.kind = StepKind::kTouchdown;
    else if (s.kind == StepKind::kTip) s.direction = s.direction == TurnDirection::kCcw ? TurnDirection::kCw : TurnDirection::kCcw;
    else if (s.kind == StepKind::kRegrasp) std::swap(s.from_edge, s.to_edge);
  }
  std::vector<Waypoint> waypoints(plan.waypoints.rbegin(), plan.waypoints.rend());
  const double total = plan.waypoints.empty() ? 0.0 : plan.waypoints.back().t;
  for (Waypoint& w : waypoints) {
    w.t = total - w.t;
    w.step = nsteps - 1 - w.step;
  }
  if (!waypoints.empty()) {
    std::vector<PlanContact>& last = waypoints.back().contacts;
    last.erase(std::remove_if(last.begin(), last.end(), [](const PlanContact& c) { return c.with != Body::kGround; }),
               last.end());
  }
  plan.steps = std::move(steps);
  plan.waypoints = std::move(waypoints);
}

}  // namespace tippick
