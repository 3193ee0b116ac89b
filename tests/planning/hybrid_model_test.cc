// Tests of the hybrid quasistatic model of the OMPL search
// (include/tippick/planning/hybrid_model.h). Every expectation is computed in this
// file from the geometry (closed forms for a 50 x 80 mm box, hand-solved circle and
// segment intersections, rotations about the pivot), or by a second route (the
// equilibrium module on hand-built contacts, the plan verifier), never copied from
// the model's output.
#include "planning/hybrid_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "planning/planner_test_util.h"
#include "tippick/errors.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/equilibrium.h"
#include "tippick/planning/collision.h"
#include "tippick/planning/verify.h"

namespace tippick {
namespace {

using hybrid::Action;
using hybrid::Control;
using hybrid::kBroken;
using hybrid::kNoGrasp;
using hybrid::Model;
using hybrid::ModelOptions;
using hybrid::State;
using hybrid::Trace;
using test::MakeObject;
using test::MakeProblem;

// ---------------------------------------------------------------------------------
// The test objects.

// A box 50 mm wide and 80 mm tall, vertex 0 at the body origin:
//   v0 (0, 0), v1 (W, 0), v2 (W, H), v3 (0, H); CoM (W/2, H/2).
// Edges: 0 bottom (+x), 1 right (+y), 2 top (-x), 3 left (-y). Arc length u from v0:
// right face at height y is u = W + y; left face at height y is u = 2W + H + (H - y).
constexpr double kW = 0.05;
constexpr double kH = 0.08;
constexpr double kBoxMass = 0.1;
constexpr double kPerimeter = 2 * (kW + kH);  // 0.26 m
const Vec2 kBoxCom(kW / 2, kH / 2);

ObjectModel Box() { return MakeObject("box", {{0, 0}, {kW, 0}, {kW, kH}, {0, kH}}, kBoxMass); }

// The beverage container of the paper: a trapezoid 70 mm at the base, 58 mm at the top.
ObjectModel Container() {
  return MakeObject("container", {{-0.035, 0}, {0.035, 0}, {0.029, 0.125}, {-0.029, 0.125}}, 0.19);
}

double RightFace(double y) { return kW + y; }
double LeftFace(double y) { return 2 * kW + kH + (kH - y); }

// ---------------------------------------------------------------------------------
// Geometry written out here, independently of the library.

Vec2 Rot(double phi, const Vec2& v) {
  return Vec2(std::cos(phi) * v.x() - std::sin(phi) * v.y(), std::sin(phi) * v.x() + std::cos(phi) * v.y());
}

// p rotated by phi about c.
Vec2 RotAbout(const Vec2& p, const Vec2& c, double phi) { return c + Rot(phi, p - c); }

Vec2 World(const Vec3& pose, const Vec2& p_B) { return Rot(pose.z(), p_B) + Vec2(pose.x(), pose.y()); }
Vec2 Body(const Vec3& pose, const Vec2& p_W) { return Rot(-pose.z(), p_W - Vec2(pose.x(), pose.y())); }

std::vector<Vec2> WorldPolygon(const std::vector<Vec2>& body, const Vec3& pose) {
  std::vector<Vec2> out;
  for (const Vec2& v : body) out.push_back(World(pose, v));
  return out;
}

double SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

double BoundaryDistance(const std::vector<Vec2>& poly, const Vec2& p) {
  double best = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    best = std::min(best, SegmentDistance(p, poly[i], poly[(i + 1) % poly.size()]));
  }
  return best;
}

// Crossing-number test, and more than tol away from the boundary.
bool StrictlyInside(const std::vector<Vec2>& poly, const Vec2& p, double tol = 1e-12) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside && BoundaryDistance(poly, p) > tol;
}

// The point at arc length u along the boundary from vertex 0, with its edge and
// the distances to both ends of that edge.
struct ArcPoint {
  Vec2 p;
  int edge;
  double from_start, to_end, length;
};

ArcPoint AtArc(const std::vector<Vec2>& poly, double u) {
  const int n = static_cast<int>(poly.size());
  for (int i = 0; i < n; ++i) {
    const Vec2& a = poly[static_cast<std::size_t>(i)];
    const Vec2& b = poly[static_cast<std::size_t>((i + 1) % n)];
    const double len = (b - a).norm();
    if (u <= len || i == n - 1) return ArcPoint{a + (u / len) * (b - a), i, u, len - u, len};
    u -= len;
  }
  return ArcPoint{poly[0], 0, 0, 0, 0};
}

// Boundary points delta from c, hand-solved edge by edge (|a + t (b - a) - c| = r),
// ordered by arc length after u.
struct Hit {
  Vec2 p;
  double after;  // arc length from u, forwards, in [0, perimeter)
  double from_start, to_end, length;
};

std::vector<Hit> CircleHits(const std::vector<Vec2>& poly, const Vec2& c, double r, double u) {
  const std::size_t n = poly.size();
  double perimeter = 0;
  for (std::size_t i = 0; i < n; ++i) perimeter += (poly[(i + 1) % n] - poly[i]).norm();
  std::vector<Hit> hits;
  double s0 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], d = poly[(i + 1) % n] - a;
    const double len = d.norm();
    // Foot of c on the line, then +- the half chord.
    const double foot = (c - a).dot(d) / len;
    const double h2 = r * r - ((c - a).squaredNorm() - foot * foot);
    if (h2 >= 0) {
      for (const double t : {foot - std::sqrt(h2), foot + std::sqrt(h2)}) {
        if (t < 0 || t > len) continue;
        const Vec2 p = a + (t / len) * d;
        bool seen = false;
        for (const Hit& h : hits) seen = seen || (h.p - p).norm() < 1e-9;
        if (seen) continue;
        hits.push_back(Hit{p, std::fmod(s0 + t - u + 2 * perimeter, perimeter), t, len - t, len});
      }
    }
    s0 += len;
  }
  std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) { return x.after < y.after; });
  return hits;
}

// Corners of the gripper body beyond the finger tips (collision.h, GripperGeometry):
// a bar standoff..standoff + thickness from the finger line on the side away from the
// CoM, spanning both fingers plus a radius at each end, and a shaft as wide as a
// finger from each finger to the bar.
std::vector<Vec2> GripperCorners(const Vec2& f1, const Vec2& f2, const Vec2& com, double r,
                                 const GripperGeometry& g = GripperGeometry{}) {
  const Vec2 span = f2 - f1;
  const Vec2 along = span.normalized();
  const Vec2 left(-along.y(), along.x());
  const double side = span.x() * (com - f1).y() - span.y() * (com - f1).x();
  const Vec2 away = side > 0 ? Vec2(-left) : left;
  std::vector<Vec2> corners;
  for (const double t : {-r, span.norm() + r}) {
    for (const double o : {g.standoff, g.standoff + g.bar_thickness}) corners.push_back(f1 + t * along + o * away);
  }
  for (const Vec2& f : {f1, f2}) {
    for (const double t : {-r, r}) {
      for (const double o : {0.0, g.standoff}) corners.push_back(f + t * along + o * away);
    }
  }
  return corners;
}

double GripperLowest(const Vec2& f1, const Vec2& f2, const Vec2& com, double r) {
  double lowest = INFINITY;
  for (const Vec2& c : GripperCorners(f1, f2, com, r)) lowest = std::min(lowest, c.y());
  return lowest;
}

// Control parameter a of an approach that puts finger 1 at arc length u.
double ApproachA(double u, double perimeter) { return 2 * u / perimeter - 1; }

// ---------------------------------------------------------------------------------
// Bitwise comparisons, for determinism.

