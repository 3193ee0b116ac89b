#include "tippick/planning/analytic_planner.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "planning/planner_test_util.h"
#include "tippick/errors.h"
#include "tippick/io/object_file.h"
#include "tippick/io/plan_file.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/grip_force.h"
#include "tippick/planning/collision.h"
#include "tippick/planning/verify.h"

namespace tippick {
namespace {

using test::HeldHeights;
using test::LowestHeld;
using test::MakeObject;
using test::LiftGripForce;
using test::MakeProblem;

// The plan as another tool would see it: written, read back, verified from the file.
VerifyReport VerifyRoundTrip(const Plan& plan) {
  return VerifyPlan(ParsePlanJson(PlanToJson(plan), "plan.json"));
}

int CountSteps(const Plan& plan, StepKind kind) {
  int n = 0;
  for (const PlanStep& s : plan.steps) n += s.kind == kind;
  return n;
}

// The beverage container of the paper: a trapezoid 70 mm at the base, 58 mm at the top.
ObjectModel Container() {
  return MakeObject("container", {{-0.035, 0}, {0.035, 0}, {0.029, 0.125}, {-0.029, 0.125}}, 0.19);
}

TEST_CASE("the beverage container: tip, regrasp, lift; dense and verified", "[planner]") {
  const Plan plan = PlanAnalytic(MakeProblem(Container(), 0.06));
  REQUIRE(plan.status == PlanStatus::kSolved);
  CHECK(plan.steps.front().kind == StepKind::kApproach);
  CHECK(plan.steps.back().kind == StepKind::kLift);
  CHECK(CountSteps(plan, StepKind::kTip) >= 1);
  const VerifyReport report = VerifyRoundTrip(plan);
  INFO(report.violation);
  CHECK(report.valid);
  // Density: at most 1 degree and 2 mm between waypoints (the planner's own bound).
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    const Waypoint& a = plan.waypoints[k - 1];
    const Waypoint& b = plan.waypoints[k];
    CHECK(std::abs(b.object_pose.z() - a.object_pose.z()) <= M_PI / 180 + 1e-12);
    for (int f = 0; f < 2; ++f) CHECK((b.fingers[f] - a.fingers[f]).norm() <= 0.002 + 1e-12);
  }
  // Ends lifted by the default 20 mm: the lowest vertex 0.020 m up once the container,
  // held across its narrow end, turns in the hold by gravity's moment over the
  // default 2 N m/rad; higher as held.
  const Waypoint& last = plan.waypoints.back();
  const Vec2 grasp = 0.5 * (last.fingers[0] + last.fingers[1]);
  const HeldHeights lowest = LowestHeld(plan, last.object_pose, grasp, GripperSpec{}.hold_stiffness);
  CHECK(lowest.turned == Approx(0.020).margin(1e-9));
  CHECK(lowest.held > 0.020 + 0.002);
  // Tipping about a pole on the pivot: the pivot vertex stays put while it tips.
  for (const Waypoint& w : plan.waypoints) {
    const PlanStep& step = plan.steps[static_cast<std::size_t>(w.step)];
    if (step.kind != StepKind::kTip) continue;
    const Vec2 pivot = ToWorld(w.object_pose, plan.polygon[static_cast<std::size_t>(step.pivot)]);
    CHECK((pivot - step.pole).norm() < 1e-9);
  }
}

TEST_CASE("a rigid hold lifts the container by exactly the lift height", "[planner]") {
  PlanningProblem problem = MakeProblem(Container(), 0.06);
  problem.gripper.hold_stiffness = INFINITY;
  const Plan plan = PlanAnalytic(problem);
  REQUIRE(plan.status == PlanStatus::kSolved);
  const Waypoint& last = plan.waypoints.back();
  const HeldHeights lowest = LowestHeld(plan, last.object_pose, 0.5 * (last.fingers[0] + last.fingers[1]), INFINITY);
  CHECK(lowest.held == Approx(0.020).margin(1e-9));
  CHECK(lowest.turned == lowest.held);
}

// A bar of length L lying level, held at its left end with its CoM at its middle:
// gravity's moment W L / 2 turns it clockwise by W L / (2 K), which lowers the far
// end by L sin(W L / (2 K)).
TEST_CASE("LiftRise: a bar held at one end rises by the lift height plus its far end's sag", "[planner]") {
  const double L = 0.2, W = 2.0, K = 2.0, h = 0.02;
  const std::vector<Vec2> bar{{0.0, 0.0}, {L, 0.0}, {L, 0.01}, {0.0, 0.01}};
  const Vec2 grasp(0.0, 0.005), com(L / 2, 0.005);
  // The far bottom corner, (L, -0.005) from the grasp, turned clockwise by a.
  const double a = W * L / (2 * K);
  CHECK(LiftRise(bar, grasp, com, W, h, K) == Approx(h + L * std::sin(a) + 0.005 * std::cos(a) - 0.005).margin(1e-15));
  CHECK(LiftRise(bar, grasp, com, W, h, INFINITY) == Approx(h).margin(1e-15));
  // Held at the CoM: no moment, no sag; raised from 30 mm up it rises by h - 0.03.
  std::vector<Vec2> up = bar;
  for (Vec2& v : up) v.y() += 0.03;
  CHECK(LiftRise(up, com + Vec2(0, 0.03), com + Vec2(0, 0.03), W, h, K) == Approx(h - 0.03).margin(1e-15));
  // Mirrored (held at the right end): the same rise.
  CHECK(LiftRise(bar, Vec2(L, 0.005), com, W, h, K) == Approx(LiftRise(bar, grasp, com, W, h, K)).margin(1e-15));
}

// The milk carton's tip stands finger 2 off (the gripper turned about finger 1), where
// it is farther from the pivot than its contact: the increments keep that finger, too,
// within 2 mm (it moved 2.028 mm per waypoint when only the contacts counted).
TEST_CASE("an idle finger standing off moves at most 2 mm between waypoints", "[planner][standoff]") {
  const SurfaceTable surfaces = BundledSurfaces();
  const ObjectModel carton =
      ReadObjectFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/objects/milk_carton.yaml", surfaces);
  const Plan plan = PlanAnalytic(MakeProblem(carton, 0.0705, surfaces.at("rubber"), carton.mu_finger.value_or(0.5)));
  REQUIRE(plan.status == PlanStatus::kSolved);
  int standing_off = 0;
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    const Waypoint& a = plan.waypoints[k - 1];
    const Waypoint& b = plan.waypoints[k];
    INFO("waypoint " << k);
    CHECK(std::abs(b.object_pose.z() - a.object_pose.z()) <= M_PI / 180 + 1e-12);
    CHECK((b.object_pose.head<2>() - a.object_pose.head<2>()).norm() <= 0.002 + 1e-12);
    for (int f = 0; f < 2; ++f) CHECK((b.fingers[f] - a.fingers[f]).norm() <= 0.002 + 1e-12);
    standing_off += plan.steps[static_cast<std::size_t>(b.step)].kind == StepKind::kTip && b.contacts.size() == 2;
  }
  CHECK(standing_off > 10);  // ground and one finger at these tip waypoints
}

