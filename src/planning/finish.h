#pragma once
// The last stage both planners share: a recorded pick becomes the finished plan (a
// place reverses it), its tips' stops near the balance are slowed, and it is verified
// and checked for collisions. Private to src/planning.

#include <string>
#include <vector>

#include "tippick/planning/collision.h"
#include "tippick/planning/plan.h"
#include "tippick/planning/problem.h"

namespace tippick::quasistatic {

/// Why a recorded plan was not finished.
enum class FinishFailure {
  kNone,          ///< finished
  kVerification,  ///< VerifyPlan refused it
  kCollision,     ///< a waypoint collides (CollisionWorld::FirstCollision)
};

struct FinishResult {
  FinishFailure failure = FinishFailure::kNone;
  std::string message;  ///< the violation or the collision, one line; empty when finished
};

/// Writes the recorded pick (steps and waypoints) into `plan` (a PlanSkeleton of
/// `problem`): reversed into a place for Task::kPlace (ReverseIntoPlace), slowed where
/// a tip stops short of the balance (SlowStopsNearBalance), then verified (VerifyPlan)
/// and checked against `world` with the problem's gripper body, in that order.
FinishResult FinishPlan(const PlanningProblem& problem, const CollisionWorld& world, std::vector<PlanStep> steps,
                        std::vector<Waypoint> waypoints, Plan* plan);

}  // namespace tippick::quasistatic