bool Same(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}
bool Same(const Vec2& a, const Vec2& b) { return Same(a.x(), b.x()) && Same(a.y(), b.y()); }
bool Same(const Vec3& a, const Vec3& b) { return Same(a.x(), b.x()) && Same(a.y(), b.y()) && Same(a.z(), b.z()); }
bool Same(const State& a, const State& b) {
  return Same(a.theta, b.theta) && Same(a.x, b.x) && Same(a.u, b.u) && a.grasp == b.grasp && a.pivot == b.pivot;
}
bool Same(const Trace& a, const Trace& b) {
  if (a.steps.size() != b.steps.size() || a.waypoints.size() != b.waypoints.size()) return false;
  if (a.regrasps != b.regrasps || !Same(a.min_margin, b.min_margin)) return false;
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    const PlanStep &x = a.steps[k], &y = b.steps[k];
    if (x.kind != y.kind || x.type != y.type || x.pivot != y.pivot || x.direction != y.direction ||
        !Same(x.pole, y.pole) || x.about != y.about || x.from_edge != y.from_edge || x.to_edge != y.to_edge) {
      return false;
    }
  }
  for (std::size_t k = 0; k < a.waypoints.size(); ++k) {
    const Waypoint &x = a.waypoints[k], &y = b.waypoints[k];
    if (!Same(x.t, y.t) || x.step != y.step || !Same(x.object_pose, y.object_pose) ||
        !Same(x.fingers[0], y.fingers[0]) || !Same(x.fingers[1], y.fingers[1]) ||
        x.contacts.size() != y.contacts.size()) {
      return false;
    }
    for (std::size_t c = 0; c < x.contacts.size(); ++c) {
      const PlanContact &p = x.contacts[c], &q = y.contacts[c];
      if (p.with != q.with || !Same(p.point, q.point) || !Same(p.normal, q.normal) || !Same(p.mu, q.mu)) return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------
// Helpers on the model.

// The approach that puts finger 1 at arc length u and finger 2 at the body point
// f2_B (b is searched over [-1, 1]; the mode numbering is not assumed).
State Grasp(const Model& model, const State& start, double u, const Vec2& f2_B, Trace* trace = nullptr) {
  const double a = ApproachA(u, model.perimeter());
  for (int k = 0; k <= 80; ++k) {
    const double b = -1.0 + 2.0 * k / 80;
    Trace t;
    const State s = model.Apply(start, Control{Action::kApproach, a, b}, &t);
    if (s.grasp == kBroken) continue;
    if ((Body(model.Pose(s), t.waypoints.back().fingers[1]) - f2_B).norm() < 1e-9) {
      if (trace) *trace = t;
      return s;
    }
  }
  FAIL("no approach puts finger 2 at (" << f2_B.x() << ", " << f2_B.y() << ")");
  return start;
}

// The density and rigidity every recorded motion must have.
void CheckTraceDensity(const Trace& trace, const ModelOptions& o, double delta) {
  for (std::size_t k = 0; k < trace.waypoints.size(); ++k) {
    const Waypoint& w = trace.waypoints[k];
    INFO("waypoint " << k);
    CHECK((w.fingers[0] - w.fingers[1]).norm() == Approx(delta).margin(1e-9));
    REQUIRE(w.step >= 0);
    REQUIRE(w.step < static_cast<int>(trace.steps.size()));
    if (k == 0) continue;
    const Waypoint& p = trace.waypoints[k - 1];
    CHECK(w.step >= p.step);
    CHECK(w.t >= p.t);
    CHECK(std::abs(w.object_pose.z() - p.object_pose.z()) <= o.max_rotation + 1e-12);
    CHECK((w.object_pose.head<2>() - p.object_pose.head<2>()).norm() <= o.max_travel + 1e-12);
    for (int f = 0; f < 2; ++f) CHECK((w.fingers[f] - p.fingers[f]).norm() <= o.max_travel + 1e-12);
  }
}

Plan PlanOf(const PlanningProblem& p, const Trace& trace) {
  Plan plan = PlanSkeleton(p, "test", 0);
  plan.steps = trace.steps;
  plan.waypoints = trace.waypoints;
  return plan;
}

// The box's start pose at start_x = 0: resting on the bottom edge, CoM at x = 0.
const Vec3 kBoxStartPose(-kW / 2, 0.0, 0.0);

// ---------------------------------------------------------------------------------
// 1. Start states

TEST_CASE("start states rest on the object's own bottom edge, CoM at start_x", "[hybrid]") {
  for (const double start_x : {0.0, 0.1, -0.037}) {
    for (const ObjectModel& object : {Box(), Container()}) {
      INFO(object.name << ", start_x " << start_x);
      PlanningProblem problem = MakeProblem(object, 0.06);
      problem.scene.start_x = start_x;
      const Model model(problem);
      const std::vector<Vec2>& poly = problem.object.polygon.vertices();
      REQUIRE(poly.size() == 4);
      CHECK(model.vertex_count() == 4);
      double perimeter = 0;
      for (std::size_t i = 0; i < 4; ++i) perimeter += (poly[(i + 1) % 4] - poly[i]).norm();
      CHECK(model.perimeter() == Approx(perimeter).margin(1e-15));

      // Every edge of these convex outlines has the CoM's foot strictly inside it
      // (box: the midpoints; container: 62 mm up its 125 mm sides), so all 4 are starts.
      int stable = 0;
      for (std::size_t i = 0; i < 4; ++i) {
        const Vec2 a = poly[i], d = poly[(i + 1) % 4] - a;
        const double t = (problem.object.com - a).dot(d) / d.squaredNorm();
        stable += t > 0 && t < 1;
      }
      REQUIRE(stable == 4);
      const std::vector<State> starts = model.StartStates();
      CHECK(starts.size() == 4);

      for (std::size_t k = 0; k < starts.size(); ++k) {
        const State& s = starts[k];
        INFO("start " << k);
        CHECK(s.grasp == kNoGrasp);
        CHECK(model.IsValid(s));
        CHECK_FALSE(model.IsLifted(s));
        const Vec3 pose = model.Pose(s);
        const std::vector<Vec2> w = WorldPolygon(poly, pose);
        int on_ground = 0;
        for (const Vec2& v : w) {
          CHECK(v.y() >= -1e-12);
          on_ground += std::abs(v.y()) <= 1e-12;
        }
        CHECK(on_ground == 2);
        // The pivot is on the ground at x, and it is the left end of the resting edge.
        const Vec2 pivot = w[static_cast<std::size_t>(s.pivot)];
        CHECK(pivot.y() == Approx(0).margin(1e-12));
        CHECK(pivot.x() == Approx(s.x).margin(1e-12));
        for (const Vec2& v : w) {
          if (std::abs(v.y()) <= 1e-12) CHECK(v.x() >= pivot.x() - 1e-12);
        }
        CHECK(World(pose, problem.object.com).x() == Approx(start_x).margin(1e-12));
      }
      // The first is the object's own bottom: edge 0, v0 and v1 on the ground, upright.
      const State& first = starts.front();
      const Vec3 pose = model.Pose(first);
      CHECK(first.pivot == 0);
      CHECK(std::abs(std::remainder(pose.z(), 2 * kPi)) < 1e-15);
      CHECK(World(pose, poly[0]).y() == Approx(0).margin(1e-12));
      CHECK(World(pose, poly[1]).y() == Approx(0).margin(1e-12));
      CHECK(World(pose, poly[0]).x() == Approx(start_x + (poly[0].x() - problem.object.com.x())).margin(1e-12));
    }
  }
}

TEST_CASE("a named rest edge gives that start only; an unstable one throws", "[hybrid]") {
  PlanningProblem problem = MakeProblem(Box(), 0.052);
  problem.rest_edge = 2;  // the top face: upside down, theta = pi
  const Model model(problem);
  const std::vector<State> starts = model.StartStates();
  REQUIRE(starts.size() == 1);
  CHECK(starts[0].pivot == 2);
  const Vec3 pose = model.Pose(starts[0]);
  CHECK(std::abs(std::remainder(pose.z() - kPi, 2 * kPi)) < 1e-12);
  // Upside down with the CoM at x = 0: v2 (W, H) at (-W/2, 0), v3 (0, H) at (W/2, 0).
  CHECK((World(pose, Vec2(kW, kH)) - Vec2(-kW / 2, 0)).norm() < 1e-12);
  CHECK((World(pose, Vec2(0.0, kH)) - Vec2(kW / 2, 0)).norm() < 1e-12);
  CHECK(model.IsValid(starts[0]));

  // A right triangle with the CoM given right above the corner of its base: the base
  // is not a stable resting edge (the CoM's foot is its end point).
  const Vec2 com(0.0, 0.02);
  PlanningProblem tri = MakeProblem(MakeObject("tri", {{0, 0}, {0.06, 0}, {0, 0.08}}, 0.1, &com), 0.05);
  tri.rest_edge = 0;
  CHECK_THROWS_AS(Model(tri).StartStates(), InputError);
  // Its hypotenuse (edge 1, foot at 52 of 100 mm) is stable.
  tri.rest_edge = 1;
  CHECK(Model(tri).StartStates().size() == 1);
  // No such edge at all.
  problem.rest_edge = 7;
  CHECK_THROWS_AS(Model(problem).StartStates(), InputError);
}

TEST_CASE("invalid problems are rejected by the model's constructor", "[hybrid]") {
  CHECK_THROWS_AS(Model(MakeProblem(Box(), 0.0)), InputError);
  CHECK_THROWS_AS(Model(MakeProblem(Box(), -0.05)), InputError);
  CHECK_THROWS_AS(Model(MakeProblem(Box(), NAN)), InputError);
  CHECK_THROWS_AS(Model(MakeProblem(Box(), 0.05, -0.1)), InputError);
  CHECK_THROWS_AS(Model(MakeProblem(Box(), 0.05, 0.9, -0.5)), InputError);
  PlanningProblem p = MakeProblem(Box(), 0.05);
  p = MakeProblem(Box(), 0.05);
  p.scene.start_x = INFINITY;
  CHECK_THROWS_AS(Model(p), InputError);
}

TEST_CASE("IsValid on hand-made states", "[hybrid]") {
  const Model model(MakeProblem(Box(), 0.052));
  const State start = model.StartStates().front();
  REQUIRE(model.IsValid(start));
  // Turned CCW about the right bottom corner: v0 goes below the ground.
  State s = start;
  s.pivot = 1;
  s.x = kW / 2;
  s.theta = 0.1;
  CHECK_FALSE(model.IsValid(s));
  // On its left corner, tipped 0.1 rad, no fingers: the CoM is right of the pivot and
  // the ground alone cannot hold it.
  s.pivot = 0;
  s.x = -kW / 2;
  CHECK_FALSE(model.IsValid(s));
  // Balanced exactly: CoM above the corner, at theta = atan(W / H) (the CoM's angle
  // from the bottom edge is atan(H / W)).
  s.theta = std::atan(kW / kH);
  CHECK(model.IsValid(s));
  s.theta = std::atan(kW / kH) + 0.01;
  CHECK_FALSE(model.IsValid(s));
  // Broken, out-of-range pivots, lifted without fingers, a grasp mode that does not exist.
  s = start;
  s.grasp = kBroken;
  CHECK_FALSE(model.IsValid(s));
  s = start;
  s.pivot = 8;
  CHECK_FALSE(model.IsValid(s));
  s.pivot = -1;
  CHECK_FALSE(model.IsValid(s));
  s = start;
  s.pivot = 4;  // lifted, no grasp
  CHECK_FALSE(model.IsValid(s));
  // Finger 1 on the right face at 40 mm: 4 boundary points are 52 mm away (see the
  // approach test), so mode 4 does not exist.
  s = start;
  s.u = RightFace(0.04);
  s.grasp = 4;
  CHECK_FALSE(model.IsValid(s));
  s.grasp = 1;  // the left face at 54.3 mm: a fine grasp of the resting box
  CHECK(model.IsValid(s));
  // Pose of a lifted state: the same pose raised by lift_height.
  State lifted = s;
  lifted.pivot = s.pivot + 4;
  CHECK(model.IsLifted(lifted));
  const Vec3 d = model.Pose(lifted) - model.Pose(s);
  CHECK(d.x() == 0.0);
  CHECK(d.z() == 0.0);
  CHECK(d.y() == Approx(ModelOptions{}.lift_height).margin(1e-15));
}

// ---------------------------------------------------------------------------------
// 2. Approach

// Finger 1 on the right face at y1 = 60 mm, finger 2 at 52 mm: the circle about
// (W, y1) meets the top face at x = W - sqrt(d^2 - (H - y1)^2) = 2 mm, the left face at
// y1 +- sqrt(d^2 - W^2) = y1 +- 14.3 mm and the right face again at y1 - d = 8 mm (the
// bottom is more than d below); in boundary order after u = W + y1: top, left upper,
// left lower, right. The finger line passes above the CoM in all four, so the gripper
// body is above it too, far from the ground (checked by hand below).
TEST_CASE("approach: finger 1 at arc length (a + 1) / 2 * perimeter, finger 2 delta away on the boundary",
          "[hybrid]") {
  const double delta = 0.052;
  const PlanningProblem problem = MakeProblem(Box(), delta);
  const Model model(problem);
  const State start = model.StartStates().front();
  REQUIRE(model.Pose(start).isApprox(kBoxStartPose, 1e-15));
  CHECK(model.perimeter() == Approx(kPerimeter).margin(1e-15));
  const std::vector<Vec2> box_W = WorldPolygon(problem.object.polygon.vertices(), kBoxStartPose);

  const double y1 = 0.06;
  const double side = std::sqrt(delta * delta - kW * kW);  // 14.28 mm
  const std::vector<Vec2> modes = {
      {kW - std::sqrt(delta * delta - (kH - y1) * (kH - y1)), kH},
      {0.0, y1 + side},
      {0.0, y1 - side},
      {kW, y1 - delta},
  };
  for (const Vec2& m : modes) {
    REQUIRE(GripperLowest(World(kBoxStartPose, Vec2(kW, y1)), World(kBoxStartPose, m),
                          World(kBoxStartPose, kBoxCom), problem.gripper.finger_radius) > 0.003);
  }
  const double a = ApproachA(RightFace(y1), kPerimeter);
  int last_grasp = -1;
  std::vector<bool> seen(4, false);
  for (int k = 0; k <= 40; ++k) {
    const double b = -1.0 + 2.0 * k / 40;
    INFO("b = " << b);
    Trace trace;
    const State s = model.Apply(start, Control{Action::kApproach, a, b}, &trace);
    REQUIRE(s.grasp >= 0);
    REQUIRE(s.grasp < 4);
    CHECK(s.grasp >= last_grasp);  // b sweeps the modes in boundary order
    if (k == 0) CHECK(s.grasp == 0);
    last_grasp = s.grasp;
    seen[static_cast<std::size_t>(s.grasp)] = true;
    CHECK(s.u == Approx(RightFace(y1)).margin(1e-12));
    CHECK(s.pivot == start.pivot);
    CHECK(s.theta == start.theta);
    CHECK(s.x == start.x);
    CHECK(model.IsValid(s));
    REQUIRE(trace.steps.size() == 1);
    CHECK(trace.steps[0].kind == StepKind::kApproach);
    REQUIRE(trace.waypoints.size() == 1);
    const Waypoint& w = trace.waypoints[0];
    CHECK(w.step == 0);
    CHECK(w.object_pose.isApprox(kBoxStartPose, 1e-15));
    const Vec2 f1 = w.fingers[0], f2 = w.fingers[1];
    CHECK((f1 - World(kBoxStartPose, Vec2(kW, y1))).norm() < 1e-12);
    CHECK((f2 - World(kBoxStartPose, modes[static_cast<std::size_t>(s.grasp)])).norm() < 1e-12);
    CHECK((f1 - f2).norm() == Approx(delta).margin(1e-9));
    CHECK(BoundaryDistance(box_W, f1) < 1e-9);
    CHECK(BoundaryDistance(box_W, f2) < 1e-9);
    // GoalDistance: finger 1's normal is horizontal (pi / 2 from the vertical), finger
    // 2's horizontal or, on the top, straight down (pi).
    CHECK(model.GoalDistance(s) == Approx(kPi / 2).margin(1e-12));
    // The first waypoint lists both ground vertices and both fingers.
    int ground = 0, fingers = 0;
    for (const PlanContact& c : w.contacts) {
      ground += c.with == Body::kGround;
      fingers += c.with == Body::kFinger1 || c.with == Body::kFinger2;
    }
    CHECK(ground == 2);
    CHECK(fingers == 2);
  }
  CHECK(seen == std::vector<bool>(4, true));
  CHECK(last_grasp == 3);  // b = 1 selects the last mode

  // From 40 mm up, the last point 52 mm on is on the bottom face, on the ground:
  // finger 2 below its radius, so b = 1 is refused.
  const double y_low = 0.04;
  REQUIRE(y_low < delta);
  CHECK(model.Apply(start, Control{Action::kApproach, ApproachA(RightFace(y_low), kPerimeter), 1.0}).grasp ==
        kBroken);

  SECTION("an approach from a grasped state is refused") {
    const State grasped = Grasp(model, start, RightFace(y1), modes[1]);
    CHECK(model.Apply(grasped, Control{Action::kApproach, a, -1}).grasp == kBroken);
    CHECK(model.Apply(grasped, Control{Action::kApproach, 0.3, 0.3}).grasp == kBroken);
  }
}

TEST_CASE("approach: corners and the ground are refused", "[hybrid]") {
  const Model model(MakeProblem(Box(), 0.052));
  const State start = model.StartStates().front();
  auto approach = [&](double u, double b = -1.0, Trace* trace = nullptr) {
    return model.Apply(start, Control{Action::kApproach, ApproachA(u, kPerimeter), b}, trace);
  };
  // Finger 1 on a corner.
  for (const double u : {0.0, kW, kW + kH, 2 * kW + kH}) {
    INFO("u = " << u);
    for (const double b : {-1.0, 0.0, 1.0}) CHECK(approach(u, b).grasp == kBroken);
  }
  CHECK(model.Apply(start, Control{Action::kApproach, -1.0, 0.0}).grasp == kBroken);  // u = 0
  CHECK(model.Apply(start, Control{Action::kApproach, 1.0, 0.0}).grasp == kBroken);   // u = perimeter = 0
  // ContactInset of the 80 mm side is 0.5 mm: 0.4 mm below the top corner is refused,
  // 0.6 mm below it works (finger 2 first on the left face at y1 - sqrt(d^2 - W^2)).
  REQUIRE(ContactInset(kH) == Approx(0.0005).margin(1e-15));
  for (const double b : {-1.0, 0.0, 1.0}) CHECK(approach(RightFace(kH - 0.0004), b).grasp == kBroken);
  Trace trace;
  const State ok = approach(RightFace(kH - 0.0006), -1.0, &trace);
  REQUIRE(ok.grasp != kBroken);
  CHECK((Body(kBoxStartPose, trace.waypoints.back().fingers[1]) -
         Vec2(0.0, kH - 0.0006 - std::sqrt(0.052 * 0.052 - kW * kW)))
            .norm() < 1e-12);
  // Finger 1 on the bottom face, or on the right face below the finger radius (4 mm).
  for (const double b : {-1.0, 0.0, 1.0}) {
    CHECK(approach(0.025, b).grasp == kBroken);
    CHECK(approach(RightFace(0.003), b).grasp == kBroken);
  }
  // 5 mm up the right face is fine: the first point 52 mm on is up the same face.
  trace = Trace{};
  const State low = approach(RightFace(0.005), -1.0, &trace);
  REQUIRE(low.grasp != kBroken);
  CHECK((Body(kBoxStartPose, trace.waypoints.back().fingers[1]) - Vec2(kW, 0.057)).norm() < 1e-12);
  // Fingers farther apart than the box's diagonal (94 mm) touch it nowhere together.
  const Model wide(MakeProblem(Box(), 0.2));
  const State wide_start = wide.StartStates().front();
  for (int k = 0; k < 20; ++k) {
    CHECK(wide.Apply(wide_start, Control{Action::kApproach, -0.95 + 0.1 * k, 0.0}).grasp == kBroken);
  }
}

TEST_CASE("approach on the container: finger 1 where a puts it, finger 2 a hand-solved point",
          "[hybrid]") {
  for (const double delta : {0.06, 0.066, 0.03}) {
    INFO("delta " << delta);
    const PlanningProblem problem = MakeProblem(Container(), delta);
    const Model model(problem);
    const State start = model.StartStates().front();
    const std::vector<Vec2>& poly = problem.object.polygon.vertices();
    const Vec3 pose = model.Pose(start);
    // CoM at x = 0 and the base centre is the body origin: the pose is the identity.
    REQUIRE(pose.isZero(1e-15));
    const std::vector<Vec2> poly_W = WorldPolygon(poly, pose);
    std::mt19937 rng(20240611u);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int solved = 0;
    for (int k = 0; k < 300; ++k) {
      const double a = unit(rng);
      const double b = k % 2 == 0 ? -1.0 : 1.0;  // the first or the last point after u
      const double u = (a + 1) / 2 * model.perimeter();
      const ArcPoint f1 = AtArc(poly, u);
      const std::vector<Hit> hits = CircleHits(poly, f1.p, delta, u);
      auto fits = [&](const Vec2& p, double from_start, double to_end, double length) {
        const double inset = std::min(0.0005, 0.05 * length);
        return from_start >= inset && to_end >= inset && World(pose, p).y() >= problem.gripper.finger_radius;
      };
      bool expect = fits(f1.p, f1.from_start, f1.to_end, f1.length) && !hits.empty();
      Hit want{};
      if (!hits.empty()) {
        want = b < 0 ? hits.front() : hits.back();
        expect = expect && fits(want.p, want.from_start, want.to_end, want.length);
      }
      Trace trace;
      const State s = model.Apply(start, Control{Action::kApproach, a, b}, &trace);
      INFO("a " << a << " u " << u << " b " << b << " hits " << hits.size());
      CHECK((s.grasp != kBroken) == expect);
      if (s.grasp == kBroken || !expect) continue;
      ++solved;
      CHECK(s.u == Approx(u).margin(1e-12));
      const Vec2 p1 = trace.waypoints.back().fingers[0], p2 = trace.waypoints.back().fingers[1];
      CHECK((p1 - World(pose, f1.p)).norm() < 1e-12);
      CHECK((p2 - World(pose, want.p)).norm() < 1e-9);
      CHECK((p1 - p2).norm() == Approx(delta).margin(1e-9));
      CHECK(BoundaryDistance(poly_W, p1) < 1e-9);
      CHECK(BoundaryDistance(poly_W, p2) < 1e-9);
      CHECK(model.IsValid(s));
    }
    CHECK(solved > 20);
  }
}

// The box's only antipodal pair at 52 mm with finger friction 0.5 is across the side
// faces (50 mm apart: 50 <= 52 <= 50 sqrt(1 + 0.25) = 55.9; the top and bottom are 80
// mm apart and adjacent faces are perpendicular). Which grasped starts there are is
// predicted here from the pairs' points: on every start, both assignments, kept when
// both fingers are away from the corners and above their radius and the gripper's bar
// and shafts are above the ground (resting, the ground alone holds the object).
TEST_CASE("grasped start states: the antipodal grasps on the resting starts, recorded as approaches", "[hybrid]") {
  for (const ObjectModel& object : {Box(), Container()}) {
    INFO(object.name);
    const double delta = object.name == "box" ? 0.052 : 0.06;
    const PlanningProblem problem = MakeProblem(object, delta);
    const Model model(problem);
    const double r = problem.gripper.finger_radius;
    const std::vector<Vec2>& poly = problem.object.polygon.vertices();
    const std::vector<State> starts = model.StartStates();
    const std::vector<State> grasped = model.GraspedStartStates(starts);
    const std::vector<AntipodalPair> pairs = FindAntipodalPairs(problem.object.polygon, delta, problem.mu_finger);
    REQUIRE_FALSE(pairs.empty());
    if (object.name == "box") {
      REQUIRE(pairs.size() == 1);
      CHECK(pairs[0].edge_a == 1);
      CHECK(pairs[0].edge_b == 3);
    }
    // The fingers of each grasped state, from its recorded approach.
    std::vector<std::array<Vec2, 2>> fingers;
    for (const State& g : grasped) {
      CHECK(model.IsValid(g));
      CHECK(g.grasp >= 0);
      CHECK(g.grasp < hybrid::kMaxModes);
      Trace t;
      REQUIRE(model.RecordApproach(g, &t));
      REQUIRE(t.steps.size() == 1);
      CHECK(t.steps[0].kind == StepKind::kApproach);
      REQUIRE(t.waypoints.size() == 1);
      CHECK(t.waypoints[0].object_pose == model.Pose(g));
      fingers.push_back(t.waypoints[0].fingers);
    }
    auto fits = [&](const Vec2& p_B, int edge, const Vec2& p_W) {
      const Vec2 a = poly[static_cast<std::size_t>(edge)], b = poly[static_cast<std::size_t>((edge + 1) % 4)];
      const double inset = std::min(0.0005, 0.05 * (b - a).norm());
      return (p_B - a).norm() >= inset && (p_B - b).norm() >= inset && p_W.y() >= r;
    };
    std::size_t predicted = 0;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      const State& start = starts[k];
      const Vec3 pose = model.Pose(start);
      for (const AntipodalPair& pair : pairs) {
        CHECK((pair.point_a - pair.point_b).norm() == Approx(delta).margin(1e-9));
        for (int assign = 0; assign < 2; ++assign) {
          const Vec2 p1 = assign == 0 ? pair.point_a : pair.point_b, p2 = assign == 0 ? pair.point_b : pair.point_a;
          const int e1 = assign == 0 ? pair.edge_a : pair.edge_b, e2 = assign == 0 ? pair.edge_b : pair.edge_a;
          const Vec2 f1 = World(pose, p1), f2 = World(pose, p2);
          const double low = GripperLowest(f1, f2, World(pose, problem.object.com), r);
          INFO("start " << k << " assignment " << assign << ", gripper lowest " << low);
          if (std::abs(low) < 1e-6) continue;  // a graze: either answer would do
          const bool want = fits(p1, e1, f1) && fits(p2, e2, f2) && low > 0;
          int found = 0;
          for (std::size_t j = 0; j < grasped.size(); ++j) {
            const State& g = grasped[j];
            if (g.pivot != start.pivot || g.theta != start.theta || g.x != start.x) continue;
            if ((fingers[j][0] - f1).norm() < 1e-9 && (fingers[j][1] - f2).norm() < 1e-9) {
              ++found;
              // A second route to the same state: the approach with a from its u.
              double arc = (p1 - poly[static_cast<std::size_t>(e1)]).norm();  // finger 1's u by hand
              for (int e = 0; e < e1; ++e) {
                arc += (poly[static_cast<std::size_t>(e + 1)] - poly[static_cast<std::size_t>(e)]).norm();
              }
              CHECK(g.u == Approx(arc).margin(1e-12));
              bool reached = false;
              for (int q = 0; q <= 80 && !reached; ++q) {
                const State via =
                    model.Apply(start, Control{Action::kApproach, ApproachA(g.u, model.perimeter()), -1.0 + q / 40.0});
                reached = via.grasp == g.grasp && std::abs(via.u - g.u) < 1e-12;
              }
              CHECK(reached);
            }
          }
          CHECK(found == (want ? 1 : 0));
          predicted += want;
        }
      }
    }
    CHECK(grasped.size() == predicted);
    if (object.name == "box") CHECK(predicted >= 2);  // at least both assignments upright
    // Not a grasped resting state: no record.
    Trace untouched;
    State bad = grasped.empty() ? starts[0] : grasped[0];
    bad.grasp = kBroken;
    CHECK_FALSE(model.RecordApproach(bad, &untouched));
    bad = starts[0];  // no grasp
    CHECK_FALSE(model.RecordApproach(bad, &untouched));
    if (!grasped.empty()) {
      bad = grasped[0];
      bad.pivot += model.vertex_count();  // lifted
      CHECK_FALSE(model.RecordApproach(bad, &untouched));
    }
    CHECK(untouched.steps.empty());
    CHECK(untouched.waypoints.empty());
  }
}

// ---------------------------------------------------------------------------------
// 3. Tip

// Finger 1 on the right face at 40 mm, finger 2 on the left face at 54.3 mm (52 mm
// apart). The right finger can push the box CCW over its left corner (the CoM is to
// the right, so the tip needs a CCW push: the right face's normal force has moment arm
// y1 about v0); the left finger can push it CW over its right corner.
struct SideGrasp {
  double delta = 0.052;
  double y1 = 0.04;
  double y2 = 0.04 + std::sqrt(0.052 * 0.052 - kW * kW);
};

TEST_CASE("tip: rotation about the left corner (ccw) or the right corner (cw), in closed form", "[hybrid]") {
  const SideGrasp g;
  const PlanningProblem problem = MakeProblem(Box(), g.delta);
  ModelOptions options;
  options.tip_clearance = 0.0;  // both fingers ride on the box (the standoff: its own test)
  const Model model(problem, options);
  const State start = model.StartStates().front();
  Trace approach;
  const State grasped = Grasp(model, start, RightFace(g.y1), Vec2(0.0, g.y2), &approach);
  const std::array<Vec2, 2> fingers0 = approach.waypoints.back().fingers;
  const std::vector<Vec2>& poly = problem.object.polygon.vertices();

  for (const double phi : {0.2, -0.2, 0.35, -0.35, 0.05, -0.013}) {
    INFO("phi " << phi);
    const Vec2 pivot = phi > 0 ? Vec2(-kW / 2, 0) : Vec2(kW / 2, 0);
    Trace trace;
    const State s = model.Apply(grasped, Control{Action::kTip, phi / options.max_tip, 0}, &trace);
    REQUIRE(s.grasp == grasped.grasp);
    CHECK(model.IsValid(s));
    CHECK(s.u == grasped.u);
    CHECK(s.pivot == (phi > 0 ? 0 : 1));
    CHECK(s.x == Approx(pivot.x()).margin(1e-12));
    CHECK(s.theta == Approx(phi).margin(1e-12));
    const Vec3 pose = model.Pose(s);
    CHECK(pose.z() == Approx(phi).margin(1e-12));
    for (const Vec2& v : poly) {
      CHECK((World(pose, v) - RotAbout(World(kBoxStartPose, v), pivot, phi)).norm() < 1e-12);
    }
    CHECK((World(pose, kBoxCom) - RotAbout(World(kBoxStartPose, kBoxCom), pivot, phi)).norm() < 1e-12);
    REQUIRE_FALSE(trace.waypoints.empty());
    for (int f = 0; f < 2; ++f) {
      CHECK((trace.waypoints.back().fingers[f] - RotAbout(fingers0[f], pivot, phi)).norm() < 1e-12);
    }
    CHECK(trace.waypoints.back().object_pose.isApprox(pose, 1e-12));
    // Every waypoint: the pivot vertex at the pole, the rest a rotation about it.
    const Vec2 pivot_B = poly[phi > 0 ? 0 : 1];
    for (const Waypoint& w : trace.waypoints) {
      CHECK((World(w.object_pose, pivot_B) - pivot).norm() < 1e-12);
      for (int f = 0; f < 2; ++f) {
        CHECK((w.fingers[f] - RotAbout(fingers0[f], pivot, w.object_pose.z())).norm() < 1e-12);
      }
    }
    // One tip step: these angles stay short of the CoM crossing over the pivot
    // (atan(W / H) = 0.559 rad), so the CoM stays on its side: right of the left
    // corner (type I, a CCW couple), left of the right corner (type II).
    REQUIRE(trace.steps.size() == 1);
    const PlanStep& step = trace.steps[0];
    CHECK(step.kind == StepKind::kTip);
    CHECK(step.direction == (phi > 0 ? TurnDirection::kCcw : TurnDirection::kCw));
    CHECK(step.pivot == (phi > 0 ? 0 : 1));
    CHECK((step.pole - pivot).norm() < 1e-12);
    CHECK(step.type == (phi > 0 ? TipType::kI : TipType::kII));
    // Enough waypoints for 1 degree each.
    CHECK(trace.waypoints.size() >= static_cast<std::size_t>(std::ceil(std::abs(phi) / options.max_rotation)));
    CheckTraceDensity(trace, options, g.delta);
  }

  SECTION("two tips of phi/2 end where one tip of phi does") {
    const State one = model.Apply(grasped, Control{Action::kTip, 0.6, 0});
    const State half = model.Apply(grasped, Control{Action::kTip, 0.3, 0});
    const State two = model.Apply(half, Control{Action::kTip, 0.3, 0});
    REQUIRE(one.grasp != kBroken);
    REQUIRE(two.grasp != kBroken);
    CHECK(two.theta == Approx(one.theta).margin(1e-12));
    CHECK(two.pivot == one.pivot);
    CHECK(model.Pose(two).isApprox(model.Pose(one), 1e-12));
  }
  SECTION("a zero tip is no operation") {
    CHECK(model.Apply(grasped, Control{Action::kTip, 0.0, 0}).grasp == kBroken);
  }
  SECTION("tipping needs fingers") { CHECK(model.Apply(start, Control{Action::kTip, 0.5, 0}).grasp == kBroken); }
}

// The idle finger stands off while the box tips (ModelOptions::tip_clearance). Tipping
// CCW about v0 with the CoM right of it, only the right face's finger (finger 1: its
// push -x at height y1 has the moment y1 F about v0, CCW) can hold the box; the left
// face's push (+x) turns it CW. So finger 2 stands off: the gripper turns about finger 1
// until finger 2 is 0.2-0.21 mm off the left face (the faces are 2 mm narrower than
// delta, so the whole clearance is reached), with the box still, and stays so.
TEST_CASE("tip: the finger the box does not need stands off, the gripper turned about the holder", "[hybrid]") {
  const SideGrasp g;
  const PlanningProblem problem = MakeProblem(Box(), g.delta);
  const ModelOptions options;
  REQUIRE(options.tip_clearance == 0.0002);
  const Model model(problem, options);
  const State start = model.StartStates().front();
  Trace trace;
  const State grasped = Grasp(model, start, RightFace(g.y1), Vec2(0.0, g.y2), &trace);
  const std::array<Vec2, 2> fingers0 = trace.waypoints.back().fingers;
  const std::size_t first = trace.waypoints.size();
  const double phi = 0.35;  // short of the CoM crossing over v0, at atan(W / H) = 0.559 rad
  const State s = model.Apply(grasped, Control{Action::kTip, phi / options.max_tip, 0}, &trace);
  REQUIRE(s.grasp == grasped.grasp);
  CHECK(s.theta == Approx(phi).margin(1e-12));  // the search's state: as without the standoff
  const Vec2 pivot(-kW / 2, 0);
  const std::vector<Vec2>& body = problem.object.polygon.vertices();
  int off = 0, turning = 0;
  for (std::size_t k = first; k < trace.waypoints.size(); ++k) {
    const Waypoint& w = trace.waypoints[k];
    INFO("waypoint " << k);
    CHECK((w.fingers[0] - RotAbout(fingers0[0], pivot, w.object_pose.z())).norm() < 1e-12);
    bool on1 = false, on2 = false;
    for (const PlanContact& c : w.contacts) {
      on1 = on1 || c.with == Body::kFinger1;
      on2 = on2 || c.with == Body::kFinger2;
    }
    CHECK(on1);
    const std::vector<Vec2> poly = WorldPolygon(body, w.object_pose);
    if (on2) {
      CHECK((w.fingers[1] - RotAbout(fingers0[1], pivot, w.object_pose.z())).norm() < 1e-12);
    } else {
      ++off;
      const double gap = BoundaryDistance(poly, w.fingers[1]);
      CHECK_FALSE(StrictlyInside(poly, w.fingers[1], 0.0));
      CHECK(gap <= 1.05 * options.tip_clearance * (1 + 1e-9));
      if (w.object_pose == trace.waypoints[k - 1].object_pose) {
        ++turning;  // the gripper turning, the box still
      } else {
        CHECK(gap >= options.tip_clearance * (1 - 1e-9));
      }
    }
    // The listed contacts hold the box (the equilibrium module on them).
    std::vector<Contact> contacts;
    for (const PlanContact& c : w.contacts) contacts.push_back(Contact{c.point, c.normal, c.mu});
    CHECK(CheckEquilibrium(contacts, kBoxMass, World(w.object_pose, kBoxCom), problem.gravity).margin >= -1e-9);
  }
  CHECK(turning >= 1);
  CHECK(off >= turning + static_cast<int>(std::ceil(phi / options.max_rotation)));  // off at every increment
  CheckTraceDensity(trace, options, g.delta);

  SECTION("with tip_clearance 0 both fingers stay on the box") {
    ModelOptions touching = options;
    touching.tip_clearance = 0.0;
    const Model rigid(problem, touching);
    Trace t;
    const State r = rigid.Apply(grasped, Control{Action::kTip, phi / options.max_tip, 0}, &t);
    CHECK(r.theta == s.theta);
    for (const Waypoint& w : t.waypoints) {
      int fingers = 0;
      for (const PlanContact& c : w.contacts) fingers += c.with != Body::kGround;
      CHECK(fingers == 2);
    }
  }
  SECTION("across the CoM's crossing over the pivot the holders switch with the box still") {
    // Past atan(W / H) = 0.559 rad the CoM is left of v0 and only the left face's finger
    // (finger 2) can hold the box back; the handover is cut at the balance, where both
    // hold alone, so both fingers touch the box only while it turns by at most 1 urad.
    Trace t = trace;
    const State on = model.Apply(s, Control{Action::kTip, 1.0, 0}, &t);
    REQUIRE(on.grasp == s.grasp);
    REQUIRE(on.theta > std::atan2(kW, kH) + 0.05);
    bool f1_held = false, f2_held = false;
    for (std::size_t k = trace.waypoints.size(); k < t.waypoints.size(); ++k) {
      const Waypoint& w = t.waypoints[k];
      int fingers = 0;
      for (const PlanContact& c : w.contacts) {
        fingers += c.with != Body::kGround;
        if (c.with == Body::kFinger1) f1_held = f1_held || w.object_pose.z() < std::atan2(kW, kH);
        if (c.with == Body::kFinger2) f2_held = f2_held || w.object_pose.z() > std::atan2(kW, kH);
      }
      if (fingers == 2) CHECK(std::abs(w.object_pose.z() - t.waypoints[k - 1].object_pose.z()) <= 1e-6);
    }
    CHECK(f1_held);
    CHECK(f2_held);
    CheckTraceDensity(t, options, g.delta);
  }
  SECTION("a swing about finger 1 goes on from the standoff when it turns the same way") {
    // Finger 1 now the higher one (y2 + 14.3 mm on the right face, finger 2 at y1 on the
    // left): finger 2 stands off turning CW about finger 1 (CCW would take it into the
    // box), and a CW swing takes it up the left face to 14.3 mm above finger 1, the
    // gripper's bar above the box; a CCW one would swing it down towards the ground.
    Trace t0;
    const State high = Grasp(model, start, RightFace(g.y2), Vec2(0.0, g.y1), &t0);
    const State tipped = model.Apply(high, Control{Action::kTip, phi / options.max_tip, 0}, &t0);
    REQUIRE(tipped.grasp == high.grasp);
    REQUIRE(t0.holder == 0);  // finger 1 holds, finger 2 stands off
    const Waypoint last = t0.waypoints.back();
    const Vec2 nominal = World(model.Pose(tipped), Vec2(0.0, g.y1)) - last.fingers[0];
    const Vec2 actual = last.fingers[1] - last.fingers[0];
    const double turn = std::atan2(Cross(nominal, actual), nominal.dot(actual));
    CHECK(turn < -1e-4);
    for (const double dir : {-1.0, 1.0}) {
      INFO("swing direction " << dir);
      Trace t = t0;
      const State r = model.Apply(tipped, Control{Action::kRegraspAbout1, dir, 0}, &t);
      if (dir > 0) {
        CHECK(r.grasp == kBroken);
        continue;
      }
      REQUIRE(r.grasp != kBroken);
      const PlanStep& step = t.steps.back();
      REQUIRE(step.kind == StepKind::kRegrasp);
      // No waypoint turns finger 2 back: the first of the swing is at most one swing
      // increment beyond the standoff, further the same way.
      const Waypoint& w = t.waypoints[t0.waypoints.size()];
      CHECK(w.step == static_cast<int>(t.steps.size()) - 1);
      const Vec2 b = w.fingers[1] - w.fingers[0];
      const double further = -std::atan2(Cross(actual, b), actual.dot(b));
      CHECK(further > 0);
      CHECK(further <= std::min(options.max_rotation, options.max_travel / g.delta) + 1e-12);
      // It lands where the circle about finger 1 meets the left face again.
      CHECK((Body(t.waypoints.back().object_pose, t.waypoints.back().fingers[1]) - Vec2(0.0, 2 * g.y2 - g.y1)).norm() <
            1e-9);
      CheckTraceDensity(t, options, g.delta);
    }
    // The same swing with both fingers on the box through the tip covers the whole arc,
    // at the same density: more waypoints, by the standoff's turn over the increment.
    ModelOptions touching = options;
    touching.tip_clearance = 0.0;
    const Model rigid(problem, touching);
    Trace t1, t2 = t0;
    const State high1 = Grasp(rigid, start, RightFace(g.y2), Vec2(0.0, g.y1), &t1);
    const State tipped1 = rigid.Apply(high1, Control{Action::kTip, phi / options.max_tip, 0}, &t1);
    REQUIRE(rigid.Apply(tipped1, Control{Action::kRegraspAbout1, -1.0, 0}, &t1).grasp != kBroken);
    REQUIRE(model.Apply(tipped, Control{Action::kRegraspAbout1, -1.0, 0}, &t2).grasp != kBroken);
    const auto swing_waypoints = [](const Trace& t) {
      return std::count_if(t.waypoints.begin(), t.waypoints.end(),
                           [&](const Waypoint& w) { return w.step == static_cast<int>(t.steps.size()) - 1; });
    };
    const double per = std::min(options.max_rotation, options.max_travel / g.delta);
    const double swing = 2 * std::atan2(g.y2 - g.y1, kW);  // the arc between the two left-face points
    CHECK(swing_waypoints(t1) == static_cast<long>(std::ceil(swing / per)));
    CHECK(swing_waypoints(t2) == static_cast<long>(std::ceil((swing - std::abs(turn)) / per)));
    CHECK((t1.waypoints.back().fingers[1] - t2.waypoints.back().fingers[1]).norm() < 1e-12);
  }
}

// Finger 1 on the right face at y1 = 40 mm, finger 2 on the top d from the top-right
// corner: the finger line (-d, L), L = H - y1 = 40 mm, is at atan(L / d) to the top.
// Tipping CCW about v0 short of the CoM's crossing, finger 1 holds the box alone and
// finger 2 stands off, the gripper turned about finger 1 until finger 2 is
// tip_clearance (0.2 mm) above the top: a turn of about clearance / d, which slides
// finger 2 towards the corner by about clearance L / d. With d = 6 mm that is 1.5 mm
// (by the bisection below) and it stands off on the top; with d = 2.5 mm it would be
// past the corner, and finger 2 would come back onto the box across the corner: it
// stays on.
TEST_CASE("tip: an idle finger whose standoff would slide it off its face stays on", "[hybrid]") {
  const double y1 = 0.04, L = kH - y1, clearance = ModelOptions().tip_clearance;
  const double inset = ContactInset(kW);  // the top's length is W
  REQUIRE(inset == 0.0005);
  // Where along the top finger 2 stands `rise` above it, the gripper turned about
  // finger 1 (body frame, by bisection on the turn, which raises it monotonically).
  const auto standoff_x = [&](double d, double rise) {
    const Vec2 f1(kW, y1), v(-d, L);
    double lo = 0.0, hi = 0.5;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((f1 + Rot(-mid, v)).y() - kH < rise ? lo : hi) = mid;
    }
    return (f1 + Rot(-hi, v)).x();
  };
  const double phi = 0.35;  // short of the crossing at atan(W / H) = 0.559 rad
  for (const double d : {0.006, 0.0025}) {
    INFO("finger 2 " << d * 1000 << " mm from the corner");
    const double delta = std::hypot(L, d);
    const PlanningProblem problem = MakeProblem(Box(), delta);
    const Model model(problem);
    Trace trace;
    const State grasped = Grasp(model, model.StartStates().front(), RightFace(y1), Vec2(kW - d, kH), &trace);
    const std::size_t first = trace.waypoints.size();
    const State s = model.Apply(grasped, Control{Action::kTip, phi / ModelOptions().max_tip, 0}, &trace);
    REQUIRE(s.grasp == grasped.grasp);
    REQUIRE(s.theta == Approx(phi).margin(1e-12));
    const double x_lo = standoff_x(d, clearance), x_hi = standoff_x(d, 1.05 * clearance);
    int off = 0;
    for (std::size_t k = first; k < trace.waypoints.size(); ++k) {
      const Waypoint& w = trace.waypoints[k];
      bool on2 = false;
      for (const PlanContact& c : w.contacts) on2 = on2 || c.with == Body::kFinger2;
      if (on2) continue;
      ++off;
      // Standing off as the box turns (not while the gripper turns, the box still).
      if (w.object_pose == trace.waypoints[k - 1].object_pose) continue;
      const Vec2 f2_B = Body(w.object_pose, w.fingers[1]);
      CHECK(f2_B.x() >= x_lo - 1e-9);
      CHECK(f2_B.x() <= x_hi + 1e-9);
    }
    if (d > 0.005) {
      REQUIRE(x_hi < kW - inset);  // on the top, 4.7 mm from the corner
      CHECK(off >= static_cast<int>(std::ceil(phi / ModelOptions().max_rotation)));
    } else {
      REQUIRE(x_lo > kW);  // past the corner
      CHECK(off == 0);
    }
  }
}