// Signed distance of a world point from the object at a waypoint: < 0 inside.
double DistanceFromObject(const Plan& plan, const Waypoint& w, const Vec2& p_W) {
  const Polygon polygon(plan.polygon);
  const Vec2 p_B = Rotate(-w.object_pose.z(), Vec2(p_W - w.object_pose.head<2>()));
  const double d = polygon.BoundaryDistance(p_B);
  return polygon.ContainsStrictly(p_B, 0.0) ? -d : d;
}

bool Lists(const Waypoint& w, Body with) {
  for (const PlanContact& c : w.contacts)
    if (c.with == with) return true;
  return false;
}

TEST_CASE("while tipping, the finger the object does not need stands off its face", "[planner][standoff]") {
  // The milk carton: parallel faces 70 mm apart, fingers 70.5 mm apart, so a pair on
  // both faces sits on a chord and would wedge the carton between them.
  const ObjectModel carton =
      MakeObject("carton", {{0, 0}, {0.07, 0}, {0.07, 0.195}, {0.035, 0.23}, {0, 0.195}}, 0.08);
  AnalyticPlannerOptions options;
  AnalyticPlanInfo info;
  const Plan plan = PlanAnalytic(MakeProblem(carton, 0.0705), options, &info);
  REQUIRE(plan.status == PlanStatus::kSolved);
  REQUIRE(info.squeeze_free);
  CHECK(VerifyRoundTrip(plan).valid);
  int standing_off = 0, tip_waypoints = 0;
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k) {
    const Waypoint& w = plan.waypoints[k];
    const StepKind kind = plan.steps[static_cast<std::size_t>(w.step)].kind;
    if (kind != StepKind::kTip && kind != StepKind::kApproach) continue;
    ++tip_waypoints;
    for (int f = 0; f < 2; ++f) {
      const Body name = FingerBody(f);
      if (Lists(w, name)) continue;
      // Off the object (measured here by the polygon's own distance) by one to two
      // clearances whenever the object has turned since the last waypoint (less only
      // while the gripper turns it off or back with the object still), and the other
      // finger holds it.
      ++standing_off;
      const double gap = DistanceFromObject(plan, w, w.fingers[static_cast<std::size_t>(f)]);
      CHECK(gap > 0.0);
      CHECK(gap <= 2 * options.tip_clearance * (1 + 1e-9));
      const bool turned = k > 0 && std::abs(w.object_pose.z() - plan.waypoints[k - 1].object_pose.z()) > 1e-12;
      if (turned) CHECK(gap >= options.tip_clearance * (1 - 1e-9));
      CHECK(Lists(w, FingerBody(1 - f)));
    }
    // The object never turns while both fingers touch it.
    if (k > 0 && Lists(w, Body::kFinger1) && Lists(w, Body::kFinger2)) {
      const Waypoint& before = plan.waypoints[k - 1];
      if (Lists(before, Body::kFinger1) && Lists(before, Body::kFinger2)) {
        CHECK(std::abs(w.object_pose.z() - before.object_pose.z()) < 1e-12);
      }
    }
  }
  CHECK(standing_off > tip_waypoints * 3 / 4);

  // With no clearance both fingers stay on the object while it tips, as in the paper.
  options.tip_clearance = 0.0;
  const Plan touching = PlanAnalytic(MakeProblem(carton, 0.0705), options);
  REQUIRE(touching.status == PlanStatus::kSolved);
  for (const Waypoint& w : touching.waypoints) {
    const StepKind kind = touching.steps[static_cast<std::size_t>(w.step)].kind;
    if (kind == StepKind::kTip || kind == StepKind::kApproach) CHECK((Lists(w, Body::kFinger1) && Lists(w, Body::kFinger2)));
  }
}

