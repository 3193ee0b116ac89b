#include "tippick/planning/verify.h"

#include <catch2/catch.hpp>

#include "planning/planner_test_util.h"
#include "tippick/errors.h"
#include "tippick/planning/limits.h"
#include "tippick/io/plan_file.h"
#include "tippick/planning/analytic_planner.h"
#include "tippick/io/svg_render.h"
#include "tippick/simulation/physics.h"
#include "tippick/trajectory/trajectory.h"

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
  // Cut the lift off after its first waypoint: the plan now ends on the ground.
  plan.waypoints.resize(FirstOf(plan, StepKind::kLift) + 1);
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
  CHECK(VerifyPlan(plan).rule == "steps");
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


Plan Fixture(const std::string& name) { return ReadPlanFile(std::string(TIPPICK_TEST_DATA_DIR) + "/plans/" + name); }
const char* const kFixtures[] = {"beverage_container_masking_tape_pick_lift.json", "container_50ml_mdf_place_grazing.json",
                                 "potato_chip_carton_mdf_place_swing.json"};

std::size_t FirstStep(const Plan& plan, StepKind kind) {
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    if (plan.steps[i].kind == kind) return i;
  }
  FAIL("no step of kind " << kind);
  return 0;
}

// The violation of a plan that must fail by `rule`.
std::string Violation(const Plan& plan, const std::string& rule) {
  const VerifyReport report = VerifyPlan(plan);
  INFO(report.violation);
  CHECK_FALSE(report.valid);
  CHECK(report.rule == rule);
  return report.violation;
}

TEST_CASE("the fixture plans verify, picks and places", "[verify]") {
  for (const char* name : kFixtures) {
    const VerifyReport report = VerifyPlan(Fixture(name));
    INFO(name << ": " << report.violation);
    CHECK(report.valid);
  }
}

TEST_CASE("steps: a tip's pivot and a regrasp's edges index the polygon", "[verify]") {
  Plan pick = Fixture(kFixtures[0]);
  REQUIRE(pick.polygon.size() == 4);
  pick.steps[FirstStep(pick, StepKind::kTip)].pivot = 7;
  CHECK_THAT(Violation(pick, "steps"), Contains("pivot 7 is not a vertex of a polygon of 4 vertices"));
  pick.steps[FirstStep(pick, StepKind::kTip)].pivot = 4;
  CHECK_THAT(Violation(pick, "steps"), Contains("pivot 4"));
  Plan place = Fixture(kFixtures[1]);
  place.steps[FirstStep(place, StepKind::kRegrasp)].from_edge = -1;
  CHECK_THAT(Violation(place, "steps"), Contains("edges -1 -> "));
  place = Fixture(kFixtures[1]);
  place.steps[FirstStep(place, StepKind::kRegrasp)].to_edge = 4;
  CHECK_THAT(Violation(place, "steps"), Contains("not both edges"));
}

TEST_CASE("steps: a tip's pole is its pivot vertex's world position", "[verify]") {
  Plan pick = Fixture(kFixtures[0]);
  const std::size_t tip = FirstStep(pick, StepKind::kTip);
  pick.steps[tip].pole.x() += 5.0;
  CHECK_THAT(Violation(pick, "steps"), Contains("pole is 5 m from its pivot vertex"));
  // Within the tolerance: rounding, not a different point.
  pick = Fixture(kFixtures[0]);
  pick.steps[tip].pole.x() += 0.5 * limits::kPoleTolerance;
  CHECK(VerifyPlan(pick).valid);
  pick.steps[tip].pole.x() += limits::kPoleTolerance;
  CHECK_THAT(Violation(pick, "steps"), Contains("pole"));
}

TEST_CASE("steps: the kinds follow the task", "[verify]") {
  Plan pick = Fixture(kFixtures[0]);
  pick.steps.back().kind = StepKind::kRelease;  // a pick that releases
  CHECK_THAT(Violation(pick, "steps"), Contains("is a release; a pick's step"));
  pick = Fixture(kFixtures[0]);
  pick.steps.front().kind = StepKind::kTouchdown;
  CHECK_THAT(Violation(pick, "steps"), Contains("step 0 is a touchdown"));
  pick = Fixture(kFixtures[0]);
  pick.steps[FirstStep(pick, StepKind::kTip)].kind = StepKind::kLift;  // a lift before the tip's end
  CHECK_THAT(Violation(pick, "steps"), Contains("tip or regrasp"));
  Plan place = Fixture(kFixtures[1]);
  place.task = Task::kPick;  // a place's steps called a pick
  CHECK_THAT(Violation(place, "steps"), Contains("step 0 is a touchdown"));
}

