#include "tippick/planning/verify.h"

#include <catch2/catch.hpp>

#include "planning/planner_test_util.h"
#include "tippick/errors.h"
#include "tippick/io/plan_file.h"
#include "tippick/planning/analytic_planner.h"

namespace tippick {
namespace {

using Catch::Matchers::Contains;

const Plan& GoodPlan() {
  static const Plan plan = PlanAnalytic(test::MakeProblem(
      test::MakeObject("container", {{-0.035, 0}, {0.035, 0}, {0.029, 0.125}, {-0.029, 0.125}}, 0.19),
      0.06));
  return plan;
}

// Index of the first waypoint of the first step of this kind.
std::size_t FirstOf(const Plan& plan, StepKind kind) {
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k) {
    if (plan.steps[static_cast<std::size_t>(plan.waypoints[k].step)].kind == kind) return k;
  }
  FAIL("no waypoint of kind " << kind);
  return 0;
}

TEST_CASE("the planner's plan verifies", "[verify]") {
  REQUIRE(GoodPlan().status == PlanStatus::kSolved);
  const VerifyReport report = VerifyPlan(GoodPlan());
  INFO(report.violation);
  CHECK(report.valid);
  CHECK(report.waypoints == static_cast<int>(GoodPlan().waypoints.size()));
}

TEST_CASE("fingers not delta apart: rule 1", "[verify]") {
  Plan plan = GoodPlan();
  const std::size_t k = FirstOf(plan, StepKind::kTip) + 5;
  plan.waypoints[k].fingers[1] += Vec2(0.001, 0);
  const VerifyReport report = VerifyPlan(plan);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == "1");
  CHECK(report.waypoint == static_cast<int>(k));
  CHECK_THAT(report.violation, Contains("apart"));
}

TEST_CASE("the object pushed into the ground: rule 3", "[verify]") {
  Plan plan = GoodPlan();
  // A lift waypoint moved down 20 mm with its fingers and contacts: rules 1 and 2 still
  // hold, the object's lowest vertex is 10 mm below the ground.
  Waypoint& w = plan.waypoints[FirstOf(plan, StepKind::kLift)];
  w.object_pose.y() -= 0.02;
  for (Vec2& f : w.fingers) f.y() -= 0.02;
  for (PlanContact& c : w.contacts) c.point.y() -= 0.02;
  const VerifyReport report = VerifyPlan(plan);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == "3");
  CHECK_THAT(report.violation, Contains("below the ground"));
}

TEST_CASE("a ground contact that is not at a vertex on the ground: rule 2", "[verify]") {
  Plan plan = GoodPlan();
  Waypoint& w = plan.waypoints[FirstOf(plan, StepKind::kTip) + 3];
  for (PlanContact& c : w.contacts) {
    if (c.with == Body::kGround) c.point.x() += 0.01;
  }
  const VerifyReport report = VerifyPlan(plan);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == "2");
}

TEST_CASE("friction removed from the contacts: rule 4", "[verify]") {
  Plan plan = GoodPlan();
  for (Waypoint& w : plan.waypoints) {
    for (PlanContact& c : w.contacts) c.mu = 0.0;
  }
  const VerifyReport report = VerifyPlan(plan);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == "4");
  CHECK_THAT(report.violation, Contains("equilibrium"));
}

TEST_CASE("contacts claiming more friction than the plan's: rule 2", "[verify]") {
  Plan plan = GoodPlan();
  plan.mu_ground = 0.1;  // the contacts still say 0.9
  const VerifyReport report = VerifyPlan(plan);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == "2");
  CHECK_THAT(report.violation, Contains("exceeds"));
}

TEST_CASE("a jump between waypoints: rule 5", "[verify]") {
  Plan plan = GoodPlan();
  const std::size_t k = FirstOf(plan, StepKind::kTip) + 10;
  plan.waypoints.erase(plan.waypoints.begin() + static_cast<long>(k),
                       plan.waypoints.begin() + static_cast<long>(k + 5));
  const VerifyReport report = VerifyPlan(plan);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == "5");
  CHECK(report.waypoint == static_cast<int>(k));
}

TEST_CASE("missing finger contacts while tipping: rule 4", "[verify]") {
  Plan plan = GoodPlan();
  const std::size_t k = FirstOf(plan, StepKind::kTip) + 8;
  auto& contacts = plan.waypoints[k].contacts;
  contacts.erase(std::remove_if(contacts.begin(), contacts.end(),
                                [](const PlanContact& c) { return c.with != Body::kGround; }),
                 contacts.end());
  const VerifyReport report = VerifyPlan(plan);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == "4");
  CHECK(report.waypoint == static_cast<int>(k));
}

TEST_CASE("a finger contact with the wrong normal or off the boundary: rule 2", "[verify]") {
  Plan plan = GoodPlan();
  Waypoint& w = plan.waypoints[FirstOf(plan, StepKind::kTip) + 2];
  for (PlanContact& c : w.contacts) {
    if (c.with == Body::kFinger1) c.normal = Vec2(c.normal.y(), -c.normal.x());
  }
  VerifyReport report = VerifyPlan(plan);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == "2");
  CHECK_THAT(report.violation, Contains("inward normal"));
}

TEST_CASE("end conditions: a pick must end lifted with a finger under the object", "[verify]") {
  Plan plan = GoodPlan();
  // Cut the lift off: the plan now ends on the ground.
  plan.waypoints.resize(FirstOf(plan, StepKind::kLift));
  VerifyReport report = VerifyPlan(plan);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == "end");
}

TEST_CASE("plan-level problems", "[verify]") {
  Plan plan = GoodPlan();
  plan.status = PlanStatus::kInfeasible;
  CHECK(VerifyPlan(plan).rule == "plan");
  plan = GoodPlan();
  std::reverse(plan.polygon.begin(), plan.polygon.end());  // CW
  CHECK(VerifyPlan(plan).rule == "plan");
  plan = GoodPlan();
  plan.waypoints.clear();
  CHECK(VerifyPlan(plan).rule == "plan");
  plan = GoodPlan();
  plan.com = Vec2(1.0, 1.0);
  CHECK_THAT(VerifyPlan(plan).violation, Contains("outside"));
}

TEST_CASE("the plan file round-trips exactly and is parsed strictly", "[verify][plan_file]") {
  const std::string json = PlanToJson(GoodPlan());
  const Plan back = ParsePlanJson(json, "p.json");
  CHECK(PlanToJson(back) == json);
  CHECK_THROWS_AS(ParsePlanJson("{", "p.json"), InputError);
  std::string unknown = json;
  unknown.insert(1, "\"extra\": 1,");
  CHECK_THROWS_WITH(ParsePlanJson(unknown, "p.json"), Contains("unknown field 'extra'"));
  std::string bad_number = json;
  const std::string gravity = "\"gravity\": 9.81";
  const auto at = bad_number.find(gravity);
  REQUIRE(at != std::string::npos);
  bad_number.replace(at, gravity.size(), "\"gravity\": \"9.81\"");
  CHECK_THROWS_WITH(ParsePlanJson(bad_number, "p.json"), Contains("gravity"));
}

}  // namespace
}  // namespace tippick