TEST_CASE("where no squeeze-free plan stands the idle finger off, one with both fingers on comes first",
          "[planner][standoff]") {
  // The held-out hexagonal prism (across flats 34.6 mm) at 35 mm: with the standoff
  // the procedure finds only the paper's model; with both fingers on the prism while
  // it tips, a squeeze-free plan. The planner takes that before the paper's model.
  const ObjectModel prism =
      ReadObjectFile(std::string(TIPPICK_TEST_DATA_DIR) + "/objects/hex_prism_mm.yaml", BundledSurfaces());
  const PlanningProblem problem = MakeProblem(prism, 0.035, 0.6, 0.5);
  AnalyticPlannerOptions touching_options;
  touching_options.tip_clearance = 0.0;
  AnalyticPlanInfo touching_info, info;
  Plan touching = PlanAnalytic(problem, touching_options, &touching_info);
  REQUIRE(touching.status == PlanStatus::kSolved);
  REQUIRE(touching_info.squeeze_free);
  Plan plan = PlanAnalytic(problem, {}, &info);  // the default standoff, 0.2 mm
  REQUIRE(plan.status == PlanStatus::kSolved);
  CHECK(info.squeeze_free);
  CHECK(VerifyRoundTrip(plan).valid);
  touching.planning_time_s = plan.planning_time_s = 0.0;
  CHECK(PlanToJson(plan) == PlanToJson(touching));
}

TEST_CASE("same problem, same plan file byte for byte (timing aside)", "[planner]") {
  Plan a = PlanAnalytic(MakeProblem(Container(), 0.06));
  Plan b = PlanAnalytic(MakeProblem(Container(), 0.06));
  a.planning_time_s = b.planning_time_s = 0.0;
  CHECK(PlanToJson(a) == PlanToJson(b));
}