TEST_CASE("steps: waypoints run through every step in order, never back in time, nothing moving in no time", "[verify]") {
  Plan plan = Fixture(kFixtures[0]);
  std::reverse(plan.waypoints.begin(), plan.waypoints.end());
  Violation(plan, "steps");
  plan = Fixture(kFixtures[0]);
  std::swap(plan.waypoints[5].t, plan.waypoints[6].t);
  CHECK_THAT(Violation(plan, "steps"), Contains("waypoint 6: rule steps: t "));  // before waypoint 5
  // The same time: a repeat of the waypoint (as at a step boundary) passes, a motion does not.
  plan = Fixture(kFixtures[0]);
  plan.waypoints[6].t = plan.waypoints[5].t;
  CHECK_THAT(Violation(plan, "steps"), Contains("waypoint 6: rule steps: moves "));
  plan = Fixture(kFixtures[0]);
  plan.waypoints.insert(plan.waypoints.begin() + 6, plan.waypoints[5]);
  CHECK(VerifyPlan(plan).valid);
  plan.waypoints[6].fingers[0].y() += 2e-6;
  CHECK_THAT(Violation(plan, "steps"), Contains("at the same t"));
  plan = Fixture(kFixtures[0]);
  plan.waypoints.resize(1);
  CHECK_THAT(Violation(plan, "steps"), Contains("1 waypoints, not >= 2"));
  // A step with no waypoints in the middle: a second copy of step 1.
  plan = Fixture(kFixtures[0]);
  plan.steps.insert(plan.steps.begin() + 1, plan.steps[1]);
  for (Waypoint& w : plan.waypoints) w.step += w.step >= 1 ? 1 : 0;
  CHECK_THAT(Violation(plan, "steps"), Contains("none without waypoints"));
  // ... and at the end: the lift's waypoints dropped.
  plan = Fixture(kFixtures[0]);
  const int lift = static_cast<int>(plan.steps.size()) - 1;
  while (plan.waypoints.back().step == lift) plan.waypoints.pop_back();
  CHECK_THAT(Violation(plan, "steps"), Contains("has no waypoints"));
}

TEST_CASE("plan: numbers outside their physical range", "[verify]") {
  Plan plan = Fixture(kFixtures[0]);
  plan.delta = 0.0;
  CHECK_THAT(Violation(plan, "plan"), Contains("delta 0 is outside"));
  plan = Fixture(kFixtures[0]);
  plan.gravity = 0.0;
  CHECK_THAT(Violation(plan, "plan"), Contains("gravity 0 is outside"));
  plan = Fixture(kFixtures[0]);
  plan.mass = 1e308;
  CHECK_THAT(Violation(plan, "plan"), Contains("mass 1e+308"));
  plan = Fixture(kFixtures[0]);
  plan.waypoints.back().t = 1e4;
  CHECK_THAT(Violation(plan, "plan"), Contains("t 10000 is outside"));
  plan = Fixture(kFixtures[0]);
  plan.waypoints[3].fingers[1].x() = 1e300;
  CHECK_THAT(Violation(plan, "plan"), Contains("waypoint 3: rule plan: a finger"));
}

// Mutations of real plans; those VerifyPlan accepts must render, time and replay.
std::vector<std::pair<std::string, Plan>> Mutants(const Plan& base) {
  std::vector<std::pair<std::string, Plan>> out;
  const auto add = [&](const std::string& what, const auto& change) {
    Plan p = base;
    change(p);
    out.emplace_back(what, std::move(p));
  };
  add("as made", [](Plan&) {});
  add("slower x7", [](Plan& p) { for (Waypoint& w : p.waypoints) w.t *= 7.0; });
  add("moved 1 m right", [](Plan& p) {
    for (PlanStep& s : p.steps) s.pole.x() += 1.0;
    for (Waypoint& w : p.waypoints) {
      w.object_pose.x() += 1.0;
      for (Vec2& f : w.fingers) f.x() += 1.0;
      for (PlanContact& c : w.contacts) c.point.x() += 1.0;
    }
  });
  add("heavier, stickier, lighter gravity", [](Plan& p) {
    p.mass *= 3.0;
    p.mu_ground = p.mu_finger = 2.0;
    p.gravity = 1.62;
    p.finger_radius = limits::kFingerRadius.lo;
  });
  add("a name of control characters", [](Plan& p) { p.object_name = "\x1b[2J\x07"; });
  add("cut short", [](Plan& p) { p.waypoints.resize(p.waypoints.size() / 2); });
  add("one waypoint faster", [](Plan& p) { p.waypoints[1].t = 0.5 * (p.waypoints[0].t + p.waypoints[1].t); });
  add("no friction", [](Plan& p) { p.mu_ground = p.mu_finger = 0.0; });
  add("mass at the lower limit", [](Plan& p) { p.mass = limits::kMass.lo; });
  return out;
}

TEST_CASE("property: a plan VerifyPlan accepts renders, times and replays", "[verify][property]") {
  int accepted = 0, rejected = 0;
  for (const char* name : kFixtures) {
    for (const auto& [what, plan] : Mutants(Fixture(name))) {
      INFO(name << ", " << what);
      const VerifyReport report = VerifyPlan(plan);
      if (!report.valid) {
        ++rejected;
        continue;
      }
      ++accepted;
      const std::string svg = RenderStoryboardSvg(plan);
      CHECK(svg.find("nan") == std::string::npos);
      CHECK(svg.find("inf") == std::string::npos);
      CHECK_NOTHROW(RenderAnimatedSvg(plan));
      PlanTrajectory timed;
      REQUIRE_NOTHROW(timed = TimePlan(plan, EndEffectorLimits{}, std::nullopt));
      CHECK(timed.ok);
      CHECK_NOTHROW(SimulatePlan(plan));
    }
  }
  // Both kinds occur: the property is exercised, and some mutations are caught.
  CHECK(accepted >= 10);
  CHECK(rejected >= 3);
}

}  // namespace
}  // namespace tippick
