// Tests of the plans' times: SlowStopsNearBalance (plan.h), the times of tips that stop
// short of the balance, against the energy bound worked out here by hand for a box; and
// the least time of an interval in which a finger comes onto the object or leaves it.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "simulation/simulation_test_util.h"
#include "tippick/geometry/polygon.h"
#include "tippick/planning/ompl_planner.h"
#include "tippick/planning/plan.h"

namespace tippick {
namespace {

// A box 50 mm x 80 mm, 100 g, vertex 0 at the body origin; poses (0, 0, theta) turn it
// CCW about that vertex, which stays at the world origin. The CoM (W/2, H/2) is over
// it at theta_b = atan(W / H).
constexpr double kW = 0.05, kH = 0.08, kMass = 0.1, kG = 9.81;
const double kR = std::hypot(kW / 2, kH / 2);
const double kBalance = std::atan2(kW, kH);
// The plate's inertia about the vertex: m (W^2 + H^2) / 12 about the CoM, plus m R^2.
const double kInertia = kMass * (kW * kW + kH * kH) / 12 + kMass * kR * kR;

Vec2 Rot(double a, const Vec2& v) {
  return Vec2(std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y());
}

// The contact of a finger at body point p_B pushing along the body's inward normal n_B.
PlanContact Finger(Body name, double theta, const Vec2& p_B, const Vec2& n_B) {
  return PlanContact{name, Rot(theta, p_B), Rot(theta, n_B), 0.5};
}

// Waypoint at theta, on vertex 0, finger 1 on the right face at 40 mm pushing the box
// CCW (towards the balance); with `catcher`, finger 2 on the top at x = 10 mm too,
// whose push turns it CW.
Waypoint At(double theta, double t, int step, bool catcher) {
  Waypoint w;
  w.t = t;
  w.step = step;
  w.object_pose = Vec3(0, 0, theta);
  w.fingers = {Rot(theta, Vec2(kW, 0.04)), Rot(theta, Vec2(0.01, kH))};
  w.contacts.push_back(PlanContact{Body::kGround, Vec2::Zero(), Vec2(0, 1), 0.9});
  w.contacts.push_back(Finger(Body::kFinger1, theta, Vec2(kW, 0.04), Vec2(-1, 0)));
  if (catcher) w.contacts.push_back(Finger(Body::kFinger2, theta, Vec2(0.01, kH), Vec2(0, -1)));
  return w;
}

constexpr double kStep = 0.01;  // rad per interval
constexpr double kDt = 0.02;    // s per interval: 0.5 rad/s

// A tip in 0.01 rad intervals of 0.02 s, 15 of them, to `stop`, then (with `then`)
// the waypoints that follow it.
Plan TipPlan(double stop, bool catcher_at_stop, const std::vector<Waypoint>& then = {}) {
  Plan plan;
  plan.polygon = {{0, 0}, {kW, 0}, {kW, kH}, {0, kH}};
  plan.com = Vec2(kW / 2, kH / 2);
  plan.mass = kMass;
  plan.gravity = kG;
  PlanStep tip;
  tip.kind = StepKind::kTip;
  PlanStep regrasp;
  regrasp.kind = StepKind::kRegrasp;
  plan.steps = {tip, regrasp};
  const int n = 15;
  for (int k = 0; k <= n; ++k) {
    plan.waypoints.push_back(At(stop - (n - k) * kStep, k * kDt, 0, catcher_at_stop && k == n));
  }
  for (const Waypoint& w : then) plan.waypoints.push_back(w);
  return plan;
}

// The speed bound at a pose `phi` short of the balance: 1/2 I omega^2 = 1/2 m g dh.
double Cap(double phi) { return std::sqrt(kMass * kG * kR * (1 - std::cos(phi)) / kInertia); }

}  // namespace

TEST_CASE("plate inertia: a rectangle's closed form, and the parallel axes", "[timing]") {
  const Polygon box({{0, 0}, {kW, 0}, {kW, kH}, {0, kH}});
  CHECK(PlateInertia(box, Vec2(kW / 2, kH / 2), kMass) == Approx(kMass * (kW * kW + kH * kH) / 12).epsilon(1e-12));
  CHECK(PlateInertia(box, Vec2::Zero(), kMass) == Approx(kInertia).epsilon(1e-12));
}

TEST_CASE("a tip that stops short of the balance on a pushing finger is slowed to the energy bound",
          "[timing]") {
  const double phi_stop = 0.01;  // the CoM 0.47 mm off the vertex's vertical
  const double stop = kBalance - phi_stop;
  // The regrasp after it: the box still, finger 2 landing with a catching push only
  // at the end (another step: it does not count).
  std::vector<Waypoint> regrasp;
  for (int k = 1; k <= 3; ++k) regrasp.push_back(At(stop, 0, 1, k == 3));
  const Plan plain = TipPlan(stop, false, regrasp);
  const std::size_t n_tip = plain.waypoints.size() - regrasp.size();
  Plan plan = plain;
  // (The regrasp's own times: 0.1 s apart after the tip.)
  for (std::size_t k = n_tip; k < plan.waypoints.size(); ++k) {
    plan.waypoints[k].t = plan.waypoints[n_tip - 1].t + 0.1 * static_cast<double>(k - n_tip + 1);
  }
  const Plan before = plan;
  SlowStopsNearBalance(&plan);
  REQUIRE(plan.waypoints.size() == before.waypoints.size());
  double added = 0.0;
  int slowed = 0;
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    INFO("waypoint " << k);
    const double old_dt = before.waypoints[k].t - before.waypoints[k - 1].t;
    const double dt = plan.waypoints[k].t - plan.waypoints[k - 1].t;
    if (k < n_tip) {
      const double phi = kBalance - plan.waypoints[k].object_pose.z();  // at the interval's end
      const double expected = std::max(old_dt, kStep / Cap(phi));
      CHECK(dt == Approx(expected).epsilon(1e-9));
      slowed += expected > old_dt;
      added += expected - old_dt;
    } else {
      CHECK(dt == Approx(old_dt).epsilon(1e-12));  // the regrasp keeps its durations
    }
  }
  // Slowed within 0.0566 rad of the balance, where the bound falls below 0.5 rad/s:
  // the last five intervals, ending 0.05 .. 0.01 rad short of it (the last at 0.088
  // rad/s, 0.113 s).
  CHECK(slowed == 5);
  CHECK(plan.waypoints.back().t == Approx(before.waypoints.back().t + added).epsilon(1e-12));
  CHECK(added > 0.09);
}