// Finger 1 on the right face at 70 mm, finger 2 on the top 15 mm away, at
// x2 = W - sqrt(0.015^2 - 0.01^2) = 38.8 mm. Tipping CCW about v0: until the CoM passes
// over v0 (at atan(W / H) = 32.0 degrees) the right finger's push holds the box; past it
// the top finger does, its normal force having moment arm x2 about v0 (at 90 degrees:
// finger force f (x2 + 0.08 k) = 0.04 m g, so with k = 0.5 f = 0.51 m g while the
// pivot's normal force is 0.75 m g: the 0.9 ground friction holds). At 90 degrees v3
// lands at (-W/2 - H, 0) and the box lies on its left face.
TEST_CASE("tip: the operation ends where another vertex lands, and the pivot switches", "[hybrid]") {
  const double delta = 0.015;
  const PlanningProblem problem = MakeProblem(Box(), delta);
  const std::vector<Vec2>& poly = problem.object.polygon.vertices();
  const double y1 = 0.07;
  const Vec2 top(kW - std::sqrt(delta * delta - (kH - y1) * (kH - y1)), kH);
  const double crossing = std::atan(kW / kH);
  const Vec2 pivot0(-kW / 2, 0);
  const Vec2 landed(-kW / 2 - kH, 0);

  SECTION("one long tip stops at 90 degrees") {
    ModelOptions options;
    options.max_tip = 2.0;  // more than the 90 degrees to the landing
    const Model model(problem, options);
    const State start = model.StartStates().front();
    Trace approach;
    const State grasped = Grasp(model, start, RightFace(y1), top, &approach);
    Trace trace;
    const State s = model.Apply(grasped, Control{Action::kTip, 1.0, 0}, &trace);
    REQUIRE(s.grasp == grasped.grasp);
    CHECK(model.IsValid(s));
    CHECK(s.theta == Approx(kPi / 2).margin(1e-12));
    CHECK(s.pivot == 3);
    CHECK(s.x == Approx(landed.x()).margin(1e-12));
    const Vec3 pose = model.Pose(s);
    for (const Vec2& v : poly) {
      CHECK((World(pose, v) - RotAbout(World(kBoxStartPose, v), pivot0, kPi / 2)).norm() < 1e-12);
      CHECK(World(pose, v).y() >= -1e-12);
    }
    CHECK(World(pose, poly[0]).y() == Approx(0).margin(1e-12));
    CHECK((World(pose, poly[3]) - landed).norm() < 1e-12);
    // Type I until the CoM crosses over the pivot, type II after: two tip steps.
    REQUIRE(trace.steps.size() == 2);
    CHECK(trace.steps[0].type == TipType::kI);
    CHECK(trace.steps[1].type == TipType::kII);
    for (const PlanStep& step : trace.steps) {
      CHECK(step.kind == StepKind::kTip);
      CHECK(step.direction == TurnDirection::kCcw);
      CHECK(step.pivot == 0);
      CHECK((step.pole - pivot0).norm() < 1e-12);
    }
    for (const Waypoint& w : trace.waypoints) {
      const double theta = w.object_pose.z();
      if (w.step == 0) CHECK(theta < crossing + 1e-12);
      if (w.step == 1) CHECK(theta > crossing - 1e-12);
    }
    CheckTraceDensity(trace, options, delta);
    // The next CCW tip turns about the landed vertex.
    const State next = model.Apply(s, Control{Action::kTip, 0.05, 0});
    if (next.grasp != kBroken) {
      CHECK(next.pivot == 3);
      CHECK(next.x == Approx(landed.x()).margin(1e-12));
    }
  }
  SECTION("default 20-degree tips: the fifth stops at the landing") {
    const ModelOptions options;
    const Model model(problem, options);
    const State grasped = Grasp(model, model.StartStates().front(), RightFace(y1), top);
    State s = grasped;
    for (int k = 1; k <= 4; ++k) {
      s = model.Apply(s, Control{Action::kTip, 1.0, 0});
      REQUIRE(s.grasp != kBroken);
      CHECK(s.pivot == 0);
      CHECK(s.theta == Approx(k * options.max_tip).margin(1e-12));
    }
    REQUIRE(5 * options.max_tip > kPi / 2);
    s = model.Apply(s, Control{Action::kTip, 1.0, 0});
    REQUIRE(s.grasp != kBroken);
    CHECK(s.theta == Approx(kPi / 2).margin(1e-12));
    CHECK(s.pivot == 3);
    CHECK(s.x == Approx(landed.x()).margin(1e-12));
  }
}

