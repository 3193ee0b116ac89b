#include "planning/finish.h"

#include <utility>

#include "tippick/planning/verify.h"

namespace tippick::quasistatic {

FinishResult FinishPlan(const PlanningProblem& problem, const CollisionWorld& world, std::vector<PlanStep> steps,
                        std::vector<Waypoint> waypoints, Plan* plan) {
  plan->steps = std::move(steps);
  plan->waypoints = std::move(waypoints);
  if (problem.task == Task::kPlace) ReverseIntoPlace(*plan);
  SlowStopsNearBalance(plan);
  const VerifyReport report = VerifyPlan(*plan);
  if (!report.valid) return FinishResult{FinishFailure::kVerification, report.violation};
  // Collisions with the obstacles, and of the gripper's bar and shafts with the ground
  // (also on a bare table).
  std::string hit = world.FirstCollision(*plan, problem.gripper_body);
  if (!hit.empty()) return FinishResult{FinishFailure::kCollision, std::move(hit)};
  return FinishResult{};
}

}  // namespace tippick::quasistatic
