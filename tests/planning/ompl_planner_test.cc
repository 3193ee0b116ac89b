#include "planning/hybrid_model.h"
#include "tippick/planning/ompl_planner.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <catch2/catch.hpp>

#include "planning/planner_test_util.h"
#include "tippick/errors.h"
#include "tippick/io/object_file.h"
#include "tippick/io/plan_file.h"
#include "tippick/planning/collision.h"
#include "tippick/planning/verify.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick {
namespace {

using test::MakeObject;
using test::LiftGripForce;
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
  REQUIRE(plan.status == PlanStatus::kSolved);
  const VerifyReport report = VerifyPlan(ParsePlanJson(PlanToJson(plan), "plan.json"));
  INFO(report.violation);
  CHECK(report.valid);
  const bool pick = problem.task == Task::kPick;
  CHECK(plan.steps.front().kind == (pick ? StepKind::kApproach : StepKind::kTouchdown));
  CHECK(plan.steps.back().kind == (pick ? StepKind::kLift : StepKind::kRelease));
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

TEST_CASE("OMPL: an idle finger standing off moves at most 2 mm between waypoints", "[ompl]") {
  // ompl:KPIECE1's pick of the bundled container on masking tape (seed 1) tips it with
  // the idle finger standing off, the gripper turned about the holder, so the idle
  // finger is farther from the pivot than its contact. With the tip increments bounded
  // at the contacts alone it moved 2.047 mm between two waypoints; CheckSolvedPlan
  // holds every finger to 2 mm.
  const SurfaceTable surfaces = BundledSurfaces();
  const ObjectModel object =
      ReadObjectFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/objects/beverage_container.yaml", surfaces);
  PlanningProblem problem(object, GripperSpec{0.059, 0.004});
  problem.mu_ground = surfaces.at("masking_tape");
  if (object.mu_finger) problem.mu_finger = *object.mu_finger;
  const Plan plan = PlanOmpl(problem, Options("KPIECE1", 1));
  CheckSolvedPlan(plan, problem);
  int standing_off = 0;  // tip waypoints listing one finger
  for (const Waypoint& w : plan.waypoints) {
    const int fingers = static_cast<int>(std::count_if(w.contacts.begin(), w.contacts.end(),
                                                       [](const PlanContact& c) { return c.with != Body::kGround; }));
    standing_off += plan.steps[static_cast<std::size_t>(w.step)].kind == StepKind::kTip && fingers == 1;
  }
  CHECK(standing_off > 10);
}

// The finger under the object at the end of the lift: its inward normal's angle from
// the vertical (the smaller of the two fingers'), rad.
double LiftTilt(const Plan& plan) {
  double best = INFINITY;
  for (const PlanContact& c : plan.waypoints.back().contacts) {
    if (c.with != Body::kGround) best = std::min(best, std::acos(std::clamp(c.normal.y(), -1.0, 1.0)));
  }
  return best;
}

TEST_CASE("OMPL: where a lift within half the friction cone is a few tips away, the plan lifts there", "[ompl]") {
  // The search takes the first lift it meets, often at the cone's edge (26.6 degrees
  // for mu 0.5), where the held container slips in the replay; the plan tips on to
  // where the under finger is within half the cone (13.3 degrees) of the vertical.
  const PlanningProblem problem = MakeProblem(Container(), 0.059);
  const double half_cone = 0.5 * std::atan(problem.mu_finger);
  for (const std::string& name : OmplPlannerNames()) {
    INFO(name);
    const Plan plan = PlanOmpl(problem, Options(name, 1));
    CheckSolvedPlan(plan, problem);
    CHECK(LiftTilt(plan) <= half_cone + 1e-9);
  }
}

TEST_CASE("OMPL: while the box tips, the finger it does not need stands off its face", "[ompl]") {
  // A 50 x 80 mm box, delta 52 mm: two fingers on a chord of its parallel sides.
  const PlanningProblem problem = MakeProblem(MakeObject("box", {{0, 0}, {0.05, 0}, {0.05, 0.08}, {0, 0.08}}, 0.1), 0.052);
  const HybridModelOptions model;
  for (const std::string& name : OmplPlannerNames()) {
    INFO(name);
    const Plan plan = PlanOmpl(problem, Options(name, 1));
    CheckSolvedPlan(plan, problem);
    int off = 0;
    for (const Waypoint& w : plan.waypoints) {
      if (plan.steps[static_cast<std::size_t>(w.step)].kind != StepKind::kTip) continue;
      bool on[2] = {false, false};
      for (const PlanContact& c : w.contacts) {
        if (c.with == Body::kFinger1) on[0] = true;
        if (c.with == Body::kFinger2) on[1] = true;
      }
      REQUIRE((on[0] || on[1]));
      for (int f = 0; f < 2; ++f) {
        if (on[f]) continue;
        ++off;
        // Off the box by at most 1.05 clearances (less while the gripper turns).
        const Polygon box = problem.object.polygon;
        const Vec2 p_B = Rotate(-w.object_pose.z(), Vec2(w.fingers[f] - w.object_pose.head<2>()));
        CHECK_FALSE(box.ContainsStrictly(p_B, 0.0));
        CHECK(box.BoundaryDistance(p_B) <= 1.05 * model.tip_clearance * (1 + 1e-9));
      }
    }
    CHECK(off > 0);
  }
}

TEST_CASE("OMPL: a PDST path joined at near-equal states is still written as a verified plan", "[ompl]") {
  // PDST takes states within float epsilon of each other for one, so its path for the
  // wool spool (seed 1) joins motions at states 2 nm apart in finger 1's arc length;
  // replayed from the start, a regrasp about finger 2 then fails by rounding. The plan
  // goes on from the path's own state there (and was an internal error before). That
  // path was searched without the swings' corner clearance (with it, PDST finds no
  // wool-spool plan in 20 s).
  const SurfaceTable surfaces = BundledSurfaces();
  const ObjectModel spool = ReadObjectFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/objects/wool_spool.yaml", surfaces);
  PlanningProblem problem(spool, GripperSpec{0.056, 0.004});
  problem.mu_ground = surfaces.at("rubber");
  problem.mu_finger = spool.mu_finger.value_or(0.5);
  problem.rest_edge = spool.rest_edge.value_or(-1);
  OmplPlannerOptions options = Options("PDST", 1);
  options.model.swing_clearance = 0.0;
  // This search takes about 19 s of one core here (the tip increments allow for the
  // idle finger's standoff); the limit is a budget (the search stops at its first plan), so it leaves room for a
  // slower or busier machine.
  options.time_limit = 90.0;
  const Plan plan = PlanOmpl(problem, options);
  CheckSolvedPlan(plan, problem);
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
  problem.task = Task::kPlace;
  const Plan plan = PlanOmpl(problem, Options("PDST", 3));
  CheckSolvedPlan(plan, problem);
  for (const PlanContact& c : plan.waypoints.back().contacts) CHECK(c.with == Body::kGround);
}

TEST_CASE("OMPL: with a grip force bound the plan lifts where the fingers need less", "[ompl][grip]") {
  // The steel bar of Table I (25.4 x 105 mm, 265 g) at the paper's 25.5 mm.
  const ObjectModel bar = MakeObject("metal_bar", {{0, 0}, {0.0254, 0}, {0.0254, 0.105}, {0, 0.105}}, 0.265);
  PlanningProblem problem = MakeProblem(bar, 0.0255);
  const Plan free = PlanOmpl(problem, Options("RRT", 1));
  CheckSolvedPlan(free, problem);
  const double needed = LiftGripForce(free);
  REQUIRE(needed > 0);
  problem.gripper.max_grip_force = 0.9 * needed;
  const Plan bounded = PlanOmpl(problem, Options("RRT", 1));
  CheckSolvedPlan(bounded, problem);
  CHECK(LiftGripForce(bounded) <= problem.gripper.max_grip_force * (1 + 1e-9));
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
  CHECK(plan.status == PlanStatus::kTimeout);
  CHECK(plan.waypoints.empty());
}

}  // namespace
}  // namespace tippick