// Both fingers on the right face, delta = 15 mm: (W, 70 mm) and (W, 55 mm). Tipping
// CCW about v0 they push the box over (moment (y + 0.05 k) f > 0 for y >= 25 mm, any
// friction k in [-0.5, 0.5]), but they can only ever give a CCW moment about v0: once
// the CoM has crossed over the pivot (at atan(W / H) = 32.005 degrees) gravity's
// moment is CCW as well and nothing holds the box. A tip asked to go further ends at
// the last whole increment before the crossing, 32 degrees; from there it is refused.
TEST_CASE("tip: a tip that would lose equilibrium ends at the last state that holds", "[hybrid]") {
  const double delta = 0.015, y1 = 0.07;
  const ModelOptions options;
  const Model model(MakeProblem(Box(), delta), options);
  const State grasped = Grasp(model, model.StartStates().front(), RightFace(y1), Vec2(kW, y1 - delta));
  // 1-degree increments: finger 1 is sqrt(W^2 + y1^2) = 86 mm from v0.
  REQUIRE(options.max_travel / std::hypot(kW, y1) > options.max_rotation);
  const double degree = options.max_rotation;
  const double crossing = std::atan(kW / kH);
  const State at20 = model.Apply(grasped, Control{Action::kTip, 20 * degree / options.max_tip, 0});
  REQUIRE(at20.grasp != kBroken);
  CHECK(at20.theta == Approx(20 * degree).margin(1e-12));
  Trace trace;
  const State s = model.Apply(at20, Control{Action::kTip, 1.0, 0}, &trace);  // asks for 20.05 degrees
  REQUIRE(s.grasp != kBroken);
  const double last = 20 * degree + std::floor((crossing - 20 * degree) / degree) * degree;
  REQUIRE(last == Approx(32 * degree).margin(1e-12));
  CHECK(s.theta == Approx(last).margin(1e-12));
  CHECK(s.pivot == 0);
  CHECK(model.IsValid(s));
  for (const Waypoint& w : trace.waypoints) CHECK(w.object_pose.z() <= crossing);
  for (const double a : {1.0, 0.01}) CHECK(model.Apply(s, Control{Action::kTip, a, 0}).grasp == kBroken);
  // One increment further, past the crossing, is not a valid state.
  State past = s;
  past.theta += degree;
  CHECK_FALSE(model.IsValid(past));
}

