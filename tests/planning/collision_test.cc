#include "tippick/planning/collision.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "planning/planner_test_util.h"
#include "tippick/errors.h"
#include "tippick/io/object_file.h"
#include "tippick/io/scene_file.h"
#include "tippick/planning/analytic_planner.h"

namespace tippick {
namespace {

constexpr double kFingerRadius = 0.004;

Polygon Rectangle(double x0, double y0, double x1, double y1) {
  return Polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

Scene OneObstacle(const std::string& name, Polygon polygon) {
  Scene scene;
  scene.obstacles.push_back(Obstacle{name, std::move(polygon)});
  return scene;
}

// The spec's example wall, x in [-0.08, -0.07], 0.3 m tall.
Scene Wall() { return OneObstacle("wall", Rectangle(-0.08, 0.0, -0.07, 0.3)); }

// An L: a 0.1 m square with its upper right 0.08 m square cut away.
Polygon LShape() {
  return Polygon({{0, 0}, {0.1, 0}, {0.1, 0.02}, {0.02, 0.02}, {0.02, 0.1}, {0, 0.1}});
}

// Independent reference: signed distance from p to a convex CCW polygon (negative inside).
double SignedDistanceToConvex(const std::vector<Vec2>& ccw, const Vec2& p) {
  double boundary = std::numeric_limits<double>::infinity();
  bool inside = true;
  for (std::size_t i = 0; i < ccw.size(); ++i) {
    const Vec2& a = ccw[i];
    const Vec2& b = ccw[(i + 1) % ccw.size()];
    const Vec2 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    boundary = std::min(boundary, (a + t * ab - p).norm());
    const double cross = ab.x() * (p - a).y() - ab.y() * (p - a).x();
    if (cross <= 0.0) inside = false;
  }
  return inside ? -boundary : boundary;
}

TEST_CASE("a finger disc against a wall, closed form", "[collision]") {
  const CollisionWorld world(Wall());
  CHECK(world.obstacle_count() == 1);
  CHECK(world.FingerCollides({-0.0755, 0.1}, kFingerRadius));  // centre inside the wall
  CHECK_FALSE(world.FingerCollides({-0.065, 0.1}, kFingerRadius));
  CHECK(world.FingerClearance({-0.065, 0.1}, kFingerRadius) == Approx(0.001).margin(1e-6));
  CHECK(world.FingerCollides({-0.0661, 0.1}, kFingerRadius));  // 0.1 mm overlap from outside
  CHECK(world.FingerClearance({-0.0661, 0.1}, kFingerRadius) < 0.0);
  CHECK_FALSE(world.FingerCollides({-0.0659, 0.1}, kFingerRadius));
  // Above the wall's top and to the side of its corner.
  CHECK_FALSE(world.FingerCollides({-0.075, 0.3045}, kFingerRadius));
  CHECK(world.FingerCollides({-0.075, 0.3035}, kFingerRadius));
  const Vec2 corner(-0.07, 0.3);
  const Vec2 diagonal = Vec2(1, 1).normalized();
  CHECK(world.FingerClearance(corner + 0.005 * diagonal, kFingerRadius) ==
        Approx(0.001).margin(1e-6));
  // A point finger (radius 0).
  CHECK(world.FingerCollides({-0.075, 0.1}, 0.0));
  CHECK_FALSE(world.FingerCollides({-0.0699, 0.1}, 0.0));
  CHECK(world.FingerClearance({-0.065, 0.1}, 0.0) == Approx(0.005).margin(1e-6));
  CHECK_THROWS_AS(world.FingerCollides({0, 0}, -1.0), InputError);
}

TEST_CASE("the bare ground has no obstacles", "[collision]") {
  const CollisionWorld world;
  CHECK(world.obstacle_count() == 0);
  // Fingers are not checked against the ground.
  CHECK_FALSE(world.FingerCollides({0, -0.1}, kFingerRadius));
  CHECK(std::isinf(world.FingerClearance({0, 0.1}, kFingerRadius)));
  CHECK_FALSE(world.ObjectCollides(Rectangle(-0.02, 0, 0.02, 0.04), {0, -0.01, 0.3}));
}

TEST_CASE("an object square against a wall: overlap and a small gap", "[collision]") {
  const CollisionWorld world(Wall());
  const Polygon square = Rectangle(-0.02, 0.0, 0.02, 0.04);  // body frame
  CHECK(world.ObjectCollides(square, {-0.0501, 0.0, 0.0}));
  CHECK_FALSE(world.ObjectCollides(square, {-0.0499, 0.0, 0.0}));
  CHECK_FALSE(world.ObjectCollides(square, {0.0, 0.0, 0.0}));
  CHECK(world.ObjectCollides(square, {-0.075, 0.1, 0.0}));  // wholly inside the wall's width
  // Rotated by 45 degrees about its base centre: the top left corner reaches 0.06 / sqrt(2).
  const double reach = 0.06 / std::sqrt(2.0);
  CHECK(world.ObjectCollides(square, {-0.07 + reach - 1e-4, 0.05, kPi / 4}));
  CHECK_FALSE(world.ObjectCollides(square, {-0.07 + reach + 1e-4, 0.05, kPi / 4}));
  // Above the wall's top.
  CHECK_FALSE(world.ObjectCollides(square, {-0.075, 0.3001, 0.0}));
  CHECK(world.ObjectCollides(square, {-0.075, 0.2999, 0.0}));
}

TEST_CASE("concave shapes are split into convex pieces, not hulled", "[collision]") {
  const CollisionWorld world(OneObstacle("ell", LShape()));
  // In the notch: inside the hull, outside the L.
  CHECK_FALSE(world.FingerCollides({0.06, 0.06}, kFingerRadius));
  CHECK(world.FingerClearance({0.06, 0.06}, kFingerRadius) ==
        Approx(0.04 - kFingerRadius).margin(1e-6));
  CHECK_FALSE(world.FingerCollides({0.03, 0.03}, 0.0099));
  CHECK(world.FingerCollides({0.03, 0.03}, 0.0101));
  CHECK(world.FingerCollides({0.01, 0.09}, kFingerRadius));
  CHECK(world.FingerCollides({0.09, 0.01}, kFingerRadius));
  CHECK(world.FingerCollides({0.01, 0.01}, 0.0));

  // A small square in the notch, and the L itself as the object around a post.
  const Polygon pebble = Rectangle(-0.005, -0.005, 0.005, 0.005);
  CHECK_FALSE(world.ObjectCollides(pebble, {0.05, 0.05, 0.3}));
  CHECK(world.ObjectCollides(pebble, {0.05, 0.022, 0.0}));
  const CollisionWorld post(OneObstacle("post", Rectangle(0.04, 0.04, 0.06, 0.06)));
  CHECK_FALSE(post.ObjectCollides(LShape(), Vec3::Zero()));
  CHECK(post.ObjectCollides(LShape(), {0.0, 0.0, kPi / 4}));  // the arm swings through the post
  CHECK(post.ObjectCollides(LShape(), {0.03, 0.03, 0.0}));
}

TEST_CASE("finger collisions agree with an exact point-to-polygon distance", "[collision]") {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> coord(-0.1, 0.1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0, hits = 0, skipped = 0;
  for (int trial = 0; trial < 500; ++trial) {
    // A random convex polygon: the hull of 3 to 12 random points.
    std::vector<Vec2> points;
    const int n = 3 + static_cast<int>(unit(rng) * 10);
    for (int i = 0; i < n; ++i) points.emplace_back(coord(rng), coord(rng));
    const std::vector<Vec2> hull = ConvexHull(points);
    if (hull.size() < 3) continue;
    const Polygon polygon(hull);
    const CollisionWorld world(OneObstacle("random", polygon));
    const Vec2 p(1.3 * coord(rng), 1.3 * coord(rng));
    const double radius = 0.02 * unit(rng);
    const double distance = SignedDistanceToConvex(polygon.vertices(), p);
    if (std::abs(distance - radius) < 1e-6) {
      ++skipped;
      continue;
    }
    const bool expected = distance < radius;
    INFO("trial " << trial << " p " << p.transpose() << " radius " << radius << " distance "
                  << distance);
    CHECK(world.FingerCollides(p, radius) == expected);
    if (distance > 0.0)
      CHECK(world.FingerClearance(p, radius) == Approx(distance - radius).margin(1e-6));
    ++checked;
    hits += expected ? 1 : 0;
  }
  INFO(checked << " checked, " << hits << " colliding, " << skipped << " skipped");
  CHECK(checked >= 490);
  CHECK(hits > 100);
  CHECK(checked - hits > 100);
}

// FCL's Convex walks vertex neighbours instead of scanning all vertices above 32 of them.
TEST_CASE("shapes with many vertices: regular polygons against a wall", "[collision]") {
  const CollisionWorld world(Wall());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0, object_hits = 0;
  for (int n : {20, 40, 64, 257}) {
    std::vector<Vec2> ring;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * i / n;
      ring.emplace_back(0.03 * std::cos(a), 0.03 * std::sin(a));
    }
    const Polygon disc(ring);
    const CollisionWorld ring_world(OneObstacle("ring", disc));
    for (int trial = 0; trial < 50; ++trial) {
      const Vec3 pose(-0.05 + 0.02 * unit(rng), 0.05 + 0.2 * unit(rng), 2.0 * kPi * unit(rng));
      double min_x = std::numeric_limits<double>::infinity();
      for (const Vec2& v : disc.vertices()) min_x = std::min(min_x, ToWorld(pose, v).x());
      const double gap = min_x - (-0.07);
      const Vec2 p(0.08 * (unit(rng) - 0.5), 0.08 * (unit(rng) - 0.5));
      const double distance = SignedDistanceToConvex(disc.vertices(), p);
      INFO("n " << n << " pose " << pose.transpose() << " gap " << gap << " p " << p.transpose());
      if (std::abs(gap) > 1e-6) {
        CHECK(world.ObjectCollides(disc, pose) == (gap < 0.0));
        ++checked;
        object_hits += gap < 0.0 ? 1 : 0;
      }
      if (std::abs(distance - kFingerRadius) > 1e-6) {
        CHECK(ring_world.FingerCollides(p, kFingerRadius) == (distance < kFingerRadius));
        ++checked;
      }
      if (distance > 0.0) {
        CHECK(ring_world.FingerClearance(p, kFingerRadius) ==
              Approx(distance - kFingerRadius).margin(1e-6));
      }
    }
  }
  INFO(checked << " checked, " << object_hits << " object collisions");
  CHECK(checked >= 390);
  CHECK(object_hits > 40);
  CHECK(object_hits < 160);
}

TEST_CASE("the gripper body: a fork on the side away from the CoM", "[collision]") {
  const std::array<Vec2, 2> fingers{Vec2(-0.03, 0.1), Vec2(0.03, 0.1)};
  const Vec2 com_below(0.0, 0.06);
  const GripperGeometry gripper;  // bar from 0.02 to 0.03 off the finger line
  // The bar spans y in [0.12, 0.13] above fingers whose CoM is below them.
  CHECK(CollisionWorld(OneObstacle("ceiling", Rectangle(-0.1, 0.129, 0.1, 0.2)))
            .GripperBodyCollides(fingers, com_below, kFingerRadius, gripper));
  CHECK_FALSE(CollisionWorld(OneObstacle("ceiling", Rectangle(-0.1, 0.131, 0.1, 0.2)))
                  .GripperBodyCollides(fingers, com_below, kFingerRadius, gripper));
  // The bar reaches one finger radius past each finger: x in [-0.034, 0.034].
  CHECK(CollisionWorld(OneObstacle("post", Rectangle(0.0335, 0.11, 0.05, 0.2)))
            .GripperBodyCollides(fingers, com_below, kFingerRadius, gripper));
  CHECK_FALSE(CollisionWorld(OneObstacle("post", Rectangle(0.0345, 0.11, 0.05, 0.2)))
                  .GripperBodyCollides(fingers, com_below, kFingerRadius, gripper));
  // Between the shafts and below the bar is free; a shaft's side is not.
  CHECK_FALSE(CollisionWorld(OneObstacle("gap", Rectangle(-0.02, 0.105, 0.02, 0.119)))
                  .GripperBodyCollides(fingers, com_below, kFingerRadius, gripper));
  CHECK(CollisionWorld(OneObstacle("gap", Rectangle(-0.0265, 0.105, -0.02, 0.119)))
            .GripperBodyCollides(fingers, com_below, kFingerRadius, gripper));
  // The finger discs are part of it.
  CHECK(CollisionWorld(OneObstacle("pin", Rectangle(0.028, 0.092, 0.032, 0.097)))
            .GripperBodyCollides(fingers, com_below, kFingerRadius, gripper));
  // With the CoM above, the fork hangs below and meets the ground at y = 0 when the
  // finger line is lower than the standoff plus the thickness.
  const CollisionWorld bare;
  const std::array<Vec2, 2> low{Vec2(-0.03, 0.029), Vec2(0.03, 0.029)};
  const std::array<Vec2, 2> high{Vec2(-0.03, 0.031), Vec2(0.03, 0.031)};
  CHECK(bare.GripperBodyCollides(low, {0.0, 0.06}, kFingerRadius, gripper));
  CHECK_FALSE(bare.GripperBodyCollides(high, {0.0, 0.06}, kFingerRadius, gripper));
  CHECK_FALSE(bare.GripperBodyCollides(low, {0.0, 0.0}, kFingerRadius, gripper));
  CHECK_THROWS_AS(
      bare.GripperBodyCollides({Vec2(0, 0.1), Vec2(0, 0.1)}, com_below, kFingerRadius, gripper),
      InputError);
}

Plan SquarePlan() {
  Plan plan;
  plan.polygon = {{-0.02, 0}, {0.02, 0}, {0.02, 0.04}, {-0.02, 0.04}};
  plan.com = {0.0, 0.02};
  plan.delta = 0.04;
  plan.finger_radius = kFingerRadius;
  return plan;
}

TEST_CASE("a waypoint reports the first part that collides", "[collision]") {
  const CollisionWorld world(Wall());
  const Plan plan = SquarePlan();
  const GripperGeometry gripper;
  Waypoint free;
  free.object_pose = {0.0, 0.0, 0.0};
  free.fingers = {Vec2(-0.02, 0.03), Vec2(0.02, 0.03)};
  const WaypointCollision none = world.WaypointCollides(plan, free, gripper);
  CHECK_FALSE(none);
  CHECK(none.Describe() == "no collision");

  Waypoint object = free;
  object.object_pose = {-0.055, 0.0, 0.0};
  const WaypointCollision hit_object = world.WaypointCollides(plan, object, gripper);
  CHECK(hit_object.part == CollisionPart::kObject);
  CHECK(hit_object.Describe() == "object hits obstacle 'wall'");

  Waypoint finger = free;  // the square rotated a quarter turn, finger 2 in the wall
  finger.fingers = {Vec2(-0.04, 0.05), Vec2(-0.072, 0.05 + std::sqrt(0.04 * 0.04 - 0.032 * 0.032))};
  const WaypointCollision hit_finger = world.WaypointCollides(plan, finger, gripper);
  CHECK(hit_finger.part == CollisionPart::kFinger2);
  CHECK(hit_finger.obstacle == "wall");
  CHECK_FALSE(hit_finger.ground);

  Waypoint low = free;  // CoM above the finger line: the fork hangs into the ground
  low.fingers = {Vec2(-0.02, 0.01), Vec2(0.02, 0.01)};
  const WaypointCollision hit_ground = world.WaypointCollides(plan, low, gripper);
  CHECK(hit_ground.part == CollisionPart::kGripperBody);
  CHECK(hit_ground.ground);
  CHECK(hit_ground.obstacle.empty());
  CHECK(hit_ground.Describe() == "gripper body hits the ground");

  Plan bad = plan;
  bad.polygon = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  CHECK_THROWS_AS(world.WaypointCollides(bad, free, gripper), InputError);
}

TEST_CASE("the bundled walls block one tipping direction of the beverage container",
          "[collision]") {
  const std::string data = TIPPICK_SOURCE_DATA_DIR;
  const ObjectModel object =
      ReadObjectFile(data + "/objects/beverage_container.yaml", BundledSurfaces());
  const PlanningProblem problem = test::MakeProblem(object, 0.06);
  const GripperGeometry gripper;
  const auto first_collision = [&](const Plan& plan, const CollisionWorld& world) {
    for (const Waypoint& waypoint : plan.waypoints) {
      if (const WaypointCollision hit = world.WaypointCollides(plan, waypoint, gripper)) return hit;
    }
    return WaypointCollision{};
  };
  AnalyticPlannerOptions ccw, cw;
  ccw.try_cw = false;
  cw.try_ccw = false;
  const Plan ccw_plan = PlanAnalytic(problem, ccw);
  const Plan cw_plan = PlanAnalytic(problem, cw);
  REQUIRE(ccw_plan.status == PlanStatus::kSolved);
  REQUIRE(cw_plan.status == PlanStatus::kSolved);

  const CollisionWorld left(ReadSceneFile(data + "/scenes/wall_left.yaml"));
  const CollisionWorld right(ReadSceneFile(data + "/scenes/wall_right.yaml"));
  const CollisionWorld bin(ReadSceneFile(data + "/scenes/bin.yaml"));
  const WaypointCollision ccw_left = first_collision(ccw_plan, left);
  INFO("ccw in wall_left: " << ccw_left.Describe());
  CHECK(ccw_left);
  CHECK_FALSE(first_collision(ccw_plan, right));
  CHECK_FALSE(first_collision(cw_plan, left));
  CHECK(first_collision(cw_plan, right));
  CHECK(first_collision(ccw_plan, bin));
  CHECK(first_collision(cw_plan, bin));
  // The start is clear in all three, fingers and gripper included.
  for (const CollisionWorld* world : {&left, &right, &bin}) {
    CHECK_FALSE(world->WaypointCollides(ccw_plan, ccw_plan.waypoints.front(), gripper));
    CHECK_FALSE(world->WaypointCollides(cw_plan, cw_plan.waypoints.front(), gripper));
  }
}

}  // namespace
}  // namespace tippick
