#include "tippick/geometry/polygon.h"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include "tippick/errors.h"

namespace tippick {
namespace {

using Catch::Matchers::Contains;

std::vector<int> Indices(const std::vector<RestingEdge>& edges) {
  std::vector<int> out;
  for (const RestingEdge& e : edges) out.push_back(e.index);
  return out;
}

TEST_CASE("CW input is stored CCW with vertex 0 kept first", "[polygon]") {
  const Polygon p({{0, 0}, {0, 1}, {2, 1}, {2, 0}});
  REQUIRE(p.size() == 4);
  CHECK(p.vertex(0) == Vec2(0, 0));
  CHECK(p.vertex(1) == Vec2(2, 0));
  CHECK(p.vertex(2) == Vec2(2, 1));
  CHECK(p.vertex(3) == Vec2(0, 1));
  CHECK(p.Area() == Approx(2.0));
  CHECK(p.AreaCentroid().isApprox(Vec2(1.0, 0.5)));
  CHECK(p.InwardNormal(0).isApprox(Vec2(0, 1)));
  CHECK(p.InwardNormal(1).isApprox(Vec2(-1, 0)));
  CHECK(p.IsConvex());
}

TEST_CASE("repeated and straight-on vertices are removed", "[polygon]") {
  const Polygon p({{0, 0}, {0.5, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}});
  REQUIRE(p.size() == 4);
  CHECK(p.vertex(1) == Vec2(1, 0));
}

TEST_CASE("invalid polygons are rejected with a reason", "[polygon]") {
  const double nan = std::nan("");
  CHECK_THROWS_WITH(Polygon({{0, 0}, {1, 0}}), Contains("at least 3"));
  CHECK_THROWS_WITH(Polygon({{0, 0}, {1, 0}, {nan, 1}}), Contains("finite"));
  CHECK_THROWS_WITH(Polygon({{0, 0}, {1, 0}, {INFINITY, 1}}), Contains("finite"));
  CHECK_THROWS_WITH(Polygon({{0, 0}, {1, 1}, {2, 2}}), Contains("degenerate"));
  CHECK_THROWS_WITH(Polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), Contains("not simple"));  // bow-tie
  CHECK_THROWS_WITH(Polygon({{0, 0}, {0, 0}, {0, 0}}), Contains("zero size"));
  // A spike: the boundary runs out to (2, 0) and back along itself.
  CHECK_THROWS_WITH(Polygon({{0, 0}, {2, 0}, {1, 0}, {1, 1}, {0, 1}}), Contains("not simple"));
  try {
    Polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}});
    FAIL("bow-tie accepted");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kInvalidData);
  }
}