TEST_CASE("placing is the pick reversed and verifies as a place", "[planner]") {
  PlanningProblem problem = MakeProblem(Container(), 0.06);
  problem.task = Task::kPlace;
  const Plan plan = PlanAnalytic(problem);
  REQUIRE(plan.status == PlanStatus::kSolved);
  CHECK(plan.steps.front().kind == StepKind::kTouchdown);
  CHECK(plan.steps.back().kind == StepKind::kRelease);
  for (const PlanContact& c : plan.waypoints.back().contacts) CHECK(c.with == Body::kGround);
  const VerifyReport report = VerifyRoundTrip(plan);
  INFO(report.violation);
  CHECK(report.valid);
}

TEST_CASE("no antipodal pair at this delta: infeasible, with the reason", "[planner]") {
  // 70 mm wide and 125 mm tall: 0.2 m is longer than the diagonal (0.143 m).
  const Plan plan = PlanAnalytic(MakeProblem(Container(), 0.2));
  CHECK(plan.status == PlanStatus::kInfeasible);
  CHECK(plan.waypoints.empty());
  CHECK_THAT(plan.reason, Catch::Matchers::Contains("no antipodal contact pair"));
}

TEST_CASE("a square block tips in either direction and picks", "[planner]") {
  const ObjectModel square = MakeObject("square", {{0, 0}, {0.05, 0}, {0.05, 0.05}, {0, 0.05}}, 0.1);
  // Parallel faces 50 mm apart: antipodal for delta in [0.05, 0.05 * sqrt(1 + 0.5^2)].
  // (At 52 mm the clockwise plan's finger line crosses the CoM and the gripper body,
  // modelled on the side away from the CoM at each waypoint, swaps sides and hits the
  // ground; clockwise alone then plans only in the paper's model. docs/planner.md.)
  const Plan plan = PlanAnalytic(MakeProblem(square, 0.051));
  REQUIRE(plan.status == PlanStatus::kSolved);
  CHECK(VerifyRoundTrip(plan).valid);
  AnalyticPlannerOptions cw_only;
  cw_only.try_ccw = false;
  const Plan cw = PlanAnalytic(MakeProblem(square, 0.051), cw_only);
  REQUIRE(cw.status == PlanStatus::kSolved);
  CHECK(cw.steps[1].direction == TurnDirection::kCw);
  CHECK(VerifyRoundTrip(cw).valid);
  // A square is its own mirror image: the CW plan tips the other way by the same angle.
  CHECK(cw.waypoints.back().object_pose.z() < 0.0);
}

TEST_CASE("a thin tall object (a DVD case on its edge) picks with fingers 15 mm apart",
          "[planner]") {
  const ObjectModel dvd = MakeObject("dvd", {{0, 0}, {0.014, 0}, {0.014, 0.135}, {0, 0.135}}, 0.075);
  const Plan plan = PlanAnalytic(MakeProblem(dvd, 0.015));
  REQUIRE(plan.status == PlanStatus::kSolved);
  CHECK(VerifyRoundTrip(plan).valid);
}

TEST_CASE("concave object (an I-shaped spool) plans and verifies", "[planner]") {
  const ObjectModel spool = MakeObject(
      "spool", {{-0.032, 0}, {0.032, 0}, {0.032, 0.01}, {0.028, 0.01}, {0.028, 0.08}, {0.032, 0.08},
                {0.032, 0.09}, {-0.032, 0.09}, {-0.032, 0.08}, {-0.028, 0.08}, {-0.028, 0.01}, {-0.032, 0.01}},
      0.074);
  const Plan plan = PlanAnalytic(MakeProblem(spool, 0.06));
  INFO(plan.reason);
  REQUIRE(plan.status == PlanStatus::kSolved);
  CHECK(VerifyRoundTrip(plan).valid);
}