// Both fingers on the left face (x = 0): about v0, a left-face force f (1, k) at (0, y)
// has moment -y f, clockwise whatever the friction; gravity's moment about v0 is
// clockwise too while the CoM is right of v0, and the ground force at v0 has none.
// So no finger (and no pair) can tip the box CCW, from the first increment on, and a
// tip that cannot make its first increment is refused. CW, about v1, the same finger
// has moment -(y + 0.05 k) f: clockwise, it works.
TEST_CASE("tip: a tip no single finger can push is refused", "[hybrid]") {
  const double delta = 0.015;
  const Model model(MakeProblem(Box(), delta));
  const State start = model.StartStates().front();
  const State grasped = Grasp(model, start, LeftFace(0.05), Vec2(0.0, 0.035));
  for (const double a : {1.0, 0.5, 0.01}) CHECK(model.Apply(grasped, Control{Action::kTip, a, 0}).grasp == kBroken);
  const State cw = model.Apply(grasped, Control{Action::kTip, -0.5, 0});
  CHECK(cw.grasp == grasped.grasp);
  CHECK(cw.pivot == 1);
  CHECK(cw.theta == Approx(-0.5 * ModelOptions{}.max_tip).margin(1e-12));
}

// Frictionless ground: a single ground vertex pushes straight up, so one finger must
// supply no horizontal force at all; a finger on a (nearly) vertical face cannot (its
// cone is 26.6 degrees about the horizontal normal), and with no finger force the
// ground alone does not hold the tipped box. Two fingers squeezing could, their
// horizontal forces cancelling (checked below with the equilibrium module): the
// model must refuse what only a squeeze can hold, at any angle, so already the first
// increment either way.
TEST_CASE("tip: a tip that needs the fingers to squeeze is refused", "[hybrid]") {
  const SideGrasp g;
  const PlanningProblem problem = MakeProblem(Box(), g.delta, /*mu_ground=*/0.0, /*mu_finger=*/0.5);
  const Model model(problem);
  const State start = model.StartStates().front();
  REQUIRE(model.IsValid(start));  // resting on two frictionless vertices is fine
  const State grasped = Grasp(model, start, RightFace(g.y1), Vec2(0.0, g.y2));
  REQUIRE(model.IsValid(grasped));
  for (const double a : {1.0, 0.1, 0.01, -0.01, -1.0}) {
    INFO("a " << a);
    CHECK(model.Apply(grasped, Control{Action::kTip, a, 0}).grasp == kBroken);
  }
  // The second route: the contacts 0.01 rad into the CCW tip, built by hand.
  const double phi = 0.01;
  const Vec2 pivot(-kW / 2, 0);
  const Vec3 pose(pivot.x(), 0, phi);  // v0 is the body origin
  const Contact ground{pivot, Vec2(0.0, 1), 0.0};
  const Contact right{World(pose, Vec2(kW, g.y1)), Rot(phi, Vec2(-1, 0)), 0.5};
  const Contact left{World(pose, Vec2(0.0, g.y2)), Rot(phi, Vec2(1, 0)), 0.5};
  const Vec2 com = World(pose, kBoxCom);
  CHECK_FALSE(CheckEquilibrium({ground, right}, kBoxMass, com).in_equilibrium);
  CHECK_FALSE(CheckEquilibrium({ground, left}, kBoxMass, com).in_equilibrium);
  CHECK(CheckEquilibrium({ground, right, left}, kBoxMass, com).in_equilibrium);
}

// Both fingers on the box's right face, at (W, 10 mm) and (W, 40 mm) (delta 30 mm),
// tip it CCW about v0. Their pushes, the inward normal (-1, 0) at height y, turn it
// about v0 by +y f_n: CCW, against gravity until the CoM crosses over the pivot, at
// atan(W / H) = 32.0 degrees, and with it after. Finger 1's friction along the face
// (moment -W f_t, |f_t| <= 0.5 f_n) can still hold the box past the crossing by the LP
// (10 mm < 0.5 W); the model refuses such holds (PushesWithGravity), so the tip ends
// at its last increment before the CoM is 0.1 mm past the pivot (32.13 degrees).
TEST_CASE("tip: a finger pushing the way gravity turns the box does not hold it", "[hybrid]") {
  const double delta = 0.03, y1 = 0.01, y2 = 0.04;
  const PlanningProblem problem = MakeProblem(Box(), delta);
  const Model model(problem);
  const State grasped = Grasp(model, model.StartStates().front(), RightFace(y1), Vec2(kW, y2));
  State s = grasped;
  for (int k = 0; k < 2; ++k) s = model.Apply(s, Control{Action::kTip, 1.0, 0});  // asks for 40 degrees
  REQUIRE(s.grasp != kBroken);
  // The CoM's lean from v0, (W/2) cos(theta) - (H/2) sin(theta) = R cos(theta + b),
  // is -0.1 mm at theta_max; the tip ends at its last increment before that.
  const double crossing = std::atan2(kW, kH), degree = kPi / 180;
  REQUIRE(crossing == Approx(32.005 * degree).margin(1e-4));
  const double r = std::hypot(kW / 2, kH / 2), b = std::atan2(kH / 2, kW / 2);
  const double theta_max = std::acos(-1e-4 / r) - b;
  CHECK(s.theta <= theta_max + 1e-12);
  CHECK(s.theta > theta_max - degree);
  CHECK(s.theta > crossing);
  CHECK(model.Apply(s, Control{Action::kTip, 0.1, 0}).grasp == kBroken);  // no further
  // At 33 degrees the LP alone holds the box with finger 1 and the ground.
  const double phi = 33 * degree;
  const Vec3 pose(0.0, 0.0, phi);  // v0, the pivot, at the origin
  const Contact ground{Vec2(0.0, 0.0), Vec2(0.0, 1.0), problem.mu_ground};
  const Contact finger1{World(pose, Vec2(kW, y1)), Rot(phi, Vec2(-1, 0)), problem.mu_finger};
  const Vec2 com = World(pose, kBoxCom);
  REQUIRE(com.x() < -1e-4);  // past the crossing
  CHECK(CheckEquilibrium({ground, finger1}, kBoxMass, com).in_equilibrium);
  State past = s;
  past.theta = phi;
  CHECK_FALSE(model.IsValid(past));
}