TEST_CASE("tips that a finger catches, that go on over the balance, or stop far from it keep their times",
          "[timing]") {
  const double stop = kBalance - 0.01;
  SECTION("a finger listed at the stop pushes against the turn") {
    const Plan before = TipPlan(stop, true);
    Plan plan = before;
    SlowStopsNearBalance(&plan);
    for (std::size_t k = 0; k < plan.waypoints.size(); ++k) CHECK(plan.waypoints[k].t == before.waypoints[k].t);
  }
  SECTION("the tip goes on past the balance, the CoM falling") {
    const Plan before = TipPlan(kBalance + 0.03, false);
    Plan plan = before;
    SlowStopsNearBalance(&plan);
    for (std::size_t k = 0; k < plan.waypoints.size(); ++k) CHECK(plan.waypoints[k].t == before.waypoints[k].t);
  }
  SECTION("the tip stops 0.1 rad short, where the bound is above 0.5 rad/s") {
    REQUIRE(Cap(0.1) > kStep / kDt);
    const Plan before = TipPlan(kBalance - 0.1, false);
    Plan plan = before;
    SlowStopsNearBalance(&plan);
    for (std::size_t k = 0; k < plan.waypoints.size(); ++k) CHECK(plan.waypoints[k].t == before.waypoints[k].t);
  }
}

// Waypoint times at the nominal speeds, restated from docs/planner.md ("Procedure"):
// 0.5 rad/s for the object's turn, 20 mm/s for the object's and each finger's travel.
double Nominal(const Waypoint& a, const Waypoint& b) {
  double travel = (b.object_pose.head<2>() - a.object_pose.head<2>()).norm();
  for (std::size_t f = 0; f < 2; ++f) travel = std::max(travel, (b.fingers[f] - a.fingers[f]).norm());
  return std::max(std::abs(b.object_pose.z() - a.object_pose.z()) / 0.5, travel / 0.02);
}

bool Lists(const Waypoint& w, Body name) {
  return std::any_of(w.contacts.begin(), w.contacts.end(), [&](const PlanContact& c) { return c.with == name; });
}

// Every interval of `plan` in which a finger comes onto the object or leaves it lasts
// at least 0.05 s, and at least its nominal time; returns how many of them the 0.05 s
// decides (their nominal time is shorter).
int CheckContactChanges(const Plan& plan) {
  int floored = 0;
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    const Waypoint& a = plan.waypoints[k - 1];
    const Waypoint& b = plan.waypoints[k];
    if (Lists(a, Body::kFinger1) == Lists(b, Body::kFinger1) && Lists(a, Body::kFinger2) == Lists(b, Body::kFinger2)) continue;
    const double dt = b.t - a.t, nominal = Nominal(a, b);
    INFO("interval " << k << ": " << dt << " s, nominal " << nominal << " s");
    CHECK(dt >= 0.05 - 1e-12);
    CHECK(dt >= nominal - 1e-12);
    if (nominal < 0.05 - 1e-9) {
      CHECK(std::abs(dt - 0.05) < 1e-9);
      ++floored;
    }
  }
  return floored;
}

TEST_CASE("a finger comes onto the object or leaves it over at least 0.05 s, in both planners", "[timing]") {
  // A landing at the swing's full speed strikes the object: the water bottle's finger 1,
  // landing 0.7 mm in 0.035 s, hit its neck with 1.15 N and turned the bottle 0.33 deg
  // towards its balance, 0.45 deg away (docs/planner.md, "Contacts made and broken
  // slowly").
  int floored = 0;
  for (const Task task : {Task::kPick, Task::kPlace}) {
    floored += CheckContactChanges(test::BundledPlan("beverage_container", 0.059, "rubber", task));
    floored += CheckContactChanges(test::BundledPlan("milk_carton", 0.0705, "rubber", task));
    OmplPlannerOptions options;
    options.planner = "RRT";
    options.seed = 1;
    options.time_limit = 20.0;  // generous: the search stops at its first plan
    const Plan plan = PlanOmpl(test::BundledProblem("beverage_container", 0.059, "rubber", task), options);
    REQUIRE(plan.status == PlanStatus::kSolved);
    floored += CheckContactChanges(plan);
  }
  CHECK(floored > 0);  // the rule decides some of these intervals
}

}  // namespace tippick