TEST_CASE("a CoM override changes the plan and is respected", "[planner]") {
  const Vec2 low_com(0.0, 0.03);  // much lower than the area centroid (y = 0.061)
  const ObjectModel heavy_base =
      MakeObject("weighted", {{-0.035, 0}, {0.035, 0}, {0.029, 0.125}, {-0.029, 0.125}}, 0.24, &low_com);
  const Plan plan = PlanAnalytic(MakeProblem(heavy_base, 0.06));
  REQUIRE(plan.status == PlanStatus::kSolved);
  CHECK(plan.com == low_com);
  CHECK(VerifyRoundTrip(plan).valid);
  // The CoM crosses above the pivot later for a lower CoM: at atan(0.035 / 0.03) = 49.4 deg
  // of tipping instead of atan(0.035 / 0.0586) = 30.8 deg. Find the crossing in the plan.
  double crossing = NAN;
  for (const Waypoint& w : plan.waypoints) {
    const PlanStep& step = plan.steps[static_cast<std::size_t>(w.step)];
    if (step.kind == StepKind::kTip && ToWorld(w.object_pose, plan.com).x() < step.pole.x()) {
      crossing = w.object_pose.z();
      break;
    }
  }
  CHECK(crossing == Approx(std::atan(0.035 / 0.03)).margin(M_PI / 180));
}

TEST_CASE("CoM right above a vertex of the resting edge: that edge is not a start", "[planner]") {
  // Right triangle resting on its base with the CoM given right above the corner.
  const Vec2 com(0.0, 0.02);
  const ObjectModel tri = MakeObject("tri", {{0, 0}, {0.06, 0}, {0, 0.08}}, 0.1, &com);
  PlanningProblem problem = MakeProblem(tri, 0.05);
  problem.rest_edge = 0;
  CHECK_THROWS_AS(PlanAnalytic(problem), InputError);
}

TEST_CASE("a grip force bound keeps lifts that need more force between the fingers out", "[planner][grip]") {
  const PlanningProblem free_problem = MakeProblem(Container(), 0.06);
  Plan free = PlanAnalytic(free_problem);
  REQUIRE(free.status == PlanStatus::kSolved);
  free.planning_time_s = 0.0;
  const double needed = LiftGripForce(free);
  REQUIRE(needed > 0);
  const double weight = free.mass * free.gravity;
  CHECK(needed > 2 * weight);  // the container's lift is a cantilever
  // A bound just above what the plan needs changes nothing, byte for byte.
  PlanningProblem loose = free_problem;
  loose.gripper.max_grip_force = needed * 1.01;
  Plan same = PlanAnalytic(loose);
  same.planning_time_s = 0.0;
  CHECK(PlanToJson(same) == PlanToJson(free));
  // Below it, the plan lifts elsewhere within the bound, or there is none.
  for (const double fraction : {0.9, 0.5, 0.2}) {
    PlanningProblem tight = free_problem;
    tight.gripper.max_grip_force = needed * fraction;
    const Plan bounded = PlanAnalytic(tight);
    INFO("bound " << tight.gripper.max_grip_force << " N");
    if (bounded.status == PlanStatus::kSolved) {
      CHECK(LiftGripForce(bounded) <= tight.gripper.max_grip_force * (1 + 1e-9));
      CHECK(VerifyRoundTrip(bounded).valid);
    } else {
      CHECK(bounded.status == PlanStatus::kInfeasible);
      CHECK_FALSE(bounded.reason.empty());
    }
  }
  PlanningProblem bad = free_problem;
  bad.gripper.max_grip_force = 0.0;
  CHECK_THROWS_AS(PlanAnalytic(bad), InputError);
}

// The lifted waypoints' forces when finger 2 only pushes (no friction), the lift model
// of the planners: min total normal force by CGAL's exact LP; +infinity when nothing
// balances (finger 2's push then has no lever about finger 1).
double LiftForceFinger2Frictionless(const Plan& plan) {
  double worst = 0;
  for (const Waypoint& w : plan.waypoints) {
    if (plan.steps[static_cast<std::size_t>(w.step)].kind != StepKind::kLift) continue;
    std::vector<Contact> fingers;
    for (const PlanContact& c : w.contacts) {
      if (c.with == Body::kFinger1) fingers.push_back(Contact{c.point, c.normal, plan.mu_finger});
    }
    for (const PlanContact& c : w.contacts) {
      if (c.with == Body::kFinger2) fingers.push_back(Contact{c.point, c.normal, 0.0});
    }
    REQUIRE(fingers.size() == 2);
    worst = std::max(worst, MinimumNormalForceLP(fingers, {true, true}, plan.mass, ToWorld(w.object_pose, plan.com),
                                                 plan.gravity));
  }
  return worst;
}