// ---------------------------------------------------------------------------------
// 4. Regrasp

// Finger 1 at (W, 60 mm), finger 2 at (0, 74.3 mm). The points 52 mm from finger 1, by
// angle about it: the top (2 mm, H) at 157.4 deg, finger 2 at 164.1, (0, 45.7 mm) at
// 195.9, (W, 8 mm) at 270. Swinging CCW finger 2 passes left of the left face
// (x = W + d cos a < 0 for a in (164.1, 195.9)) to (0, 45.7 mm). Swinging CW it would
// cut the top-left corner: that corner is 53.9 mm from finger 1, outside the circle, so
// the arc from the left face to the top runs inside the box.
TEST_CASE("regrasp about finger 1: finger 2 swings outside the object to the next point", "[hybrid]") {
  const double delta = 0.052, y1 = 0.06;
  const double side = std::sqrt(delta * delta - kW * kW);
  const Vec2 upper(0.0, y1 + side), lower(0.0, y1 - side);
  const PlanningProblem problem = MakeProblem(Box(), delta);
  const ModelOptions options;
  const Model model(problem, options);
  const State start = model.StartStates().front();
  Trace trace;
  const State grasped = Grasp(model, start, RightFace(y1), upper, &trace);
  const std::array<Vec2, 2> before = trace.waypoints.back().fingers;
  const std::vector<Vec2> box_W = WorldPolygon(problem.object.polygon.vertices(), kBoxStartPose);
  const std::size_t first_new = trace.waypoints.size();

  const State s = model.Apply(grasped, Control{Action::kRegraspAbout1, 1.0, 0}, &trace);
  REQUIRE(s.grasp != kBroken);
  CHECK(model.IsValid(s));
  CHECK(s.u == grasped.u);
  CHECK(model.Pose(s) == model.Pose(grasped));
  CHECK(s.grasp != grasped.grasp);
  const std::array<Vec2, 2> after = trace.waypoints.back().fingers;
  CHECK((after[0] - before[0]).norm() < 1e-12);
  CHECK((after[1] - World(kBoxStartPose, lower)).norm() < 1e-12);
  CHECK((after[1] - before[1]).norm() > 0.02);
  CHECK((after[1] - after[0]).norm() == Approx(delta).margin(1e-9));
  CHECK(BoundaryDistance(box_W, after[1]) < 1e-9);
  REQUIRE(trace.steps.size() == 2);
  const PlanStep& step = trace.steps.back();
  CHECK(step.kind == StepKind::kRegrasp);
  CHECK(step.about == Body::kFinger1);
  CHECK(step.from_edge == 3);
  CHECK(step.to_edge == 3);
  CHECK(trace.regrasps == 1);
  // The swing: finger 1 stays, finger 2 on the circle, left of the left face.
  const double swing = 2 * std::atan(side / kW);  // 31.9 degrees
  CHECK(trace.waypoints.size() - first_new >= static_cast<std::size_t>(std::ceil(swing / options.max_rotation)));
  for (std::size_t k = first_new; k + 1 < trace.waypoints.size(); ++k) {
    const Waypoint& w = trace.waypoints[k];
    INFO("swing waypoint " << k);
    CHECK(w.step == 1);
    CHECK(w.object_pose == model.Pose(grasped));
    CHECK((w.fingers[0] - before[0]).norm() < 1e-12);
    CHECK((w.fingers[1] - w.fingers[0]).norm() == Approx(delta).margin(1e-9));
    CHECK_FALSE(StrictlyInside(box_W, w.fingers[1]));
    CHECK(Body(kBoxStartPose, w.fingers[1]).x() <= 1e-12);
    for (const PlanContact& c : w.contacts) CHECK(c.with != Body::kFinger2);  // finger 2 is off
  }
  CheckTraceDensity(trace, options, delta);

  // And back: CW from (0, 45.7 mm) the next point is (0, 74.3 mm) again.
  const State back = model.Apply(s, Control{Action::kRegraspAbout1, -1.0, 0});
  CHECK(back.grasp == grasped.grasp);
  CHECK(back.u == grasped.u);

  // CW from the start: the arc to the top runs through the box. Its middle point is
  // inside, by hand:
  const Vec2 top(kW - std::sqrt(delta * delta - (kH - y1) * (kH - y1)), kH);
  const double a_top = std::atan2(top.y() - y1, top.x() - kW);
  const double a_f2 = std::atan2(upper.y() - y1, upper.x() - kW);
  const double mid = (a_top + a_f2) / 2;
  const Vec2 mid_B = Vec2(kW, y1) + delta * Vec2(std::cos(mid), std::sin(mid));
  REQUIRE(mid_B.x() > 0);
  REQUIRE(mid_B.x() < kW);
  REQUIRE(mid_B.y() > 0);
  REQUIRE(mid_B.y() < kH);
  CHECK(model.Apply(grasped, Control{Action::kRegraspAbout1, -1.0, 0}).grasp == kBroken);
  // CCW from (0, 45.7 mm) the next point is (W, 8 mm): the arc runs under finger 1
  // through the box (the bottom-left corner is 78 mm from finger 1).
  CHECK(model.Apply(s, Control{Action::kRegraspAbout1, 1.0, 0}).grasp == kBroken);
}

// Finger 1 at (W, 70 mm), finger 2 at (0, 70 - 14.3 mm). About finger 2, finger 1 is
// at +15.96 deg; CW the next point 52 mm away is (W, 55.7 - 14.3 mm) at -15.96 deg,
// the arc right of the right face (x = d cos a >= W). CCW the next is the top at
// (46.0 mm, H), 27.9 deg: the top-right corner is 55.6 mm from finger 2, outside the
// circle, so that arc runs inside the box.
TEST_CASE("regrasp about finger 2: finger 1 swings, finger 2 and the object stay", "[hybrid]") {
  const double delta = 0.052, y1 = 0.07;
  const double side = std::sqrt(delta * delta - kW * kW);
  const double y2 = y1 - side, y_new = y2 - side;
  const PlanningProblem problem = MakeProblem(Box(), delta);
  const ModelOptions options;
  const Model model(problem, options);
  const State start = model.StartStates().front();
  Trace trace;
  const State grasped = Grasp(model, start, RightFace(y1), Vec2(0.0, y2), &trace);
  const std::array<Vec2, 2> before = trace.waypoints.back().fingers;
  const std::vector<Vec2> box_W = WorldPolygon(problem.object.polygon.vertices(), kBoxStartPose);
  const std::size_t first_new = trace.waypoints.size();

  const State s = model.Apply(grasped, Control{Action::kRegraspAbout2, -1.0, 0}, &trace);
  REQUIRE(s.grasp != kBroken);
  CHECK(model.IsValid(s));
  CHECK(s.u == Approx(RightFace(y_new)).margin(1e-12));
  CHECK(model.Pose(s) == model.Pose(grasped));
  const std::array<Vec2, 2> after = trace.waypoints.back().fingers;
  CHECK((after[1] - before[1]).norm() < 1e-12);
  CHECK((after[0] - World(kBoxStartPose, Vec2(kW, y_new))).norm() < 1e-12);
  CHECK((after[0] - before[0]).norm() > 0.02);
  CHECK((after[1] - after[0]).norm() == Approx(delta).margin(1e-9));
  CHECK(BoundaryDistance(box_W, after[0]) < 1e-9);
  const PlanStep& step = trace.steps.back();
  CHECK(step.kind == StepKind::kRegrasp);
  CHECK(step.about == Body::kFinger2);
  CHECK(step.from_edge == 1);
  CHECK(step.to_edge == 1);
  CHECK(trace.regrasps == 1);
  for (std::size_t k = first_new; k + 1 < trace.waypoints.size(); ++k) {
    const Waypoint& w = trace.waypoints[k];
    INFO("swing waypoint " << k);
    CHECK(w.object_pose == model.Pose(grasped));
    CHECK((w.fingers[1] - before[1]).norm() < 1e-12);
    CHECK((w.fingers[1] - w.fingers[0]).norm() == Approx(delta).margin(1e-9));
    CHECK_FALSE(StrictlyInside(box_W, w.fingers[0]));
    CHECK(Body(kBoxStartPose, w.fingers[0]).x() >= kW - 1e-12);
    for (const PlanContact& c : w.contacts) CHECK(c.with != Body::kFinger1);
  }
  CheckTraceDensity(trace, options, delta);

  // Swinging back CCW returns finger 1 to 70 mm.
  const State back = model.Apply(s, Control{Action::kRegraspAbout2, 1.0, 0});
  REQUIRE(back.grasp != kBroken);
  CHECK(back.u == Approx(grasped.u).margin(1e-12));
  CHECK(back.grasp == grasped.grasp);
  // CCW from the start: through the box near the top-right corner, refused.
  const Vec2 corner(kW, kH);
  REQUIRE((corner - Vec2(0.0, y2)).norm() > delta);
  CHECK(model.Apply(grasped, Control{Action::kRegraspAbout2, 1.0, 0}).grasp == kBroken);
  // No regrasp without a grasp.
  CHECK(model.Apply(start, Control{Action::kRegraspAbout1, 1.0, 0}).grasp == kBroken);
  CHECK(model.Apply(start, Control{Action::kRegraspAbout2, 1.0, 0}).grasp == kBroken);
}

// Tipped 0.2 rad CCW, the CoM right of v0: only the right finger's push holds the box
// (the left face's force has a CW moment about v0, like gravity). So finger 2 may swing
// (finger 1 stays) but finger 1 may not.
TEST_CASE("regrasp: the finger that stays must hold the object with the ground", "[hybrid]") {
  const double delta = 0.052, y1 = 0.06;
  const double side = std::sqrt(delta * delta - kW * kW);
  const Model model(MakeProblem(Box(), delta));
  const State grasped = Grasp(model, model.StartStates().front(), RightFace(y1), Vec2(0.0, y1 + side));
  const State tipped = model.Apply(grasped, Control{Action::kTip, 0.2 / ModelOptions{}.max_tip, 0});
  REQUIRE(tipped.grasp != kBroken);
  CHECK(model.Apply(tipped, Control{Action::kRegraspAbout2, 1.0, 0}).grasp == kBroken);
  CHECK(model.Apply(tipped, Control{Action::kRegraspAbout2, -1.0, 0}).grasp == kBroken);
  Trace trace;
  const State s = model.Apply(tipped, Control{Action::kRegraspAbout1, 1.0, 0}, &trace);
  REQUIRE(s.grasp != kBroken);
  CHECK(model.Pose(s) == model.Pose(tipped));
  const Vec3 pose = model.Pose(tipped);
  CHECK((trace.waypoints.back().fingers[1] - World(pose, Vec2(0.0, y1 - side))).norm() < 1e-12);
}

// ---------------------------------------------------------------------------------
// 5. Lift

