#include "tippick/planning/ompl_planner.h"

#include <cmath>
#include <set>

#include <catch2/catch.hpp>

#include "planning/planner_test_util.h"
#include "tippick/errors.h"
#include "tippick/io/plan_file.h"
#include "tippick/planning/collision.h"
#include "tippick/planning/verify.h"

namespace tippick {
namespace {

using test::MakeObject;
using test::MakeProblem;

ObjectModel Container() {
  return MakeObject("container", {{-0.035, 0}, {0.035, 0}, {0.029, 0.125}, {-0.029, 0.125}}, 0.19);
}

// The plan file without its timing field: what must repeat byte for byte.
std::string Untimed(Plan plan) {
  plan.planning_time_s = 0.0;
  return PlanToJson(plan);
}

OmplPlannerOptions Options(const std::string& planner, std::uint64_t seed) {
  OmplPlannerOptions o;
  o.planner = planner;
  o.seed = seed;
  o.time_limit = 20.0;  // generous: the search stops at its first plan
  return o;
}

// A plan as another tool would see it: written, read back, verified from the file.
void CheckSolvedPlan(const Plan& plan, const PlanningProblem& problem) {
  INFO(plan.planner << ": " << plan.status << " " << plan.reason);
  REQUIRE(plan.status == "solved");
  const VerifyReport report = VerifyPlan(ParsePlanJson(PlanToJson(plan), "plan.json"));
  INFO(report.violation);
  CHECK(report.valid);
  const bool pick = problem.task == "pick";
  CHECK(plan.steps.front().kind == (pick ? "approach" : "touchdown"));
  CHECK(plan.steps.back().kind == (pick ? "lift" : "release"));
  // Dense: the model's bounds, 1 degree and 2 mm.
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    const Waypoint& a = plan.waypoints[k - 1];
    const Waypoint& b = plan.waypoints[k];
    CHECK(std::abs(b.object_pose.z() - a.object_pose.z()) <= M_PI / 180 + 1e-12);
    CHECK((b.object_pose.head<2>() - a.object_pose.head<2>()).norm() <= 0.002 + 1e-12);
    for (int f = 0; f < 2; ++f) CHECK((b.fingers[f] - a.fingers[f]).norm() <= 0.002 + 1e-12);
  }
  // Every waypoint clear of the scene's obstacles.
  const CollisionWorld world(problem.scene);
  for (const Waypoint& w : plan.waypoints) CHECK_FALSE(world.WaypointCollides(plan, w, problem.gripper_body));
}

TEST_CASE("OMPL: every planner picks the beverage container with a verified plan", "[ompl]") {
  const PlanningProblem problem = MakeProblem(Container(), 0.06);
  CHECK(OmplPlannerNames() == std::vector<std::string>{"RRT", "KPIECE1", "EST", "PDST", "SST"});
  for (const std::string& name : OmplPlannerNames()) {
    const Plan plan = PlanOmpl(problem, Options(name, 1));
    CHECK(plan.planner == "ompl:" + name);
    CHECK(plan.seed == 1);
    CheckSolvedPlan(plan, problem);
  }
}

TEST_CASE("OMPL: the same seed gives the same plan, also twice in one process", "[ompl]") {
  const PlanningProblem problem = MakeProblem(Container(), 0.06);
  for (const std::string& name : {std::string("RRT"), std::string("KPIECE1")}) {
    const std::string first = Untimed(PlanOmpl(problem, Options(name, 7)));
    const std::string second = Untimed(PlanOmpl(problem, Options(name, 7)));
    CHECK(first == second);
  }
  // Seeds matter: among three seeds RRT finds more than one plan.
  std::set<std::string> plans;
  for (std::uint64_t seed : {1, 2, 3}) plans.insert(Untimed(PlanOmpl(problem, Options("RRT", seed))));
  CHECK(plans.size() > 1);
}

TEST_CASE("OMPL: a wall on one side; the plans keep clear of it", "[ompl]") {
  PlanningProblem problem = MakeProblem(Container(), 0.06);
  // The wall 35 mm left of the container's base (data/scenes/wall_left.yaml).
  problem.scene.obstacles.push_back(
      Obstacle{"wall", Polygon({{-0.08, 0}, {-0.07, 0}, {-0.07, 0.3}, {-0.08, 0.3}})});
  for (const std::string& name : {std::string("KPIECE1"), std::string("PDST")}) {
    CheckSolvedPlan(PlanOmpl(problem, Options(name, 1)), problem);
  }
}

TEST_CASE("OMPL: a place is the pick reversed and lets go at the end", "[ompl]") {
  PlanningProblem problem = MakeProblem(Container(), 0.06);
  problem.task = "place";
  const Plan plan = PlanOmpl(problem, Options("PDST", 3));
  CheckSolvedPlan(plan, problem);
  for (const PlanContact& c : plan.waypoints.back().contacts) CHECK(c.with == "ground");
}

TEST_CASE("OMPL: bad requests are errors, hopeless ones are answers", "[ompl]") {
  const PlanningProblem problem = MakeProblem(Container(), 0.06);
  CHECK_THROWS_AS(PlanOmpl(problem, Options("RRTConnect", 1)), InputError);
  OmplPlannerOptions no_time = Options("RRT", 1);
  no_time.time_limit = 0.0;
  CHECK_THROWS_AS(PlanOmpl(problem, no_time), InputError);
  // Fingers 0.5 m apart reach around nothing: no approach exists, the search times out.
  OmplPlannerOptions quick = Options("RRT", 1);
  quick.time_limit = 0.2;
  const Plan plan = PlanOmpl(MakeProblem(Container(), 0.5), quick);
  CHECK(plan.status == "timeout");
  CHECK(plan.waypoints.empty());
}

}  // namespace
}  // namespace tippick