TEST_CASE("fingers straight across parallel faces give the push no lever: not a squeeze-free lift",
          "[planner][lever]") {
  // A bottle with a 40 mm cap (the bundled water bottle's outline). With delta the
  // cap's width, the fingers sit straight across it; the planned points are a fraction
  // of a nanometre apart along the faces. Finger 2's push then cannot balance the body
  // hanging 100 mm beyond, whatever force it has; the lift holds only by squeezing.
  const ObjectModel bottle = MakeObject("bottle", {{0, 0}, {0.07, 0}, {0.07, 0.165}, {0.055, 0.19}, {0.055, 0.215},
                                                   {0.015, 0.215}, {0.015, 0.19}, {0, 0.165}},
                                        0.19);
  // Squeeze-free plans only, by default: none at the cap's width.
  const Plan refused = PlanAnalytic(MakeProblem(bottle, 0.04, 0.6));
  CHECK(refused.status == PlanStatus::kInfeasible);
  CHECK_FALSE(refused.reason.empty());
  AnalyticPlannerOptions paper;
  paper.allow_squeeze = true;
  AnalyticPlanInfo across_info;
  const Plan across = PlanAnalytic(MakeProblem(bottle, 0.04, 0.6), paper, &across_info);
  REQUIRE(across.status == PlanStatus::kSolved);
  CHECK_FALSE(across_info.squeeze_free);  // the paper's model, and `tippick plan` says so
  CHECK(VerifyRoundTrip(across).valid);
  // Half a millimetre wider, the fingers sit on a chord 9 degrees off the faces'
  // normal: a lever of 6 mm, and the exact LP finds finite forces.
  AnalyticPlanInfo chord_info;
  const Plan chord = PlanAnalytic(MakeProblem(bottle, 0.0405, 0.6), {}, &chord_info);
  REQUIRE(chord.status == PlanStatus::kSolved);
  CHECK(chord_info.squeeze_free);
  CHECK(VerifyRoundTrip(chord).valid);
  const double weight = chord.mass * chord.gravity;
  const double force = LiftForceFinger2Frictionless(chord);
  CHECK(std::isfinite(force));
  CHECK(force < 100 * weight);
}

TEST_CASE("friction too low for the grasp: infeasible, never a wrong plan", "[planner]") {
  // With frictionless fingers parallel faces admit antipodal pairs only straight across.
  const Plan plan = PlanAnalytic(MakeProblem(Container(), 0.06, 0.9, 0.0));
  CHECK(plan.status == PlanStatus::kInfeasible);
  CHECK_FALSE(plan.reason.empty());
}

TEST_CASE("invalid problems are rejected", "[planner]") {
  CHECK_THROWS_AS(PlanAnalytic(MakeProblem(Container(), -0.06)), InputError);
  CHECK_THROWS_AS(PlanAnalytic(MakeProblem(Container(), 0.06, -1.0)), InputError);
  CHECK_THROWS_AS(PlanAnalytic(MakeProblem(Container(), NAN)), InputError);
}

TEST_CASE("every bundled object but the ABS cone picks and places squeeze-free at some finger distance",
          "[planner][data]") {
  const SurfaceTable surfaces = BundledSurfaces();
  const char* names[] = {"aluminium_8020", "aluminum_foil_carton", "beverage_container",
                         "beverage_container_25ml", "beverage_container_50ml", "bottle_brush",
                         "conic_glass_container", "cylinder", "dvd", "index_cards", "metal_bar",
                         "milk_carton", "oil_can", "pasta_carton", "pencil_case", "potato_chip_carton",
                         "sip_cup", "soap_container", "water_bottle", "wool_spool"};
  for (const char* name : names) {
    const ObjectModel object =
        ReadObjectFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/objects/" + name + ".yaml", surfaces);
    int solved = 0, tried = 0;
    for (int mm10 = 100; mm10 <= 1500 && solved == 0; mm10 += 5) {  // 10 mm .. 150 mm, 0.5 mm steps
      const double delta = mm10 * 1e-4;
      if (FindAntipodalPairs(object.polygon, delta, 0.5).empty()) continue;
      ++tried;
      PlanningProblem problem = MakeProblem(object, delta, object.mu_ground.value_or(0.6), 0.5);
      const Plan pick = PlanAnalytic(problem);
      if (pick.status != PlanStatus::kSolved) continue;
      problem.task = Task::kPlace;
      const Plan place = PlanAnalytic(problem);
      INFO(name << " delta " << delta);
      REQUIRE(place.status == PlanStatus::kSolved);
      CHECK(VerifyRoundTrip(pick).valid);
      CHECK(VerifyRoundTrip(place).valid);
      ++solved;
    }
    INFO(name << ": " << tried << " finger distances with antipodal pairs tried");
    CHECK(solved == 1);
  }
}