// Finger 1 on the right face at 60 mm, finger 2 on the left face at
// 60 - sqrt(0.052^2 - W^2) = 45.7 mm. Tipped CCW by 80 degrees, the left face is the
// underside: its inward normal (1, 0) turns to 80 degrees, 10 degrees from the
// vertical, inside half the 26.6-degree cone (13.3). Held by that finger with friction,
// f2 (1, k), and the right one without, f1 (-1, 0), in the body frame (gravity
// m g (-sin p, -cos p)): f2 - f1 = m g sin p, k f2 = m g cos p, and moments about v0
// f2 (y1 - y2) = m g ((y1 - 0.04) sin p + 0.025 cos p): f2 = 1.68 m g, f1 = 0.70 m g,
// k = 0.10. So it lifts, also at 77 degrees (f2 = 1.76 m g). At 60 degrees the under
// finger is 30 degrees off: no lift.
TEST_CASE("lift: refused with the fingers on the sides, done with a finger under the object", "[hybrid]") {
  const double delta = 0.052;
  const double y1 = 0.06, y2 = 0.06 - std::sqrt(delta * delta - kW * kW);
  const PlanningProblem problem = MakeProblem(Box(), delta);
  ModelOptions options;
  // Lifts within half the cone; tips then also stop at a quarter of it, which comes
  // later here (84 degrees) than anything below.
  options.lift_cone_fraction = 0.5;
  const Model model(problem, options);
  const State start = model.StartStates().front();
  CHECK(model.GoalDistance(start) == Approx(1 + kPi).margin(1e-15));  // no grasp: 1 + pi
  CHECK(model.Apply(start, Control{Action::kLift, 0, 0}).grasp == kBroken);
  Trace trace;
  const State grasped = Grasp(model, start, RightFace(y1), Vec2(0.0, y2), &trace);
  CHECK(model.GoalDistance(grasped) == Approx(kPi / 2).margin(1e-12));
  CHECK(model.Apply(grasped, Control{Action::kLift, 0, 0}).grasp == kBroken);

  const double step = 20.0 * kPi / 180, degree = kPi / 180;
  State s = grasped;
  for (int k = 1; k <= 3; ++k) {
    s = model.Apply(s, Control{Action::kTip, step / options.max_tip, 0}, &trace);
    REQUIRE(s.grasp != kBroken);
    CHECK(s.theta == Approx(k * step).margin(1e-12));
    // The left face's normal is at theta from the horizontal: pi/2 - theta from vertical.
    CHECK(model.GoalDistance(s) == Approx(kPi / 2 - k * step).margin(1e-12));
  }
  CHECK(model.Apply(s, Control{Action::kLift, 0, 0}).grasp == kBroken);
  // The fourth 20-degree tip ends where a lift first becomes possible (the tip's lift
  // guard): at the first increment past 90 - 13.28 = 76.72 degrees where the finger is
  // also inside the cone with the box turned in the hold (HoldTurn). The box's CoM is
  // 12.85 mm below the grasp midpoint (body frame), so at theta it is 12.85 mm
  // sin(theta) right of it, and the hold turns the box by -12.85 mm sin(theta) m g / K
  // (K = 2 N m/rad): -0.35 degrees at 77. Increments are 1 degree (finger 1,
  // sqrt(W^2 + y1^2) = 78 mm from the pivot, would allow 2 mm / 78 mm = 1.47
  // degrees), so at 77 degrees the turned finger is 13.35 degrees off, and the guard is
  // at 78; the lift equilibrium above holds from 77 on (f2 = 1.76 m g there).
  const double cone = options.lift_cone_fraction * std::atan(problem.mu_finger);
  REQUIRE(options.max_travel / std::hypot(kW, y1) > options.max_rotation);
  const double below = 0.5 * (y1 + y2) - 0.5 * kH;  // the CoM below the grasp midpoint
  const auto hold_turn = [&](double theta) {
    return -below * std::sin(theta) * kBoxMass * problem.gravity / problem.gripper.hold_stiffness;
  };
  const auto inside = [&](double theta) {
    return kPi / 2 - theta <= cone && kPi / 2 - (theta + hold_turn(theta)) <= cone;
  };
  double guard = 3 * step;
  while (!inside(guard)) guard += options.max_rotation;
  REQUIRE(guard == Approx(78 * degree).margin(1e-12));
  {
    // A rigid hold does not turn: there the guard is at 77 degrees, the first increment
    // past 76.72.
    PlanningProblem rigid = problem;
    rigid.gripper.hold_stiffness = INFINITY;
    const Model held(rigid, options);
    State t = Grasp(held, held.StartStates().front(), RightFace(y1), Vec2(0.0, y2));
    for (int k = 1; k <= 4; ++k) t = held.Apply(t, Control{Action::kTip, step / options.max_tip, 0});
    REQUIRE(t.grasp != kBroken);
    CHECK(t.theta == Approx(77 * degree).margin(1e-12));
    CHECK(held.Apply(t, Control{Action::kLift, 0, 0}).grasp != kBroken);
  }
  s = model.Apply(s, Control{Action::kTip, step / options.max_tip, 0}, &trace);
  REQUIRE(s.grasp != kBroken);
  CHECK(s.theta == Approx(guard).margin(1e-12));
  CHECK(model.GoalDistance(s) == Approx(kPi / 2 - guard).margin(1e-12));
  REQUIRE(kPi / 2 - s.theta <= cone);
  {
    State earlier = s;  // one increment before: the finger 13 degrees off, 13.35 turned: no lift
    earlier.theta -= options.max_rotation;
    REQUIRE(model.IsValid(earlier));
    CHECK(kPi / 2 - earlier.theta <= cone);
    CHECK(kPi / 2 - (earlier.theta + hold_turn(earlier.theta)) > cone);
    CHECK(model.Apply(earlier, Control{Action::kLift, 0, 0}).grasp == kBroken);
  }
  {
    // From where the lift is possible the guard does not stop a tip: on to 80 degrees,
    // the finger 10 degrees off, and that lifts too.
    const State on = model.Apply(s, Control{Action::kTip, 3 * degree / options.max_tip, 0});
    REQUIRE(on.grasp != kBroken);
    CHECK(on.theta == Approx(80 * degree).margin(1e-12));
    const State up = model.Apply(on, Control{Action::kLift, 0, 0});
    CHECK(up.grasp == on.grasp);
    CHECK(model.IsLifted(up));
  }
  const std::size_t before_lift = trace.waypoints.size();
  const State lifted = model.Apply(s, Control{Action::kLift, 0, 0}, &trace);
  REQUIRE(lifted.grasp != kBroken);
  // A finger standing off from the tip comes back onto the box first, the box still.
  std::size_t first_lift = before_lift;
  while (first_lift < trace.waypoints.size() &&
         trace.waypoints[first_lift].step != static_cast<int>(trace.steps.size()) - 1) {
    CHECK(trace.waypoints[first_lift].object_pose == model.Pose(s));
    ++first_lift;
  }
  if (first_lift > before_lift) {  // the last of them has both fingers on the box
    int fingers = 0;
    for (const PlanContact& c : trace.waypoints[first_lift - 1].contacts) fingers += c.with != Body::kGround;
    CHECK(fingers == 2);
  }
  CHECK(model.IsLifted(lifted));
  CHECK(model.IsValid(lifted));
  CHECK(model.GoalDistance(lifted) == 0.0);
  CHECK(lifted.theta == s.theta);
  CHECK(lifted.u == s.u);
  CHECK(lifted.grasp == s.grasp);
  const Vec3 up = model.Pose(lifted) - model.Pose(s);
  CHECK(up.x() == Approx(0).margin(1e-15));
  CHECK(up.z() == 0.0);
  // Raised until the lowest vertex is lift_height up both as held and turned about
  // the grasp by gravity's moment over the hold stiffness (LiftRise); the box is held
  // off its CoM's vertical, so the turn decides.
  const Waypoint& top = trace.waypoints.back();
  CHECK(top.object_pose == model.Pose(lifted));
  const test::HeldHeights lowest = test::LowestHeld(PlanOf(problem, trace), top.object_pose,
                                                    0.5 * (top.fingers[0] + top.fingers[1]),
                                                    problem.gripper.hold_stiffness);
  CHECK(std::min(lowest.held, lowest.turned) == Approx(options.lift_height).margin(1e-12));
  CHECK(lowest.turned < lowest.held);
  // The lift's waypoints: straight up, no ground contact, at most max_travel apart.
  REQUIRE(trace.waypoints.size() > first_lift);
  CHECK(trace.steps.back().kind == StepKind::kLift);
  CHECK(trace.waypoints.size() - first_lift >= static_cast<std::size_t>(std::ceil(up.y() / options.max_travel)));
  for (std::size_t k = first_lift; k < trace.waypoints.size(); ++k) {
    const Waypoint& w = trace.waypoints[k];
    CHECK(w.object_pose.x() == Approx(model.Pose(s).x()).margin(1e-15));
    CHECK(w.object_pose.z() == s.theta);
    for (const PlanContact& c : w.contacts) CHECK(c.with != Body::kGround);
  }
  CHECK((trace.waypoints.back().object_pose - model.Pose(lifted)).norm() < 1e-15);
  CheckTraceDensity(trace, options, delta);
  // The whole trace is a pick the verifier accepts.
  const VerifyReport report = VerifyPlan(PlanOf(problem, trace));
  INFO(report.violation);
  CHECK(report.valid);

  // Nothing more happens to a lifted object.
  for (const Action action :
       {Action::kApproach, Action::kTip, Action::kRegraspAbout1, Action::kRegraspAbout2, Action::kLift}) {
    CHECK(model.Apply(lifted, Control{action, 0.5, 0.5}).grasp == kBroken);
  }

  SECTION("a narrower lift cone (30 % of 26.6 = 8.0 degrees) refuses the 10-degree finger") {
    ModelOptions narrow;
    narrow.lift_cone_fraction = 0.3;
    const Model strict(problem, narrow);
    State t = Grasp(strict, strict.StartStates().front(), RightFace(y1), Vec2(0.0, y2));
    for (int k = 1; k <= 4; ++k) t = strict.Apply(t, Control{Action::kTip, step / narrow.max_tip, 0});
    REQUIRE(t.grasp != kBroken);
    CHECK(t.theta == Approx(4 * step).margin(1e-12));  // the guard at 82 degrees is beyond
    CHECK(strict.Apply(t, Control{Action::kLift, 0, 0}).grasp == kBroken);
  }
}

// The lift grasp of the test above moved up the faces: finger 1 at (W, 79.3 mm), 0.7 mm
// below the top corner (ContactInset is 0.5 mm), finger 2 on the left face
// sqrt(0.052^2 - W^2) = 14.3 mm lower. Held, the box turns in the hold by gravity's
// moment about the grasp midpoint over K (HoldTurn), and the turn rolls the contacts
// along their faces by turn x delta / 2. Tipped to 77 degrees, a rigid hold lifts it;
// at the default 2 N m/rad the turn, 0.88 degrees, would roll finger 1 0.40 mm, into
// the corner's inset, and the lift is refused.
TEST_CASE("lift: a contact the hold's turn rolls into a corner's inset does not lift", "[hybrid]") {
  const double delta = 0.052, y1 = 0.0793, y2 = y1 - std::sqrt(delta * delta - kW * kW);
  PlanningProblem rigid = MakeProblem(Box(), delta);
  rigid.gripper.hold_stiffness = INFINITY;
  const PlanningProblem soft = MakeProblem(Box(), delta);
  REQUIRE(soft.gripper.hold_stiffness == 2.0);
  const Model held(rigid), turning(soft);
  State s = Grasp(held, held.StartStates().front(), RightFace(y1), Vec2(0.0, y2));
  // Tipped on past the lift guards to where the under finger is well inside its cone.
  for (int k = 0; k < 8 && s.theta < 70 * kPi / 180; ++k) s = held.Apply(s, Control{Action::kTip, 1.0, 0});
  REQUIRE(s.grasp != kBroken);
  REQUIRE(held.LiftHolds(s, 1.0));
  REQUIRE(held.LiftHolds(s, 0.5));  // within half the cone: the turn's tilt is not what refuses it
  // The turn, by hand: the CoM is (W/2, H/2), the grasp midpoint (W/2, (y1 + y2) / 2).
  const Vec3 pose = held.Pose(s);
  const Vec2 grasp = World(pose, Vec2(kW / 2, 0.5 * (y1 + y2))), com = World(pose, kBoxCom);
  const double turn = -(com.x() - grasp.x()) * kBoxMass * soft.gravity / soft.gripper.hold_stiffness;
  const double roll = std::abs(turn) * delta / 2;
  INFO("theta " << s.theta / kPi * 180 << " deg, turn " << turn << " rad, roll " << roll * 1000 << " mm");
  REQUIRE(kH - y1 - roll < 0.0005);  // rolled into the inset
  REQUIRE(kH - y1 > 0.0005);        // but not so held
  // The under finger, on the left face (inward normal (1, 0)), stays inside its cone
  // turned too: the face rule refuses the lift, not the tilt.
  REQUIRE(std::abs(kPi / 2 - (s.theta + turn)) < std::atan(soft.mu_finger));
  CHECK_FALSE(turning.LiftHolds(s, 1.0));
}

// Both fingers on the left face, the box turned to 90 degrees so that the face is its
// bottom and the fingers hold it up like a tray: finger 2 at y_B = H/2 - m0 is m0 =
// 0.3 mm right of the CoM's vertical (the CoM is h = W/2 above the face), finger 1
// delta = 30 mm further left. The hold's give turns the box and fingers about the
// grasp midpoint by tau = -(15 mm - m0) m g / K (HoldTurn), which carries the CoM
// towards finger 2: the CoM is then m0 cos(k tau) - h sin(k |tau|) inside it, k times
// the static turn. The ground lets go at once, so the turn swings to kHoldOvershoot =
// 2 times it: at K = 2 N m/rad, 0.12 mm inside with the static turn but 0.06 mm
// outside swung, and the lift is refused; at K = 4, 0.12 mm inside swung, it lifts.
TEST_CASE("lift: a tray hold must hold as the hold's give swings the box", "[hybrid]") {
  const double delta = 0.03, m0 = 0.0003, h = kW / 2;
  const double y_b = kH / 2 - m0, y_a = y_b + delta;
  const auto inside = [&](double stiffness, double k) {
    const double tau = (delta / 2 - m0) * kBoxMass * 9.81 / stiffness;
    return m0 * std::cos(k * tau) - h * std::sin(k * tau);
  };
  REQUIRE(inside(2.0, 1.0) == Approx(0.00012).margin(2e-6));
  REQUIRE(inside(2.0, 2.0) == Approx(-0.00006).margin(2e-6));
  REQUIRE(inside(4.0, 2.0) == Approx(0.00012).margin(2e-6));
  for (const double stiffness : {double(INFINITY), 4.0, 2.0}) {
    INFO("hold stiffness " << stiffness << " N m/rad");
    PlanningProblem problem = MakeProblem(Box(), delta);
    REQUIRE(problem.gravity == 9.81);
    problem.gripper.hold_stiffness = stiffness;
    const Model model(problem);
    State s = Grasp(model, model.StartStates().front(), LeftFace(y_a), Vec2(0.0, y_b));
    s.theta = kPi / 2;
    const bool swung_inside = std::isinf(stiffness) || inside(stiffness, 2.0) > 0;
    CHECK(model.LiftHolds(s, 1.0) == swung_inside);
  }
}

// ---------------------------------------------------------------------------------
// 6. A whole pick from operations

