// Convex partition of a simple polygon (CGAL's 2D polygon partitioning), for the
// collision world's obstacles and the simulated object.

#include <iterator>
#include <list>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/partition_2.h>

#include "tippick/geometry/polygon.h"

namespace tippick {

std::vector<std::vector<Vec2>> ConvexPartition(const Polygon& polygon, int optimal_up_to) {
  if (polygon.IsConvex()) return {polygon.vertices()};
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Traits = CGAL::Partition_traits_2<Kernel>;
  std::vector<Traits::Point_2> points;
  points.reserve(polygon.vertices().size());
  for (const Vec2& v : polygon.vertices()) points.emplace_back(v.x(), v.y());
  std::list<Traits::Polygon_2> parts;
  if (polygon.size() <= optimal_up_to) {
    CGAL::optimal_convex_partition_2(points.begin(), points.end(), std::back_inserter(parts), Traits());
  } else {
    CGAL::approx_convex_partition_2(points.begin(), points.end(), std::back_inserter(parts), Traits());
  }
  std::vector<std::vector<Vec2>> pieces;
  for (const Traits::Polygon_2& part : parts) {
    std::vector<Vec2> piece;
    for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v) piece.emplace_back(v->x(), v->y());
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

}  // namespace tippick