// --- planning for the direct-drive arm ----------------------------------------------

namespace tippick {
namespace {

// 50 x 100 mm block (the bundled cylinder's section) and an arm like data/arms/dd_arm.yaml.
ObjectModel Block() { return MakeObject("block", {{-0.025, 0}, {0.025, 0}, {0.025, 0.1}, {-0.025, 0.1}}, 0.14); }

DdArm Arm(double theta1_min = 0.0, double theta1_max = M_PI) {
  DdArm arm;
  arm.link_a = 0.05;
  arm.base = ArmBasePlacement::kFirstTipPole;
  arm.theta1.min = theta1_min;
  arm.theta1.max = theta1_max;
  return arm;
}

// The arm's own kinematics (kinematics/dd_arm.h) and the trajectory module's joint
// fit, not the planner's model, judge the plan: every waypoint within reach, the
// joint path inside the limits, tips about the axis only, regrasps about finger 1.
void CheckArmPlan(const Plan& plan, const DdArm& arm) {
  REQUIRE(plan.status == PlanStatus::kSolved);
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, arm);
  INFO(timed.reason);
  REQUIRE(timed.ok);
  const Vec2 base = timed.arm.p_WB;
  for (const PlanStep& step : plan.steps) {
    if (step.kind == StepKind::kTip) CHECK((step.pole - base).norm() < 1e-9);
    if (step.kind == StepKind::kRegrasp) CHECK(step.about == Body::kFinger1);
  }
  for (const EndEffectorPose& pose : EndEffectorPath(plan)) {
    const DdArmIkResult ik = DdArmInverse(timed.arm, pose, Vec2(1.5, 0.0));
    CHECK(std::abs(ik.reach_error) <= arm.reach_tolerance);
  }
}

TEST_CASE("OMPL with an arm: plans the arm can execute, the lift along finger 1's circle", "[ompl][arm]") {
  PlanningProblem problem = MakeProblem(Block(), 0.0505);
  problem.arm = Arm();
  for (const char* name : {"RRT", "PDST"}) {
    const Plan plan = PlanOmpl(problem, Options(name, 1));
    INFO(name << ": " << plan.reason);
    CheckSolvedPlan(plan, problem);
    CheckArmPlan(plan, *problem.arm);
    // The lift is not straight up: finger 1 keeps link_a from the axis, so the
    // object moves sideways as it rises.
    const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, problem.arm);
    const Waypoint& top = plan.waypoints.back();
    std::size_t k = plan.waypoints.size() - 1;
    while (k > 0 && plan.steps[static_cast<std::size_t>(plan.waypoints[k - 1].step)].kind == StepKind::kLift) --k;
    const Waypoint& bottom = plan.waypoints[k - 1];
    CHECK(top.object_pose.y() - bottom.object_pose.y() > 0.009);
    CHECK(std::abs(top.object_pose.x() - bottom.object_pose.x()) > 1e-4);
    CHECK(std::abs((top.fingers[0] - timed.arm.p_WB).norm() - 0.05) < 1e-9);
  }
}