// The lift grasp of the previous test (finger 1 at (W, 60 mm), finger 2 at
// (0, 45.7 mm)), with regrasps on the way: at 20 and 30 degrees, before the CoM
// crosses over the pivot (32 degrees) while finger 1 holds the box, finger 2 swings to
// (0, 74.3 mm) and back; at 40 and 50 degrees, past the crossing while finger 2 holds
// it, finger 1 swings down the right face to (W, 31.4 mm) and back. Finger 1 has to be
// back up for the lift: with it low, f2 (y1 - y2) above would be negative.
TEST_CASE("a sequence of operations ending lifted is a plan the verifier accepts", "[hybrid]") {
  const double delta = 0.052;
  const double side = std::sqrt(delta * delta - kW * kW);
  const double y1 = 0.06, y2 = y1 - side;
  const PlanningProblem problem = MakeProblem(Box(), delta);
  ModelOptions options;
  options.lift_cone_fraction = 0.5;  // the tip guards below are those of half the cone
  const Model model(problem, options);
  const double degree = kPi / 180;
  Trace trace;
  State s = Grasp(model, model.StartStates().front(), RightFace(y1), Vec2(0.0, y2), &trace);
  auto apply = [&](Action action, double a) {
    const State next = model.Apply(s, Control{action, a, 0}, &trace);
    INFO(hybrid::ToString(action) << " " << a << " at theta " << s.theta);
    REQUIRE(next.grasp != kBroken);
    REQUIRE(model.IsValid(next));
    s = next;
  };
  auto finger2 = [&]() { return Body(model.Pose(s), trace.waypoints.back().fingers[1]); };
  apply(Action::kTip, 20 * degree / options.max_tip);
  apply(Action::kRegraspAbout1, -1.0);
  CHECK((finger2() - Vec2(0.0, y1 + side)).norm() < 1e-12);
  apply(Action::kTip, 10 * degree / options.max_tip);
  apply(Action::kRegraspAbout1, 1.0);
  CHECK((finger2() - Vec2(0.0, y2)).norm() < 1e-12);
  apply(Action::kTip, 10 * degree / options.max_tip);
  apply(Action::kRegraspAbout2, -1.0);
  CHECK(s.u == Approx(RightFace(y2 - side)).margin(1e-12));
  apply(Action::kTip, 10 * degree / options.max_tip);
  apply(Action::kRegraspAbout2, 1.0);
  CHECK(s.u == Approx(RightFace(y1)).margin(1e-12));
  apply(Action::kTip, 15 * degree / options.max_tip);
  CHECK(s.theta == Approx(65 * degree).margin(1e-12));
  // Asked for 15 degrees more, the tip ends at 78 where the lift becomes possible, also
  // with the box turned in the hold (see the lift test).
  apply(Action::kTip, 15 * degree / options.max_tip);
  CHECK(s.theta == Approx(78 * degree).margin(1e-12));
  apply(Action::kLift, 0);
  CHECK(model.IsLifted(s));
  CHECK(s.theta == Approx(78 * degree).margin(1e-12));

  CHECK(trace.regrasps == 4);
  CHECK(trace.min_margin >= -1e-9);
  CHECK(std::isfinite(trace.min_margin));
  std::vector<StepKind> kinds;
  for (const PlanStep& p : trace.steps) {
    if (kinds.empty() || kinds.back() != p.kind) kinds.push_back(p.kind);
  }
  using K = StepKind;
  const std::vector<StepKind> expected{K::kApproach, K::kTip, K::kRegrasp, K::kTip,     K::kRegrasp, K::kTip,
                                       K::kRegrasp,  K::kTip, K::kRegrasp, K::kTip,     K::kLift};
  CHECK(kinds == expected);
  CheckTraceDensity(trace, options, delta);
  // Every waypoint: fingers on the boundary, vertices and fingers above the ground.
  for (std::size_t k = 0; k < trace.waypoints.size(); ++k) {
    const Waypoint& w = trace.waypoints[k];
    INFO("waypoint " << k);
    const std::vector<Vec2> poly_W = WorldPolygon(problem.object.polygon.vertices(), w.object_pose);
    for (const Vec2& v : poly_W) CHECK(v.y() >= -1e-12);
    for (const Vec2& f : w.fingers) {
      CHECK(f.y() >= problem.gripper.finger_radius - 1e-12);
      CHECK_FALSE(StrictlyInside(poly_W, f));
    }
    for (const PlanContact& c : w.contacts) {
      if (c.with == Body::kFinger1) CHECK(BoundaryDistance(poly_W, w.fingers[0]) < 1e-9);
      if (c.with == Body::kFinger2) CHECK(BoundaryDistance(poly_W, w.fingers[1]) < 1e-9);
    }
  }
  const VerifyReport report = VerifyPlan(PlanOf(problem, trace));
  INFO(report.violation);
  CHECK(report.valid);
  CHECK(report.waypoints == static_cast<int>(trace.waypoints.size()));
}

// ---------------------------------------------------------------------------------
// 7. Determinism, and the model's promises on random operations

TEST_CASE("Apply is deterministic and its results keep the model's promises", "[hybrid]") {
  for (const ObjectModel& object : {Box(), Container()}) {
    INFO(object.name);
    const double delta = object.name == "box" ? 0.052 : 0.06;
    const PlanningProblem problem = MakeProblem(object, delta);
    const ModelOptions options;
    const Model model(problem, options);
    const std::vector<Vec2>& poly = problem.object.polygon.vertices();
    std::mt19937 rng(7u);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> pick(0, hybrid::kActionCount - 1);
    const State start = model.StartStates().front();
    State s = start;
    int applied = 0;
    for (int k = 0; k < 400; ++k) {
      Control c{static_cast<Action>(pick(rng)), unit(rng), unit(rng)};
      if (s.grasp == kNoGrasp) c.action = Action::kApproach;
      Trace t1, t2;
      const State r1 = model.Apply(s, c, &t1);
      const State r2 = model.Apply(s, c, &t2);
      const State r3 = model.Apply(s, c);
      INFO("op " << k << ": " << hybrid::ToString(c.action) << " a " << c.a << " b " << c.b);
      CHECK(Same(r1, r2));
      CHECK(Same(r1, r3));  // recording does not change the outcome
      CHECK(Same(t1, t2));
      if (r1.grasp == kBroken) continue;
      ++applied;
      CHECK(model.IsValid(r1));
      REQUIRE_FALSE(t1.waypoints.empty());
      CheckTraceDensity(t1, options, delta);
      // The last waypoint is the resulting state.
      CHECK((t1.waypoints.back().object_pose - model.Pose(r1)).norm() < 1e-12);
      for (const Waypoint& w : t1.waypoints) {
        for (const Vec2& v : poly) CHECK(World(w.object_pose, v).y() >= -1e-9);
        for (const Vec2& f : w.fingers) CHECK(f.y() >= problem.gripper.finger_radius - 1e-12);
      }
      s = r1;
      if (model.IsLifted(s) || k % 60 == 59) s = start;
    }
    CHECK(applied > 20);
  }
}

// ---------------------------------------------------------------------------------
// 8. Obstacles

// A wall 10 mm thick and 300 mm tall, 20 mm from the box (which spans x in [-25, 25]
// mm), right or left. Tipping towards it, CW about the right corner or CCW about the
// left one, brings the object (its top corner reaches x = 25 + 80 sin(p) mm), a
// finger or the gripper body (which sticks out beyond the right face) into it within
// the 20-degree tip; tipping away moves everything away from it.
Scene WallAt(double x_low, double x_high) {
  return Scene{0.0, {Obstacle{"wall", Polygon({{x_low, 0}, {x_high, 0}, {x_high, 0.3}, {x_low, 0.3}})}}};
}

// How far the side grasp's object, finger discs and gripper body reach towards +x
// (dir = 1) or -x (dir = -1) when the box is tipped by phi from rest, about v0 for
// phi > 0 and about v1 for phi < 0.
double Reach(const SideGrasp& g, double phi, double dir, double r) {
  const Vec2 pivot = phi > 0 ? Vec2(-kW / 2, 0) : Vec2(kW / 2, 0);
  auto at = [&](const Vec2& p_B) { return RotAbout(World(kBoxStartPose, p_B), pivot, phi); };
  double reach = -INFINITY;
  for (const Vec2& v : {Vec2(0, 0), Vec2(kW, 0), Vec2(kW, kH), Vec2(0, kH)}) reach = std::max(reach, dir * at(v).x());
  const Vec2 f1 = at(Vec2(kW, g.y1)), f2 = at(Vec2(0.0, g.y2));
  for (const Vec2& f : {f1, f2}) reach = std::max(reach, dir * f.x() + r);
  for (const Vec2& c : GripperCorners(f1, f2, at(kBoxCom), r)) reach = std::max(reach, dir * c.x());
  return reach;
}

TEST_CASE("obstacles: a tip towards a wall stops short of it or is refused; away from it, it works", "[hybrid]") {
  const SideGrasp g;
  const ModelOptions options;
  PlanningProblem problem = MakeProblem(Box(), g.delta);
  const double r = problem.gripper.finger_radius;
  // Tip increments are 1 degree: the farthest point, finger 2 about v1, is 74 mm away
  // and 2 mm of travel would allow 1.55 degrees.
  REQUIRE(options.max_travel / std::hypot(kW, g.y2) > options.max_rotation);
  const double inc = options.max_rotation;
  // Without walls both 0.35-rad tips work.
  {
    const Model model(problem);
    const State grasped = Grasp(model, model.StartStates().front(), RightFace(g.y1), Vec2(0.0, g.y2));
    CHECK(model.Apply(grasped, Control{Action::kTip, 1.0, 0}).theta == Approx(options.max_tip).margin(1e-12));
    CHECK(model.Apply(grasped, Control{Action::kTip, -1.0, 0}).theta == Approx(-options.max_tip).margin(1e-12));
  }
  for (const double side : {1.0, -1.0}) {  // wall right, wall left
    INFO("wall on the " << (side > 0 ? "right" : "left"));
    const double wall = 0.045;  // its near face, |x|
    problem.scene = side > 0 ? WallAt(wall, wall + 0.01) : WallAt(-wall - 0.01, -wall);
    const Model model(problem, options);
    const std::vector<State> starts = model.StartStates();
    REQUIRE_FALSE(starts.empty());
    const State start = starts.front();
    CHECK(model.IsValid(start));
    REQUIRE(Reach(g, 0.0, side, r) < wall - 1e-3);
    const State grasped = Grasp(model, start, RightFace(g.y1), Vec2(0.0, g.y2));
    CHECK(model.IsValid(grasped));

    // Away from the wall: the whole tip.
    const State away = model.Apply(grasped, Control{Action::kTip, side, 0});
    REQUIRE(away.grasp != kBroken);
    CHECK(model.IsValid(away));
    CHECK(away.theta == Approx(side * options.max_tip).margin(1e-12));
    CHECK(away.pivot == (side > 0 ? 0 : 1));

    // Towards it (CW for a wall on the right): by hand, the first whole degree at which
    // something reaches the wall; the tip ends one increment before it.
    const double towards = -side;
    int hit = 0;
    for (int k = 1; k <= 20 && hit == 0; ++k) {
      if (Reach(g, towards * k * inc, side, r) >= wall) hit = k;
    }
    REQUIRE(hit > 1);
    REQUIRE(Reach(g, towards * (hit - 1) * inc, side, r) < wall - 1e-4);  // not a graze
    REQUIRE(Reach(g, towards * hit * inc, side, r) > wall + 1e-4);
    Trace trace;
    const State stopped = model.Apply(grasped, Control{Action::kTip, towards, 0}, &trace);
    REQUIRE(stopped.grasp != kBroken);
    CHECK(model.IsValid(stopped));
    CHECK(stopped.pivot == (towards > 0 ? 0 : 1));
    CHECK(stopped.theta == Approx(towards * (hit - 1) * inc).margin(1e-12));
    CHECK(std::abs(stopped.theta) < options.max_tip);
    for (const Waypoint& w : trace.waypoints) CHECK(Reach(g, w.object_pose.z(), side, r) < wall);
    // At the wall, the next tip towards it is refused.
    CHECK(model.Apply(stopped, Control{Action::kTip, towards, 0}).grasp == kBroken);
    CHECK(model.Apply(stopped, Control{Action::kTip, 0.1 * towards, 0}).grasp == kBroken);
    // And a tip back away from it works.
    CHECK(model.Apply(stopped, Control{Action::kTip, side, 0}).grasp != kBroken);
  }
  // A wall just beyond the grasp, within the first increment's reach: refused at once.
  {
    const double near = 0.5 * (Reach(g, 0.0, 1.0, r) + Reach(g, -inc, 1.0, r));
    REQUIRE(near - Reach(g, 0.0, 1.0, r) > 2e-4);
    problem.scene = WallAt(near, near + 0.01);
    const Model model(problem, options);
    const State grasped = Grasp(model, model.StartStates().front(), RightFace(g.y1), Vec2(0.0, g.y2));
    CHECK(model.Apply(grasped, Control{Action::kTip, -1.0, 0}).grasp == kBroken);
    CHECK(model.Apply(grasped, Control{Action::kTip, 1.0, 0}).theta == Approx(options.max_tip).margin(1e-12));
  }
  // A wall through the start pose is bad input.
  problem.scene = WallAt(0.0, 0.01);
  CHECK_THROWS_AS(Model(problem).StartStates(), InputError);
}

}  // namespace
}  // namespace tippick
