// GroundFrictionShare against the statics of a tilted box solved by hand, and the
// analytic planner's use of it.

#include "tippick/planning/robustness.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "planning/planner_test_util.h"
#include "tippick/io/object_file.h"
#include "tippick/planning/analytic_planner.h"

namespace tippick {
namespace {

constexpr double kMass = 0.2, kG = 9.81, kMuGround = 0.6;
constexpr double kWidth = 0.04, kHeight = 0.1;

Vec2 Rotated(double theta, const Vec2& p) {
  return Vec2(std::cos(theta) * p.x() - std::sin(theta) * p.y(), std::sin(theta) * p.x() + std::cos(theta) * p.y());
}

// A 40 x 100 mm box tipped by theta about its corner at the origin, pushed on its
// right face at height h, inward (towards -x in the box's frame).
Waypoint TippedBox(double theta, double h, double mu_finger) {
  Waypoint w;
  w.object_pose = Vec3(0, 0, theta);
  w.contacts.push_back(PlanContact{Body::kGround, Vec2::Zero(), Vec2(0, 1), kMuGround});
  w.contacts.push_back(
      PlanContact{Body::kFinger1, Rotated(theta, Vec2(kWidth, h)), Rotated(theta, Vec2(-1, 0)), mu_finger});
  return w;
}

// The ground friction the tipped box needs with its finger force along direction d:
// one ground contact and one force of known direction make the statics determinate.
// Moment about the pivot: lambda (p x d) + c x (0, -m g) = 0. Infinity when that force
// would have to pull, or the ground to pull down.
double NeededFrictionAlong(const Vec2& p, const Vec2& d, const Vec2& com) {
  const double gravity_moment = com.x() * -kMass * kG;  // c x (0, -m g)
  const double lambda = -gravity_moment / (p.x() * d.y() - p.y() * d.x());
  if (!(lambda >= 0)) return INFINITY;
  const double fx = -lambda * d.x(), fy = kMass * kG - lambda * d.y();
  if (!(fy > 0)) return INFINITY;
  return std::abs(fx) / fy;
}

TEST_CASE("the ground friction share of a tipped box matches its statics", "[robustness]") {
  const Vec2 com_B(kWidth / 2, kHeight / 2);
  for (const double theta : {0.05, 0.15, 0.3}) {
    for (const double h : {0.03, 0.06, 0.09}) {
      INFO("theta " << theta << " h " << h);
      const Waypoint w = TippedBox(theta, h, 0.0);
      const Vec2 p = w.contacts[1].point, n = w.contacts[1].normal, com = Rotated(theta, com_B);
      // Frictionless finger: the force is along the normal.
      const double need = NeededFrictionAlong(p, n, com);
      const double share = GroundFrictionShare({w}, com_B, kMass, kG);
      if (need <= kMuGround) {
        CHECK(share == Approx(need / kMuGround).margin(2e-6));
      } else {
        CHECK(share == 1.0);
      }
      // With finger friction 0.5, the gentlest direction in the finger's cone, by a scan
      // of 20001 directions (a second algorithm: no LP, no bisection).
      const Waypoint wf = TippedBox(theta, h, 0.5);
      const Vec2 t(-n.y(), n.x());
      double best = INFINITY;
      for (int k = -10000; k <= 10000; ++k) {
        const Vec2 d = (n + 0.5 * (k / 10000.0) * t).normalized();
        best = std::min(best, NeededFrictionAlong(p, d, com));
      }
      const double share_f = GroundFrictionShare({wf}, com_B, kMass, kG);
      if (best <= kMuGround) {
        CHECK(share_f == Approx(best / kMuGround).margin(1e-4));
        CHECK(share_f <= share + 1e-9);  // finger friction can only help
      } else {
        CHECK(share_f == 1.0);
      }
    }
  }
  // The worst waypoint decides; waypoints without ground or finger contacts do not count.
  Waypoint lifted;
  lifted.contacts.push_back(PlanContact{Body::kFinger1, Vec2(0, 0.05), Vec2(0, 1), 0.5});
  const std::vector<Waypoint> plan{TippedBox(0.05, 0.09, 0.0), TippedBox(0.3, 0.03, 0.0), lifted};
  const double worst = std::max(GroundFrictionShare({plan[0]}, com_B, kMass, kG),
                                GroundFrictionShare({plan[1]}, com_B, kMass, kG));
  CHECK(GroundFrictionShare(plan, com_B, kMass, kG) == Approx(worst).margin(2e-6));
  CHECK(GroundFrictionShare({lifted}, com_B, kMass, kG) == 0.0);
}

TEST_CASE("the analytic planner leaves the ground's friction a margin where a grasp allows",
          "[robustness][planner]") {
  // The DVD on rubber at 14.5 mm: the first grasp that verifies needs 0.76 of the
  // rubber's friction; two others higher up its faces 0.34 and 0.23 (docs/planner.md).
  const SurfaceTable surfaces = BundledSurfaces();
  const ObjectModel dvd = ReadObjectFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/objects/dvd.yaml", surfaces);
  const Plan plan = PlanAnalytic(test::MakeProblem(dvd, 0.0145, surfaces.at("rubber"), dvd.mu_finger.value_or(0.5)));
  REQUIRE(plan.status == PlanStatus::kSolved);
  CHECK(GroundFrictionShare(plan) <= 0.5);
  // Of the grasps within the margin, the one that needs the least force to lift: 4.6 N
  // (the grasp higher up the faces needs 0.23 of the friction and 8.1 N).
  const double grip = GripForceNeeded(plan.waypoints, plan.com, plan.mass, plan.gravity);
  CHECK(grip == Approx(test::LiftGripForce(plan)).epsilon(1e-6));  // the exact LP agrees
  CHECK(grip < 6.0);
  // Every Table I-like plan that can keeps the margin: the container on rubber.
  const Plan container = PlanAnalytic(test::MakeProblem(
      test::MakeObject("container", {{-0.035, 0}, {0.035, 0}, {0.029, 0.125}, {-0.029, 0.125}}, 0.19), 0.06));
  REQUIRE(container.status == PlanStatus::kSolved);
  CHECK(GroundFrictionShare(container) <= 0.5);
  CHECK(GripForceNeeded(container.waypoints, container.com, container.mass, container.gravity) ==
        Approx(test::LiftGripForce(container)).epsilon(1e-6));
}

}  // namespace
}  // namespace tippick