TEST_CASE("OMPL with an arm: joint limits choose the pole", "[ompl][arm]") {
  // Finger 1 can only sit on a side 50 mm above a bottom corner (theta1 = pi/2). A
  // counter-clockwise tip about the left corner raises theta1, a clockwise one about
  // the right corner lowers it: a range above pi/2 forbids the right pole, one below
  // it the left pole.
  PlanningProblem problem = MakeProblem(Block(), 0.0505);
  struct Case {
    double lo, hi;
    TurnDirection direction;
    double pole_x;
  };
  for (const Case& c : {Case{1.5, M_PI, TurnDirection::kCcw, -0.025}, Case{0.0, 1.64, TurnDirection::kCw, 0.025}}) {
    problem.arm = Arm(c.lo, c.hi);
    const Plan plan = PlanOmpl(problem, Options("RRT", 1));
    INFO(c.direction << ": " << plan.reason);
    CheckArmPlan(plan, *problem.arm);
    for (const PlanStep& step : plan.steps) {
      if (step.kind != StepKind::kTip) continue;
      CHECK(step.direction == c.direction);
      CHECK(step.pole.x() == Approx(c.pole_x).margin(1e-9));
    }
  }
  // A range that holds neither start leaves no grasp at all: said at once.
  problem.arm = Arm(0.0, 1.4);
  const Plan none = PlanOmpl(problem, Options("RRT", 1));
  CHECK(none.status == PlanStatus::kInfeasible);
  CHECK_THAT(none.reason, Catch::Contains("the arm can make no valid grasp"));
}

TEST_CASE("OMPL with an arm: the model's grasps are the arm's", "[ompl][arm]") {
  PlanningProblem problem = MakeProblem(Container(), 0.06);
  problem.arm = Arm();
  problem.arm->link_a = 0.07;
  const hybrid::Model model(problem);
  const std::vector<hybrid::State> starts = model.StartStates();
  const std::vector<hybrid::State> grasped = model.GraspedStartStates(starts);
  REQUIRE_FALSE(grasped.empty());
  for (const hybrid::State& s : grasped) {
    hybrid::Trace trace;
    REQUIRE(model.RecordApproach(s, &trace));
    const Waypoint& w = trace.waypoints.front();
    // Finger 1 is link_a from one end of the resting edge: a ground vertex.
    double nearest = INFINITY;
    for (const Vec2& v : problem.object.polygon.vertices()) {
      const Vec2 v_W = ToWorld(w.object_pose, v);
      if (std::abs(v_W.y()) < 1e-9) nearest = std::min(nearest, std::abs((w.fingers[0] - v_W).norm() - 0.07));
    }
    CHECK(nearest < 1e-9);
  }
  // A finger offset from the pin is not planned for.
  problem.arm->p_JF1_E = Vec2(0.0, 0.01);
  CHECK_THROWS_AS(hybrid::Model(problem), InputError);
}

}  // namespace
}  // namespace tippick
