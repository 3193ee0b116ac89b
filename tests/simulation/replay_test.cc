// Physics replay of planned picks and places: verified plans work noise-free, plans
// that cannot work fail with the right reason, and a replay is deterministic.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "simulation/simulation_test_util.h"
#include "tippick/geometry/polygon.h"
#include "tippick/io/plan_file.h"
#include "tippick/planning/ompl_planner.h"
#include "tippick/planning/verify.h"
#include "tippick/simulation/monte_carlo.h"
#include "tippick/simulation/physics.h"

namespace tippick {
namespace {

using test::BundledPlan;

Plan Container() { return BundledPlan("beverage_container", 0.059, "rubber"); }

void RequireSuccess(const SimulationResult& r) {
  INFO(FailureReasonName(r.reason) << ": " << r.message << " at t = " << r.failure_time);
  REQUIRE(r.success);
  CHECK(r.reason == FailureReason::kNone);
  CHECK(r.failure_time == -1.0);
}

// A verified plan of a bundled object by an OMPL planner, with the hybrid model's
// options `model`.
Plan OmplPlan(const std::string& planner, const std::string& object, double delta, const std::string& surface,
              Task task = Task::kPick, const HybridModelOptions& model = {}, std::uint64_t seed = 1) {
  OmplPlannerOptions options;
  options.planner = planner;
  options.seed = seed;
  options.time_limit = 20.0;  // generous: the search stops at its first plan
  options.model = model;
  Plan plan = PlanOmpl(test::BundledProblem(object, delta, surface, task), options);
  REQUIRE(plan.status == PlanStatus::kSolved);
  return plan;
}

// The hybrid model without the swings' corner clearance: searches whose plans some
// tests below take apart (their swings pass nearer the corners than the default).
HybridModelOptions NoCornerClearance() {
  HybridModelOptions model;
  model.swing_clearance = 0.0;
  return model;
}

// Without the force guards (landing_max_turn 0) the plan's object slips out of the
// grasp; with them it is picked, and the plan's wait shows in the simulated time.
// Open loop the plan fails, guarded it succeeds, waiting at a guard. Open loop is the
// guarded replay with no turn to spend (landing_max_turn 0), state for state.
void RequireGuardNeeded(const Plan& plan, SimulationSettings settings) {
  settings.guards = ReplayGuards::kOpenLoop;
  const SimulationResult blind = SimulatePlan(plan, settings);
  CHECK_FALSE(blind.success);
  CHECK(blind.reason == FailureReason::kSlippedOutOfGrasp);
  SimulationSettings no_budget = settings;
  no_budget.guards = ReplayGuards::kGuarded;
  no_budget.landing_max_turn = 0.0;
  CHECK(SimulatePlan(plan, no_budget).state_hash == blind.state_hash);
  settings.guards = ReplayGuards::kGuarded;
  const SimulationResult guarded = SimulatePlan(plan, settings);
  RequireSuccess(guarded);
  CHECK(guarded.sim_time > settings.settle_time + plan.waypoints.back().t + settings.hold_time);
}

TEST_CASE("noise-free verified picks and places of bundled objects succeed", "[simulation]") {
  struct Case {
    const char* object;
    double delta;
    const char* surface;
    Task task;
  };
  for (const Case c : {Case{"beverage_container", 0.059, "rubber", Task::kPick},
                       Case{"beverage_container", 0.059, "rubber", Task::kPlace},
                       Case{"oil_can", 0.0605, "rubber", Task::kPick},
                       Case{"bottle_brush", 0.051, "rubber", Task::kPick},
                       Case{"metal_bar", 0.0255, "rubber", Task::kPick},  // parallel faces, zero clearance
                       Case{"wool_spool", 0.056, "rubber", Task::kPick},
                       Case{"potato_chip_carton", 0.0605, "mdf", Task::kPlace},
                       // chords of parallel faces, the idle finger standing off
                       Case{"aluminium_8020", 0.0255, "rubber", Task::kPick},
                       Case{"cylinder", 0.0505, "rubber", Task::kPick},
                       Case{"pencil_case", 0.0405, "rubber", Task::kPick},
                       Case{"pasta_carton", 0.0755, "carpet", Task::kPick},
                       // cantilevers that sag on the compliant mount and hold
                       Case{"beverage_container_50ml", 0.059, "rubber", Task::kPick},
                       Case{"beverage_container_50ml", 0.059, "mdf", Task::kPlace},
                       // lifts by the cap, on a chord of its sides (8-11 degrees): 9-10 x
                       // the weight between the fingers, on the mount's 7.5 N m/rad
                       Case{"water_bottle", 0.0405, "carpet", Task::kPick},
                       Case{"soap_container", 0.0255, "carpet", Task::kPick}}) {
    INFO(c.object << " " << c.task << " on " << c.surface);
    const Plan plan = BundledPlan(c.object, c.delta, c.surface, c.task);
    const SimulationResult r = SimulatePlan(plan);
    RequireSuccess(r);
    CHECK(r.max_pivot_slip < 0.003);
    CHECK(r.max_grasp_slip < 0.003);
    if (c.task == Task::kPick) CHECK(r.final_height >= 0.005);
    CHECK(r.sim_time > plan.waypoints.back().t);
  }
}

TEST_CASE("a cap lift needs a mount that resists turning: the finger springs alone let it sag", "[simulation]") {
  // The water bottle hangs 100 mm beyond the fingers on its cap. The two 3 kN/m finger
  // springs, 48.4 mm apart, alone resist the gripper turning with 3.5 N m/rad; the
  // default mount with 7.5 (docs/simulation.md). Planned for a rigid hold, so that
  // the lift raises the bottle by only 20 mm.
  PlanningProblem problem = test::BundledProblem("water_bottle", 0.0405, "carpet");
  problem.gripper.hold_stiffness = INFINITY;
  const Plan plan = PlanAnalytic(problem);
  REQUIRE(plan.status == PlanStatus::kSolved);
  RequireSuccess(SimulatePlan(plan));
  SimulationSettings springs_alone;
  springs_alone.mount_rotation_stiffness = 0.0;
  const SimulationResult sagged = SimulatePlan(plan, springs_alone);
  CHECK_FALSE(sagged.success);
  CHECK(sagged.reason == FailureReason::kSlippedOutOfGrasp);
  CHECK(sagged.final_height < springs_alone.min_final_height);
}

TEST_CASE("a lift far from the CoM rises by the hold's sag: ompl:KPIECE1's aluminium 8020", "[simulation]") {
  // ompl:KPIECE1 (seed 3) tips the 237 mm bar and lifts it by one end, 107-108 mm
  // beyond the CoM, both when it plans for a rigid hold (the bar at -77 degrees) and for
  // the default 2 N m/rad (another plan, at 82 degrees). Planned rigid, the lift raises
  // the bar 18 mm, and as the bar turns in the hold its far end ends 3.7 mm up; planned
  // for the default, the lift allows for the turn, raises it 38.9 mm, and the bar ends
  // 23.9 mm up.
  double heights[2] = {0, 0};
  for (int rigid = 0; rigid < 2; ++rigid) {
    PlanningProblem problem = test::BundledProblem("aluminium_8020", 0.0255, "rubber");
    if (rigid) problem.gripper.hold_stiffness = INFINITY;
    OmplPlannerOptions options;
    options.planner = "KPIECE1";
    options.seed = 3;
    options.time_limit = 20.0;
    const Plan plan = PlanOmpl(problem, options);
    REQUIRE(plan.status == PlanStatus::kSolved);
    const SimulationResult r = SimulatePlan(plan);
    heights[rigid] = r.final_height;
    if (rigid) {
      CHECK_FALSE(r.success);
      CHECK(r.reason == FailureReason::kSlippedOutOfGrasp);
      CHECK(r.final_height < SimulationSettings{}.min_final_height);
    } else {
      RequireSuccess(r);
    }
    CHECK(r.max_grasp_slip < SimulationSettings{}.grasp_slip_limit);  // held, not slipping
  }
  INFO("final heights: default " << heights[0] << " m, rigid " << heights[1] << " m");
  CHECK(heights[0] > heights[1] + 0.015);
}

TEST_CASE("cartons on a chord: fingers that only slide drag their faces and wedge them; fingers fixed to the gripper tip them",
          "[simulation][standoff]") {
  // Parallel faces a little narrower than the fingers are apart: a rigid pair on both
  // faces sits on a chord 5 to 7 degrees off their normal. As the carton tips, fingers
  // that only slide (SimulationSettings::fingers_turn false) keep their orientation, so
  // each contact drags the finger's surface across the face by its radius times the
  // turn; the pair wedges the carton until it slides at the pivot (docs/simulation.md).
  // Fingers that turn with the gripper roll on the faces, and the carton tips with both
  // fingers on it or with the idle finger standing off, which slides the pivot less.
  struct Case {
    const char* object;
    double delta;
  };
  for (const Case c : {Case{"milk_carton", 0.0705}, Case{"potato_chip_carton", 0.0605}}) {
    INFO(c.object << " on rubber");
    AnalyticPlannerOptions touching;
    touching.tip_clearance = 0.0;
    const Plan both_on = BundledPlan(c.object, c.delta, "rubber", Task::kPick, touching);
    SimulationSettings sliding;
    sliding.fingers_turn = false;
    const SimulationResult dragged = SimulatePlan(both_on, sliding);
    CHECK_FALSE(dragged.success);
    CHECK(dragged.reason == FailureReason::kSlidAtPivot);
    const SimulationResult rolled = SimulatePlan(both_on);
    RequireSuccess(rolled);
    const SimulationResult standing_off = SimulatePlan(BundledPlan(c.object, c.delta, "rubber"));
    RequireSuccess(standing_off);
    CHECK(standing_off.max_pivot_slip < rolled.max_pivot_slip);
  }
}

TEST_CASE("a regrasp lands finger 2 by a force guard: off by the pivot's slide, it turns on until it presses",
          "[simulation][landing]") {
  // A landing off its planned point: on MDF (ground friction 0.4) with fingers that
  // only slide (SimulationSettings::fingers_turn false), whose surfaces the tip drags
  // across the faces, the container's pivot slides 0.88 mm late in the tip, and finger
  // 2's planned landing point is off the container. Landed there, the lift starts on
  // finger 1 alone and the container falls onto it. Guarded (the paper's C0), the
  // plan waits while finger 2 turns on until it presses. (With fingers that turn, the
  // default, the pivot slides 0.04 mm and the landing needs no guard: no noise-free
  // replay of the Table I plans, nor any of 30 paper-noise trials of the analytic
  // ones, changes without it; docs/simulation.md.)
  SimulationSettings sliding;
  sliding.fingers_turn = false;
  const Plan plan = BundledPlan("beverage_container", 0.059, "mdf");
  RequireGuardNeeded(plan, sliding);
  RequireSuccess(SimulatePlan(plan));  // fingers that turn, open loop
}

TEST_CASE("the lift waits for a listed finger that touches nothing: ompl:KPIECE1's container on masking tape",
          "[simulation][landing]") {
  // The last tip ends with finger 1 listed on the container without force, finger 2
  // pushing. In the replay the container is 0.08 deg off its planned pose there and
  // finger 1 clear of its face: unguarded, the lift starts on finger 2 alone and turns
  // the container into finger 1, which slips 3 mm. Guarded, the plan waits at the last
  // waypoint on the ground while finger 1 turns on about finger 2 until it touches.
  // (A fixture, tests/data/plans/README.md.)
  const Plan plan =
      ReadPlanFile(std::string(TIPPICK_TEST_DATA_DIR) + "/plans/beverage_container_masking_tape_pick_lift.json");
  REQUIRE(VerifyPlan(plan).valid);
  RequireGuardNeeded(plan, SimulationSettings{});
}

TEST_CASE("a place lets go away from the faces the fingers end on, not their last contacts'", "[simulation]") {
  // ompl:KPIECE1's place of the container on rubber (seed 2, searched without the
  // swings' corner clearance) swings finger 1 about finger 2 from one side face (edge 3)
  // to the other (edge 1), where it stands off through the last tip and comes back onto
  // the face only as the place ends. Backed off along its last listed contact's normal
  // (edge 3's), it would push the container along the ground after the release.
  const Plan plan = OmplPlan("KPIECE1", "beverage_container", 0.059, "rubber", Task::kPlace, NoCornerClearance(), 2);
  const Waypoint& end = plan.waypoints.back();
  Vec2 last_normal_B = Vec2::Zero();
  for (const Waypoint& w : plan.waypoints) {
    for (const PlanContact& c : w.contacts) {
      if (c.with == Body::kFinger1) last_normal_B = Rotate(-w.object_pose.z(), c.normal);
    }
  }
  REQUIRE(last_normal_B.norm() > 0.5);
  // Finger 1 ends on edge 1; its last listed contact faces the other way.
  const Polygon polygon(plan.polygon);
  const Vec2 f1_B = Rotate(-end.object_pose.z(), Vec2(end.fingers[0] - end.object_pose.head<2>()));
  REQUIRE(polygon.BoundaryDistance(f1_B) < 1e-6);
  const Vec2 a = polygon.vertex(1), b = polygon.vertex(2);
  REQUIRE(std::abs(Cross(b - a, f1_B - a)) / (b - a).norm() < 1e-6);  // on edge 1's line
  REQUIRE(polygon.InwardNormal(1).dot(last_normal_B) < -0.8);
  std::vector<SimulationSample> trace;
  RequireSuccess(SimulatePlan(plan, {}, {}, &trace));
  // Both fingers end farther from the container than where the plan left them.
  const SimulationSample& last = trace.back();
  for (int f = 0; f < 2; ++f) {
    const Vec2 p_B = Rotate(-last.pose.z(), Vec2(last.fingers[f] - last.pose.head<2>()));
    CHECK(polygon.BoundaryDistance(p_B) > plan.finger_radius + 0.005);
  }
}

TEST_CASE("a finger the plan leaves on a face without force touches it in the replay, not a radius inside",
          "[simulation]") {
  // ompl:PDST's place of the chip carton on MDF (seed 4, searched without the swings'
  // corner clearance) ends with a regrasp that swings finger 2 round the carton onto a
  // face, where the release step starts with finger 2 on the face and no contact
  // listed. Replayed from the last waypoints of that swing on (the carton
  // at rest, finger 1 on it): without a displacement there, the finger's centre would
  // sit on the face, its surface a radius inside, and push the carton along the ground.
  const Plan full = OmplPlan("PDST", "potato_chip_carton", 0.0605, "mdf", Task::kPlace, NoCornerClearance(), 4);
  const Waypoint& end = full.waypoints.back();
  const Polygon polygon(full.polygon);
  const auto body = [](const Waypoint& w, const Vec2& p_W) {
    return Vec2(Rotate(-w.object_pose.z(), Vec2(p_W - w.object_pose.head<2>())));
  };
  REQUIRE(polygon.BoundaryDistance(body(end, end.fingers[1])) < 1e-7);
  const auto lists_finger2 = [](const Waypoint& w) {
    return std::any_of(w.contacts.begin(), w.contacts.end(), [](const PlanContact& c) { return c.with == Body::kFinger2; });
  };
  CHECK_FALSE(lists_finger2(end));
  // The swing's last 5 waypoints before the release: finger 2 off the object.
  Plan plan = full;
  plan.waypoints.erase(plan.waypoints.begin(), plan.waypoints.end() - 6);
  for (std::size_t k = 0; k + 1 < plan.waypoints.size(); ++k) {
    const Waypoint& w = plan.waypoints[k];
    REQUIRE(plan.steps[static_cast<std::size_t>(w.step)].kind == StepKind::kRegrasp);
    REQUIRE_FALSE(lists_finger2(w));
    REQUIRE(polygon.BoundaryDistance(body(w, w.fingers[1])) > 1e-4);
  }
  std::vector<SimulationSample> trace;
  RequireSuccess(SimulatePlan(plan, {}, {}, &trace));
  // At the plan's last waypoint (before the fingers back off) finger 2's centre is a
  // radius off the left face, to the contacts' softness.
  const SimulationSettings defaults;
  const double t_end = defaults.settle_time + end.t - plan.waypoints.front().t;
  const auto at_end = std::find_if(trace.begin(), trace.end(), [&](const SimulationSample& s) { return s.t >= t_end; });
  REQUIRE(at_end != trace.end());
  const Vec2 f2_B = Rotate(-at_end->pose.z(), Vec2(at_end->fingers[1] - at_end->pose.head<2>()));
  CHECK_FALSE(polygon.ContainsStrictly(f2_B, 0.0));
  CHECK(polygon.BoundaryDistance(f2_B) == Approx(plan.finger_radius).margin(2e-4));
  CHECK(std::abs(at_end->pose.x() - end.object_pose.x()) < 2e-4);
}

TEST_CASE("a regrasp swings the moving finger's centre about the staying finger's", "[simulation]") {
  // The gripper turns about the staying finger's axis, so the distance between the
  // finger centres can only go from its value where the swing leaves to its value
  // where it lands (point fingers delta apart have their centres a radius out along
  // their faces' normals, so the two differ when the faces do). ompl:PDST's place of the
  // chip carton on MDF (seed 2, searched without the swings' corner clearance) swings
  // finger 1 about finger 2 from one face to the next: the distance between the
  // centres changes by 7.9 mm from the start to the landing. A radius displacement
  // blended between the two faces instead shrinks mid-swing and asks the gripper to
  // close. (A fixture, tests/data/plans/README.md: today's searches make no such swing.)
  const Plan plan =
      ReadPlanFile(std::string(TIPPICK_TEST_DATA_DIR) + "/plans/potato_chip_carton_mdf_place_swing.json");
  REQUIRE(VerifyPlan(plan).valid);
  std::size_t swing = 0;
  while (swing < plan.steps.size() && !(plan.steps[swing].kind == StepKind::kRegrasp && plan.steps[swing].about == Body::kFinger2))
    ++swing;
  REQUIRE(swing < plan.steps.size());
  std::vector<SimulationSample> trace;
  SimulatePlan(plan, {}, {}, &trace);
  std::vector<double> spacing;
  for (const SimulationSample& s : trace) {
    if (s.step == static_cast<int>(swing)) spacing.push_back((s.fingers[1] - s.fingers[0]).norm());
  }
  REQUIRE(spacing.size() > 100);
  const double lo = std::min(spacing.front(), spacing.back()), hi = std::max(spacing.front(), spacing.back());
  CHECK(hi - lo > 0.003);  // the two faces' displacements differ
  CHECK(*std::min_element(spacing.begin(), spacing.end()) > lo - 1e-4);
  CHECK(*std::max_element(spacing.begin(), spacing.end()) < hi + 1e-4);
}

// The nearest a regrasp swing's moving finger (its recorded waypoints off the object)
// comes to a corner of the object, leaving out corners within `ends` of where each
// swing's recorded stretch starts or stops.
double NearestCornerPass(const Plan& plan, double ends) {
  double nearest = INFINITY;
  std::vector<Vec2> stretch;
  const auto finish = [&]() {
    for (const Vec2& p : stretch) {
      for (const Vec2& q : plan.polygon) {
        if ((q - stretch.front()).norm() < ends || (q - stretch.back()).norm() < ends) continue;
        nearest = std::min(nearest, (p - q).norm());
      }
    }
    stretch.clear();
  };
  for (const Waypoint& w : plan.waypoints) {
    const PlanStep& step = plan.steps[static_cast<std::size_t>(w.step)];
    const int move = step.about == Body::kFinger1 ? 1 : 0;
    const Body name = move == 1 ? Body::kFinger2 : Body::kFinger1;
    const bool off = std::none_of(w.contacts.begin(), w.contacts.end(), [&](const PlanContact& c) { return c.with == name; });
    if (step.kind == StepKind::kRegrasp && off) {
      stretch.push_back(Rotate(-w.object_pose.z(), Vec2(w.fingers[move] - w.object_pose.head<2>())));
    } else if (!stretch.empty()) {
      finish();
    }
  }
  if (!stretch.empty()) finish();
  return nearest;
}

TEST_CASE("a regrasp swing keeps clear of the object's corners: one that grazes the rim catches it",
          "[simulation]") {
  // ompl:KPIECE1's place of the 50 ml container on MDF (seed 1), planned by an earlier
  // hybrid model without the corner clearance (tests/data/plans/README.md), swings
  // finger 1 about finger 2 along the taper, its point 0.28 mm off the rim's corner:
  // replayed, the finger catches the rim and the container slides at the pivot. With
  // the default 1 mm the search finds another plan, and it places the container.
  const Plan grazing =
      ReadPlanFile(std::string(TIPPICK_TEST_DATA_DIR) + "/plans/container_50ml_mdf_place_grazing.json");
  REQUIRE(VerifyPlan(grazing).valid);
  CHECK(NearestCornerPass(grazing, 0.0015) < 0.0005);
  const SimulationResult caught = SimulatePlan(grazing);
  CHECK_FALSE(caught.success);
  CHECK(caught.reason == FailureReason::kSlidAtPivot);
  const Plan clear = OmplPlan("KPIECE1", "beverage_container_50ml", 0.059, "mdf", Task::kPlace);
  CHECK(NearestCornerPass(clear, 0.0015) >= HybridModelOptions{}.swing_clearance - 1e-9);
  RequireSuccess(SimulatePlan(clear));
}

TEST_CASE("slip is sliding at the contacts, not the object turning with a compliant gripper",
          "[simulation]") {
  // The steel bar's lift holds it across its 25.4 mm width, fingers 3.6 mm apart
  // sideways. On soft finger pads (a distance stiffness of 1e4 N/m) the bar turns
  // between them as the pads give, while both contacts stick.
  const Plan plan = BundledPlan("metal_bar", 0.0255, "rubber");
  SimulationSettings soft;
  soft.spacing_stiffness = 1e4;
  std::vector<SimulationSample> trace;
  const SimulationResult r = SimulatePlan(plan, soft, {}, &trace);
  // The turn, from the trace: hull vertices in the frame of the two fingers, from the
  // first sample of the lift to the last.
  const std::vector<Vec2> hull = ConvexHull(plan.polygon);
  auto in_gripper = [&](const SimulationSample& x, const Vec2& v_B) {
    const Vec2 v_W = Rotate(x.pose.z(), v_B) + x.pose.head<2>();
    const Vec2 d = x.fingers[1] - x.fingers[0];
    return Rotate(-std::atan2(d.y(), d.x()), Vec2(v_W - x.fingers[0]));
  };
  const int lift = static_cast<int>(plan.steps.size()) - 1;
  const auto first = std::find_if(trace.begin(), trace.end(), [&](const SimulationSample& x) { return x.step == lift; });
  REQUIRE(first != trace.end());
  double turn = 0;
  for (const Vec2& v : hull) turn = std::max(turn, (in_gripper(trace.back(), v) - in_gripper(*first, v)).norm());
  INFO(FailureReasonName(r.reason) << ": " << r.message << "; turn " << turn << " m, slip " << r.max_grasp_slip << " m");
  CHECK(turn > 2 * r.max_grasp_slip);  // the bar turns in the fingers' frame ...
  CHECK(turn > 0.003);                 // ... beyond the slip limit at the hull,
  CHECK(r.max_grasp_slip < 0.002);     // while the fingers stay near where they touched
  CHECK(r.message.find("slipped") == std::string::npos);
}

TEST_CASE("a placement error lands both fingers on the object: the guarded approach", "[simulation]") {
  // The sip cup's sides lean out by 2 mm over its 90 mm; the plan straddles it where it
  // is exactly delta (72 mm) wide, at 45 mm.
  const Plan plan = BundledPlan("sip_cup", 0.072, "rubber");
  const Waypoint& w = plan.waypoints.front();
  const Polygon cup(plan.polygon);
  // Where finger 2's contact point ends up, in the cup's frame.
  auto finger2_B = [&](const GuardedPlacement& g) {
    const Vec2 p_W = w.fingers[0] + g.offset + Rotate(g.turn, Vec2(w.fingers[1] - w.fingers[0]));
    return Rotate(-w.object_pose.z(), Vec2(p_W - w.object_pose.head<2>()));
  };
  const GuardedPlacement none = GuardedApproach(plan, Vec2::Zero());
  CHECK(none.turn == 0.0);
  CHECK(none.offset.isZero(0.0));
  // 0.8 mm down the side, where the cup is narrower: finger 2 turns in until it touches.
  const GuardedPlacement down = GuardedApproach(plan, Vec2(0, -0.0008));
  CHECK(down.offset.isApprox(Vec2(0, -0.0008)));
  CHECK(std::abs(down.turn) > 1e-4);
  CHECK(cup.BoundaryDistance(finger2_B(down)) < 1e-9);
  // 0.8 mm up, where the cup is wider than delta: no placement there touches without
  // cutting in, so the approach stops where the fingers still fit, and both touch.
  const GuardedPlacement up = GuardedApproach(plan, Vec2(0, 0.0008));
  CHECK(up.offset.norm() < 0.0008);
  CHECK(up.offset.y() >= 0);
  CHECK(cup.BoundaryDistance(finger2_B(up)) < 1e-9);
  CHECK_FALSE(cup.ContainsStrictly(finger2_B(up), 1e-9));
  // A place starts held: nothing to guard.
  const GuardedPlacement place = GuardedApproach(BundledPlan("sip_cup", 0.072, "rubber", Task::kPlace), Vec2(0, 0.0008));
  CHECK(place.turn == 0.0);
  CHECK(place.offset.isApprox(Vec2(0, 0.0008)));
}

TEST_CASE("the compliant mount absorbs an interference that jams rigid fingers", "[simulation]") {
  // Both finger surfaces 10 um inside the container (finger_clearance < 0): 20 um of
  // interference across it. The rigid kinematic fingers squeeze it and the pivot slides;
  // the compliant mount gives.
  const Plan plan = Container();
  SimulationSettings compliant;
  compliant.finger_clearance = -0.00001;
  RequireSuccess(SimulatePlan(plan, compliant));
  SimulationSettings rigid = compliant;
  rigid.finger_drive = FingerDrive::kKinematic;
  const SimulationResult r = SimulatePlan(plan, rigid);
  INFO(FailureReasonName(r.reason) << ": " << r.message);
  CHECK_FALSE(r.success);
  CHECK(r.reason == FailureReason::kSlidAtPivot);
}

TEST_CASE("a paper-noise batch of the container pick succeeds in half the trials or more", "[simulation]") {
  // Seeded. The failures are the cantilevered lift: placed a little off, the grasp
  // sags and the container ends 4.5-4.9 mm above the ground (needs 5 mm).
  const TrialsReport report = RunTrials(Container(), 10, PaperNoise(), 1);
  INFO(TrialsJson(report));
  CHECK(report.trials == 10);
  CHECK(report.successes >= 5);
}

TEST_CASE("fingers that miss the object fail as fingers_missed", "[simulation]") {
  PhysicalPerturbation above;
  above.finger_offset = Vec2(0, 0.05);  // 5 cm up: the fingers sweep over the container
  const SimulationResult r = SimulatePlan(Container(), SimulationSettings{}, above);
  CHECK_FALSE(r.success);
  CHECK(r.reason == FailureReason::kFingersMissed);
  CHECK(r.failure_time > 0);
  CHECK(r.failure_step >= 1);
}

TEST_CASE("ground friction far below what the plan needs: slid at the pivot", "[simulation]") {
  PhysicalPerturbation slippery;
  slippery.mu_ground_scale = 0.1;  // 0.09 instead of rubber's 0.9
  const SimulationResult r = SimulatePlan(Container(), SimulationSettings{}, slippery);
  CHECK_FALSE(r.success);
  CHECK(r.reason == FailureReason::kSlidAtPivot);
  CHECK(r.max_pivot_slip > 0.003);
}

TEST_CASE("frictionless fingers fail", "[simulation]") {
  PhysicalPerturbation slippery;
  slippery.mu_finger_scale = 0.0;
  const SimulationResult r = SimulatePlan(Container(), SimulationSettings{}, slippery);
  INFO(FailureReasonName(r.reason) << ": " << r.message);
  CHECK_FALSE(r.success);
  CHECK(r.reason != FailureReason::kNone);
}

TEST_CASE("a plan that relies on the fingers squeezing fails: the ABS cone in the paper's model",
          "[simulation]") {
  // The planner refuses it by default (it needs 39 N between the fingers to lift a 1 N
  // cone); allowed, it passes the plan format's rules, and the physics drops it.
  AnalyticPlannerOptions paper;
  paper.allow_squeeze = true;
  const SimulationResult r = SimulatePlan(BundledPlan("abs_cone", 0.0345, "carpet", Task::kPick, paper));
  INFO(FailureReasonName(r.reason) << ": " << r.message << " at t = " << r.failure_time);
  CHECK_FALSE(r.success);
  CHECK(r.reason != FailureReason::kNone);
  CHECK(r.failure_time > 0);
}

TEST_CASE("a CoM moved outside the edge the object is placed on fails", "[simulation]") {
  // The container's base is 70 mm wide. Placed with the CoM 40 mm off its middle, it
  // cannot rest on its base after release and falls over; 30 mm off, it still rests.
  // (A held grasp is not the support to move the CoM out of: the fingers hold even a
  // CoM 120 mm down the container's axis, sagging, a finger nowhere slipping.)
  const Plan place = BundledPlan("beverage_container", 0.059, "rubber", Task::kPlace);
  for (const double x : {-0.04, 0.04}) {
    PhysicalPerturbation outside;
    outside.com_offset = Vec2(x, 0);
    const SimulationResult r = SimulatePlan(place, SimulationSettings{}, outside);
    INFO("CoM offset " << x << ": " << r.message);
    CHECK_FALSE(r.success);
    CHECK(r.reason == FailureReason::kKnockedOver);
  }
  PhysicalPerturbation inside;
  inside.com_offset = Vec2(-0.03, 0);
  RequireSuccess(SimulatePlan(place, SimulationSettings{}, inside));
}

TEST_CASE("a replay is deterministic bit for bit", "[simulation]") {
  const Plan plan = Container();
  PhysicalPerturbation p;
  p.com_offset = Vec2(0.001, -0.002);
  p.mass_scale = 1.1;
  p.mu_ground_scale = 0.9;
  const SimulationResult a = SimulatePlan(plan, SimulationSettings{}, p);
  const SimulationResult b = SimulatePlan(plan, SimulationSettings{}, p);
  CHECK(a.success == b.success);
  CHECK(a.state_hash == b.state_hash);
  CHECK(a.sim_steps == b.sim_steps);
  CHECK(a.final_pose == b.final_pose);
  CHECK(a.max_grasp_slip == b.max_grasp_slip);
  CHECK(a.max_pivot_slip == b.max_pivot_slip);
}

TEST_CASE("the model is built from the plan: pieces, mass, friction", "[simulation]") {
  const Plan plan = Container();
  SceneSpec spec = SceneOfPlan(plan);
  PhysicsScene scene(spec, SimulationSettings{});
  CHECK(scene.piece_count() == 1);  // the trapezoid is convex
  CHECK(scene.mjcf().find("cone=\"elliptic\"") != std::string::npos);
  // A concave L splits into convex pieces and rests with its weight on the ground.
  SceneSpec l;
  l.object.polygon = {{0, 0}, {0.06, 0}, {0.06, 0.02}, {0.02, 0.02}, {0.02, 0.08}, {0, 0.08}};
  l.object.com = Vec2(0.02, 0.025);
  l.object.mass = 0.3;
  PhysicsScene ls(l, SimulationSettings{});
  CHECK(ls.piece_count() == 2);
  ls.Advance(0.5);
  CHECK(ls.Contacts().ground_force.y() == Approx(0.3 * kStandardGravity).epsilon(1e-3));
  CHECK(std::abs(ls.ObjectPose().z()) < 1e-4);
  CHECK_THROWS(SimulatePlan(Plan{}));
}

TEST_CASE("more contacts than the model has room for is an error, not a dropped contact",
          "[simulation]") {
  // A comb of 60 teeth standing on the ground: each tooth is its own convex piece with
  // its own contacts with the plane, more than the model's 100.
  SceneSpec comb;
  const int teeth = 60;
  const double pitch = 0.004, tooth = 0.002, height = 0.01, back = 0.005;
  comb.object.polygon.push_back(Vec2(0, height + back));
  for (int k = 0; k < teeth; ++k) {
    const double x = k * pitch;
    comb.object.polygon.push_back(Vec2(x, height));
    comb.object.polygon.push_back(Vec2(x, 0));
    comb.object.polygon.push_back(Vec2(x + tooth, 0));
    comb.object.polygon.push_back(Vec2(x + tooth, height));
  }
  comb.object.polygon.push_back(Vec2((teeth - 1) * pitch + tooth, height + back));
  std::reverse(comb.object.polygon.begin(), comb.object.polygon.end());  // counter-clockwise
  comb.object.com = Vec2(teeth * pitch / 2, height);
  comb.object.mass = 0.1;
  PhysicsScene scene(comb, SimulationSettings{});
  REQUIRE(scene.piece_count() > 50);
  CHECK_THROWS_WITH(scene.Advance(0.05), Catch::Contains("more contacts or constraint rows"));
}

}  // namespace
}  // namespace tippick