TEST_CASE("the ABS cone plans only in the paper's model, and only when that is allowed", "[planner][data]") {
  // Its sides are 25 degrees off its axis, inside the fingers' 26.6 degree friction
  // angle: no finger distance plans it squeeze-free (docs/simulation.md). At the suite's
  // 34.5 mm the default planner says so; allowed, it plans the paper's squeezing lift.
  const SurfaceTable surfaces = BundledSurfaces();
  const ObjectModel cone =
      ReadObjectFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/objects/abs_cone.yaml", surfaces);
  PlanningProblem problem = MakeProblem(cone, 0.0345, surfaces.at("carpet"), cone.mu_finger.value_or(0.5));
  const Plan refused = PlanAnalytic(problem);
  CHECK(refused.status == PlanStatus::kInfeasible);
  CHECK(refused.waypoints.empty());
  AnalyticPlannerOptions paper;
  paper.allow_squeeze = true;
  AnalyticPlanInfo info;
  const Plan squeezing = PlanAnalytic(problem, paper, &info);
  REQUIRE(squeezing.status == PlanStatus::kSolved);
  CHECK_FALSE(info.squeeze_free);
  CHECK(VerifyRoundTrip(squeezing).valid);  // the plan format's rules cannot tell
}

}  // namespace
}  // namespace tippick

namespace tippick {
namespace {

Scene WallAt(double x_low, double x_high) {
  return Scene{0.0, {Obstacle{"wall", Polygon({{x_low, 0}, {x_high, 0}, {x_high, 0.3}, {x_low, 0.3}})}}};
}

TEST_CASE("a wall on one side: the planner tips the other way, clear of it", "[planner][scene]") {
  PlanningProblem problem = test::MakeProblem(Container(), 0.06);
  problem.scene = WallAt(-0.08, -0.07);  // 35 mm left of the container's base
  const Plan left = PlanAnalytic(problem);
  REQUIRE(left.status == PlanStatus::kSolved);
  for (const PlanStep& s : left.steps) {
    if (s.kind == StepKind::kTip) CHECK(s.direction == TurnDirection::kCw);
  }
  const CollisionWorld world(problem.scene);
  for (const Waypoint& w : left.waypoints) CHECK_FALSE(world.WaypointCollides(left, w, GripperGeometry{}));
  problem.scene = WallAt(0.07, 0.08);
  const Plan right = PlanAnalytic(problem);
  REQUIRE(right.status == PlanStatus::kSolved);
  for (const PlanStep& s : right.steps) {
    if (s.kind == StepKind::kTip) CHECK(s.direction == TurnDirection::kCcw);
  }
}

TEST_CASE("walls close on both sides: infeasible, naming the obstacle", "[planner][scene]") {
  PlanningProblem problem = test::MakeProblem(Container(), 0.06);
  problem.scene = WallAt(-0.08, -0.07);
  problem.scene.obstacles.push_back(
      Obstacle{"right", Polygon({{0.07, 0}, {0.08, 0}, {0.08, 0.3}, {0.07, 0.3}})});
  const Plan plan = PlanAnalytic(problem);
  CHECK(plan.status == PlanStatus::kInfeasible);
  CHECK_THAT(plan.reason, Catch::Matchers::Contains("hits obstacle"));
}

TEST_CASE("an obstacle overlapping the start pose is bad input", "[planner][scene]") {
  PlanningProblem problem = test::MakeProblem(Container(), 0.06);
  problem.scene = WallAt(0.0, 0.01);
  CHECK_THROWS_AS(PlanAnalytic(problem), InputError);
}

}  // namespace
}  // namespace tippick