TEST_CASE("L-shape: area, centroid and hull by decomposition", "[polygon]") {
  // 2x1 bar along the bottom plus a 1x1 block on its left: area 3,
  // centroid ((2*1 + 1*0.5)/3, (2*0.5 + 1*1.5)/3).
  const Polygon l({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  CHECK(l.Area() == Approx(3.0));
  CHECK(l.AreaCentroid().x() == Approx(2.5 / 3.0));
  CHECK(l.AreaCentroid().y() == Approx(2.5 / 3.0));
  CHECK_FALSE(l.IsConvex());
  CHECK(ConvexHullVertexIndices(l) == std::vector<int>{0, 1, 2, 4, 5});
  CHECK(l.ContainsStrictly(Vec2(0.5, 1.5)));
  CHECK_FALSE(l.ContainsStrictly(Vec2(1.5, 1.5)));  // in the notch
  CHECK_FALSE(l.ContainsStrictly(Vec2(1.0, 0.5 + 0.5)));  // on the boundary
  CHECK(l.Diameter() == Approx(std::sqrt(8.0)));
}

TEST_CASE("the closest edge and boundary point of the L-shape, by hand", "[polygon]") {
  // Edges: 0 (0,0)-(2,0), 1 (2,0)-(2,1), 2 (2,1)-(1,1), 3 (1,1)-(1,2), 4 (1,2)-(0,2),
  // 5 (0,2)-(0,0).
  const Polygon l({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  struct Case {
    Vec2 p;
    int edge;
    Vec2 nearest;
  };
  for (const Case& c : {Case{{1.5, -0.3}, 0, {1.5, 0}}, Case{{2.4, 0.5}, 1, {2, 0.5}}, Case{{1.6, 1.2}, 2, {1.6, 1}},
                        Case{{1.3, 1.6}, 3, {1, 1.6}}, Case{{0.5, 1.9}, 4, {0.5, 2}}, Case{{0.1, 0.7}, 5, {0, 0.7}},
                        Case{{1.5, 1.5}, 2, {1.5, 1}},     // in the notch, 0.5 from edges 2 and 3: the first
                        Case{{-1, -1}, 0, {0, 0}}}) {      // beyond the corner: edge 0's end (edge 5 ties)
    INFO("p (" << c.p.x() << ", " << c.p.y() << ")");
    CHECK(l.ClosestEdge(c.p) == c.edge);
    CHECK((l.ClosestBoundaryPoint(c.p) - c.nearest).norm() < 1e-12);
    CHECK(l.BoundaryDistance(c.p) == Approx((c.p - c.nearest).norm()));
  }
  CHECK(l.ClosestEdge(Vec2(std::nan(""), 0.0)) == -1);
  CHECK(l.ClosestBoundaryPoint(Vec2(std::nan(""), 0.0)) == l.vertex(0));
}

TEST_CASE("resting edges of an oblique triangle, by hand", "[polygon]") {
  // CoM (4/3, 1/3); its foot falls beyond vertex 1 on edge 0, inside edges 1 and 2.
  const Polygon t({{0, 0}, {1, 0}, {3, 1}});
  const Vec2 com = t.AreaCentroid();
  REQUIRE(com.isApprox(Vec2(4.0 / 3.0, 1.0 / 3.0)));
  const std::vector<RestingEdge> edges = StableRestingEdges(t, com);
  REQUIRE(Indices(edges) == std::vector<int>{1, 2});
  CHECK(edges[0].margin == Approx(1.0 / std::sqrt(5.0)));
  CHECK(edges[1].margin == Approx((13.0 / 3.0) / std::sqrt(10.0)));
}

TEST_CASE("a hull edge bridging a concavity is a resting edge named by its first vertex",
          "[polygon]") {
  // U shape opening downwards: it stands on its two legs, hull edge 0 -> 7 ... CCW order.
  const Polygon u({{0, 0}, {1, 0}, {1, 2}, {2, 2}, {2, 0}, {3, 0}, {3, 3}, {0, 3}});
  // Polygon is CCW as given? legs at x in [0,1] and [2,3], the notch from x=1 to 2 up to y=2.
  const std::vector<RestingEdge> edges = StableRestingEdges(u, u.AreaCentroid());
  // The hull is the 3x3 square: vertices 0, 5, 6, 7; the bottom hull edge starts at 0
  // and ends at 5, bridging the notch.
  REQUIRE(Indices(edges) == std::vector<int>{0, 5, 6, 7});
  CHECK(edges[0].end_vertex == 5);
  CHECK(edges[0].margin == Approx(1.5));
}

TEST_CASE("a CoM near a corner leaves fewer stable edges", "[polygon]") {
  const Polygon box({{0, 0}, {1, 0}, {1, 2}, {0, 2}});
  CHECK(Indices(StableRestingEdges(box, Vec2(0.5, 1.0))) == std::vector<int>{0, 1, 2, 3});
  // Above x = 1 the foot on the bottom edge falls on its end: not stable there.
  CHECK(Indices(StableRestingEdges(box, Vec2(1.0, 1.0))) == std::vector<int>{1, 3});
}

TEST_CASE("area and point location agree with CGAL on random star polygons", "[polygon]") {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> radius(0.2, 1.0);
  std::uniform_real_distribution<double> coord(-1.2, 1.2);
  std::uniform_int_distribution<int> count(3, 40);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = count(rng);
    std::vector<Vec2> v;
    std::vector<K::Point_2> cgal;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * (i + 0.5 * (rng() % 1000) / 1000.0) / n;
      const double r = radius(rng);
      v.emplace_back(3.0 + r * std::cos(a), -2.0 + r * std::sin(a));
      cgal.emplace_back(v.back().x(), v.back().y());
    }
    const Polygon p(v);
    CHECK(p.Area() == Approx(CGAL::to_double(CGAL::polygon_area_2(cgal.begin(), cgal.end(), K())))
                          .epsilon(1e-12));
    for (int k = 0; k < 20; ++k) {
      const Vec2 q(3.0 + coord(rng), -2.0 + coord(rng));
      const auto side = CGAL::bounded_side_2(cgal.begin(), cgal.end(), K::Point_2(q.x(), q.y()), K());
      if (p.BoundaryDistance(q) > 1e-9) {
        CHECK(p.ContainsStrictly(q) == (side == CGAL::ON_BOUNDED_SIDE));
      }
    }
  }
}

}  // namespace
}  // namespace tippick
