// The shared quasistatic layer (src/planning: grasp_geometry.h, certify.h,
// start_edges.h) against second algorithms and closed forms.

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "planning/certify.h"
#include "planning/grasp_geometry.h"
#include "planning/planner_test_util.h"
#include "planning/start_edges.h"
#include "tippick/errors.h"

namespace tippick {
namespace {

using quasistatic::CircleHits;
using quasistatic::FindHandover;
using quasistatic::PushesWithGravity;
using quasistatic::SwitchAngle;

// The plain scan SwitchAngle's pruning must reproduce to the bit: every vertex's turn,
// atan2 by atan2.
double PlainSwitchAngle(const std::vector<Vec2>& v, int p, double dir, int* landing) {
  double best = INFINITY;
  for (int i = 0; i < static_cast<int>(v.size()); ++i) {
    if (i == p) continue;
    const Vec2 d = v[static_cast<std::size_t>(i)] - v[static_cast<std::size_t>(p)];
    if (d.norm() < 1e-12) continue;
    const double up = std::atan2(std::max(d.y(), 0.0), d.x());
    const double phi = dir > 0 ? kPi - up : up;
    if (phi > 1e-12 && phi < best) {
      best = phi;
      *landing = i;
    }
  }
  return best;
}

TEST_CASE("SwitchAngle equals the plain atan2 scan to the bit, turning either way", "[quasistatic]") {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> coord(-0.1, 0.1);
  std::uniform_int_distribution<int> count(3, 40);
  int compared = 0, landings = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::vector<Vec2> v(static_cast<std::size_t>(count(rng)));
    for (Vec2& p : v) p = Vec2(coord(rng), std::abs(coord(rng)));
    const int pivot = trial % static_cast<int>(v.size());
    v[static_cast<std::size_t>(pivot)].y() = 0.0;
    // Ties and near-ties: a copy of another vertex, and one on the ground line.
    if (trial % 3 == 0) v[0] = v[v.size() - 1];
    if (trial % 5 == 0) v[1].y() = 0.0;
    for (const double dir : {1.0, -1.0}) {
      int a = -1, b = -1;
      const double fast = SwitchAngle(v, pivot, dir, &a);
      const double plain = PlainSwitchAngle(v, pivot, dir, &b);
      CHECK(std::memcmp(&fast, &plain, sizeof fast) == 0);
      CHECK(a == b);
      ++compared;
      landings += a >= 0;
    }
  }
  CHECK(compared == 8000);
  CHECK(landings > 7000);
}

TEST_CASE("SwitchAngle of a unit square is a quarter turn either way, landing on the neighbour", "[quasistatic]") {
  const std::vector<Vec2> square{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  int landing = -1;
  CHECK(SwitchAngle(square, 0, 1.0, &landing) == Approx(kPi / 2));  // CCW about the left corner
  CHECK(landing == 3);
  CHECK(SwitchAngle(square, 1, -1.0, &landing) == Approx(kPi / 2));  // CW about the right corner
  CHECK(landing == 2);
}

TEST_CASE("CircleHits finds where a circle crosses a square's edges", "[quasistatic]") {
  const Polygon square({Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)});
  // Radius 0.5 about the bottom edge's midpoint: the circle meets the bottom edge at
  // its ends (t = 0 and 1), which the vertical sides list again, and no other edge.
  const std::vector<quasistatic::CircleHit> hits = CircleHits(square, Vec2(0.5, 0.0), 0.5);
  int on_bottom = 0;
  for (const quasistatic::CircleHit& h : hits) {
    CHECK((h.p_B - Vec2(0.5, 0.0)).norm() == Approx(0.5));
    on_bottom += h.edge == 0;
  }
  CHECK(on_bottom == 2);
  // Radius 0.8 about the centre of the square misses it (the corners are 0.707 away).
  CHECK(CircleHits(square, Vec2(0.5, 0.5), 0.8).empty());
  // Radius 0.6 about the centre: two crossings per edge, each 0.6 from the centre.
  const std::vector<quasistatic::CircleHit> eight = CircleHits(square, Vec2(0.5, 0.5), 0.6);
  CHECK(eight.size() == 8);
  for (const quasistatic::CircleHit& h : eight) CHECK((h.p_B - Vec2(0.5, 0.5)).norm() == Approx(0.6));
}

TEST_CASE("PushesWithGravity: a push on the side gravity turns the object towards", "[quasistatic]") {
  const std::vector<Contact> pivot{Contact{Vec2(0, 0), Vec2(0, 1), 0.6}};
  // CoM right of the pivot: gravity turns the object clockwise about it. A finger on
  // the left face at height 0.05 pushing right (+x) turns it clockwise too.
  const Contact left_push{Vec2(-0.02, 0.05), Vec2(1, 0), 0.5};
  const Contact right_push{Vec2(0.04, 0.05), Vec2(-1, 0), 0.5};
  CHECK(PushesWithGravity(pivot, left_push, Vec2(0.01, 0.04)));
  CHECK_FALSE(PushesWithGravity(pivot, right_push, Vec2(0.01, 0.04)));
  // Within 0.1 mm of the balance neither counts, nor on two ground contacts.
  CHECK_FALSE(PushesWithGravity(pivot, left_push, Vec2(0.00005, 0.04)));
  const std::vector<Contact> edge{pivot[0], Contact{Vec2(0.03, 0), Vec2(0, 1), 0.6}};
  CHECK_FALSE(PushesWithGravity(edge, left_push, Vec2(0.01, 0.04)));
  CHECK(quasistatic::OneFingerMargin(pivot, left_push, 0.1, Vec2(0.01, 0.04), kStandardGravity) == -INFINITY);
}

TEST_CASE("FindHandover: bands that overlap switch in the middle, bands that meet cross, apart none",
          "[quasistatic]") {
  // Old hold up to 0.3 rad, new from 0.1: the overlap's middle, 0.2, both ways round.
  auto overlap = FindHandover([](double t) { return t <= 0.3; }, [](double t) { return t >= 0.1; }, 0.5);
  REQUIRE(overlap);
  CHECK(overlap->off == Approx(0.2).margin(1e-12));
  CHECK(overlap->on == overlap->off);
  auto mirrored = FindHandover([](double t) { return t >= -0.3; }, [](double t) { return t <= -0.1; }, -0.5);
  REQUIRE(mirrored);
  CHECK(mirrored->off == Approx(-0.2).margin(1e-12));
  // Bands that meet at 0.25: off just before, on just after, less than 1 urad apart.
  auto meet = FindHandover([](double t) { return t <= 0.25; }, [](double t) { return t >= 0.25; }, 0.5);
  REQUIRE(meet);
  CHECK(meet->off <= 0.25);
  CHECK(meet->on >= 0.25);
  CHECK(meet->on - meet->off < 1e-6);
  // A gap of 0.1 rad: no hand-over.
  CHECK_FALSE(FindHandover([](double t) { return t <= 0.2; }, [](double t) { return t >= 0.3; }, 0.5));
}

TEST_CASE("StandoffHolder: the finger whose hold has the larger margin, none when neither holds",
          "[quasistatic]") {
  CHECK(quasistatic::StandoffHolder(0.002, 0.001) == 0);
  CHECK(quasistatic::StandoffHolder(0.001, 0.002) == 1);
  CHECK(quasistatic::StandoffHolder(0.001, 0.001) == 0);  // a tie: finger 1 holds
  CHECK(quasistatic::StandoffHolder(-INFINITY, 0.0) == 1);
  CHECK_FALSE(quasistatic::StandoffHolder(-0.001, -INFINITY));
}

TEST_CASE("StartEdges: the rest edge alone, else the bottom first and the rest by stability", "[quasistatic]") {
  // A box standing 0.04 x 0.1: four stable edges; its bottom (edge 0, along +x) first,
  // then the two long sides (margin 0.05) before the top (margin 0.02).
  const ObjectModel box = test::MakeObject("box", {Vec2(0, 0), Vec2(0.04, 0), Vec2(0.04, 0.1), Vec2(0, 0.1)}, 0.1);
  PlanningProblem problem = test::MakeProblem(box, 0.05);
  const CollisionWorld bare;
  const std::vector<RestingEdge> edges = quasistatic::StartEdges(problem, bare);
  REQUIRE(edges.size() == 4);
  CHECK(edges[0].index == 0);
  CHECK(edges[1].margin == Approx(0.05));
  CHECK(edges[2].margin == Approx(0.05));
  CHECK(edges[3].index == 2);
  problem.rest_edge = 1;
  REQUIRE(quasistatic::StartEdges(problem, bare).size() == 1);
  CHECK(quasistatic::StartEdges(problem, bare)[0].index == 1);
  problem.rest_edge = 7;
  CHECK_THROWS_AS(quasistatic::StartEdges(problem, bare), InputError);
  // A 40-gon has 40 stable edges; at most kMaxStartEdges are tried.
  std::vector<Vec2> ngon;
  for (int k = 0; k < 40; ++k) ngon.emplace_back(0.05 * std::cos(2 * kPi * k / 40), 0.05 * std::sin(2 * kPi * k / 40));
  const PlanningProblem round = test::MakeProblem(test::MakeObject("ngon", ngon, 0.1), 0.05);
  CHECK(quasistatic::StartEdges(round, bare).size() == quasistatic::kMaxStartEdges);
}

}  // namespace
}  // namespace tippick
