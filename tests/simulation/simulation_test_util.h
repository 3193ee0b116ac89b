#pragma once
// Helpers shared by the simulation tests.

#include <string>

#include <catch2/catch.hpp>

#include "tippick/io/object_file.h"
#include "tippick/planning/analytic_planner.h"

namespace tippick::test {

/// The planning problem of a bundled object (data/benchmarks/table1.yaml deltas), as
/// `tippick plan OBJECT --delta D --surface S` poses it.
inline PlanningProblem BundledProblem(const std::string& object, double delta, const std::string& surface,
                                      Task task = Task::kPick) {
  const SurfaceTable surfaces = BundledSurfaces();
  const ObjectModel model =
      ReadObjectFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/objects/" + object + ".yaml", surfaces);
  PlanningProblem problem(model, GripperSpec{delta, 0.004});
  problem.mu_ground = surfaces.at(surface);
  if (model.mu_finger) problem.mu_finger = *model.mu_finger;
  problem.rest_edge = model.rest_edge.value_or(-1);  // as `tippick plan` and the suites
  problem.task = task;
  return problem;
}

/// A verified analytic plan of a bundled object.
inline Plan BundledPlan(const std::string& object, double delta, const std::string& surface,
                        Task task = Task::kPick, const AnalyticPlannerOptions& options = {}) {
  Plan plan = PlanAnalytic(BundledProblem(object, delta, surface, task), options);
  REQUIRE(plan.status == PlanStatus::kSolved);
  return plan;
}

}  // namespace tippick::test
