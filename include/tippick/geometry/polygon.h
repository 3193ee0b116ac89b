#pragma once
/// A simple polygon in the plane of motion, the object model of the planner.

#include <cstddef>
#include <vector>

#include "tippick/types.h"

namespace tippick {

/// A validated simple polygon stored counter-clockwise.
///
/// The constructor accepts CW or CCW input. It removes repeated consecutive vertices
/// and vertices where the boundary runs straight on (collinear with both neighbours),
/// so every stored vertex is a real corner; vertex and edge indices everywhere in
/// tippick refer to the stored polygon. Edge i runs from vertex i to vertex i+1.
/// Throws InputError(kInvalidData) when a coordinate is not finite, fewer than 3
/// distinct corners remain, the area is zero or the boundary self-intersects.
class Polygon {
 public:
  explicit Polygon(std::vector<Vec2> vertices);

  const std::vector<Vec2>& vertices() const { return vertices_; }
  int size() const { return static_cast<int>(vertices_.size()); }
  /// Vertex i, index taken modulo size().
  const Vec2& vertex(int i) const {
    const int n = size();
    return vertices_[static_cast<std::size_t>(i >= 0 && i < n ? i : ((i % n) + n) % n)];
  }
  /// Unit vector along edge i, from vertex i to vertex i+1.
  Vec2 EdgeDirection(int i) const;
  double EdgeLength(int i) const;
  /// Unit normal of edge i pointing into the polygon (left of a CCW edge).
  Vec2 InwardNormal(int i) const;
  /// Area in m^2, always > 0.
  double Area() const { return area_; }
  /// Centroid of the enclosed area.
  const Vec2& AreaCentroid() const { return area_centroid_; }
  bool IsConvex() const;
  /// True when p is strictly inside (not on the boundary within tol).
  bool ContainsStrictly(const Vec2& p, double tol = 1e-12) const;
  /// Distance from p to the boundary.
  double BoundaryDistance(const Vec2& p) const;
  /// The boundary point nearest p (the first edge's, on a tie).
  Vec2 ClosestBoundaryPoint(const Vec2& p) const;
  /// The edge that point lies on (the first, on a tie); -1 when no distance is finite
  /// (p not a number).
  int ClosestEdge(const Vec2& p) const;
  /// Same as BoundaryDistance(p) > distance, but stops at the first edge within
  /// distance and skips edges whose bounding box is provably farther.
  bool BoundaryFartherThan(const Vec2& p, double distance) const;
  /// Largest distance between two vertices.
  double Diameter() const;

 private:
  std::vector<Vec2> vertices_;
  double area_ = 0.0;
  Vec2 area_centroid_ = Vec2::Zero();
  // Bounding box and largest |coordinate| of the vertices, for exact early rejects.
  Vec2 box_lo_ = Vec2::Zero();
  Vec2 box_hi_ = Vec2::Zero();
  double max_abs_ = 0.0;
};

/// The polygon's area moments about the origin of its frame (Green's theorem): the
/// integrals over its area of 1, x, y, x^2, y^2 and x y.
struct AreaMoments {
  double a = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
};
AreaMoments ComputeAreaMoments(const Polygon& polygon);

/// The moment of inertia (kg m^2) about the axis normal to the plane through `com` of
/// a uniform plate of the polygon's shape and mass `mass`.
double PlateInertia(const Polygon& polygon, const Vec2& com, double mass);

/// Convex hull of a point set, CCW, without collinear points. Uses CGAL.
std::vector<Vec2> ConvexHull(const std::vector<Vec2>& points);

/// Indices of the polygon's vertices on its convex hull, CCW, without collinear ones.
std::vector<int> ConvexHullVertexIndices(const Polygon& polygon);

/// Convex pieces of a simple CCW polygon, made of its own vertices: the polygon itself
/// when convex; else CGAL's optimal convex partition (fewest pieces, O(n^4)) when it
/// has at most `optimal_up_to` vertices, and otherwise its Hertel-Mehlhorn
/// approximation (at most four times the fewest pieces).
std::vector<std::vector<Vec2>> ConvexPartition(const Polygon& polygon, int optimal_up_to = 0);

/// A hull edge the object can lie on. Its index is the polygon vertex it starts at:
/// for a true polygon edge this is the edge index; an edge of the hull that bridges a
/// concavity (from vertex i to a later vertex j) is also named by i.
struct RestingEdge {
  int index = 0;        ///< polygon vertex where the hull edge starts
  int end_vertex = 0;   ///< polygon vertex where it ends
  double margin = 0.0;  ///< distance (m) from the CoM's foot point to the nearer end
};

/// Hull edges on which the object rests stably under gravity: the foot of the CoM
/// lies strictly inside the edge (margin > min_margin).
std::vector<RestingEdge> StableRestingEdges(const Polygon& polygon, const Vec2& com,
                                            double min_margin = 1e-9);

}  // namespace tippick
