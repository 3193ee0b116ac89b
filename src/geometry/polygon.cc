#include "tippick/geometry/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/convex_hull_2.h>

#include "tippick/errors.h"

namespace tippick {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

double SignedArea(const std::vector<Vec2>& v) {
  double twice = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) twice += Cross(v[i], v[(i + 1) % v.size()]);
  return 0.5 * twice;
}

// Size of the point set, so tolerances scale with the object (mm parts and metre parts).
double Extent(const std::vector<Vec2>& v) {
  Vec2 lo = v.front(), hi = v.front();
  for (const Vec2& p : v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

// Drops repeated vertices and vertices where the boundary runs straight on. A vertex
// where the boundary turns back on itself (a spike) is kept, so the simplicity test
// rejects it rather than the clean-up hiding it.
std::vector<Vec2> RemoveRedundantVertices(std::vector<Vec2> v, double length_tol) {
  bool changed = true;
  while (changed && v.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < v.size() && v.size() >= 3; ++i) {
      const Vec2& prev = v[(i + v.size() - 1) % v.size()];
      const Vec2& next = v[(i + 1) % v.size()];
      const Vec2 in = v[i] - prev;
      const Vec2 out = next - v[i];
      const bool repeated = in.norm() <= length_tol;
      const bool straight_on =
          std::abs(Cross(in, out)) <= 1e-12 * in.norm() * out.norm() && in.dot(out) > 0.0;
      if (repeated || straight_on) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        --i;
      }
    }
  }
  return v;
}

Vec2 ComputeAreaCentroid(const std::vector<Vec2>& v, double area) {
  // Shoelace centroid about vertex 0, which keeps the sums well conditioned for
  // objects far from the origin.
  Vec2 sum = Vec2::Zero();
  const Vec2& o = v.front();
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const Vec2 a = v[i] - o, b = v[i + 1] - o;
    sum += Cross(a, b) * (a + b);
  }
  return o + sum / (6.0 * area);
}

double PointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

Polygon::Polygon(std::vector<Vec2> vertices) {
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      std::ostringstream msg;
      msg << "polygon vertex " << i << " is not a finite number";
      ThrowInvalidData(msg.str());
    }
  }
  if (vertices.size() < 3) {
    ThrowInvalidData("polygon has " + std::to_string(vertices.size()) +
                     " vertices; at least 3 are needed");
  }
  const double extent = Extent(vertices);
  if (!(extent > 0.0) || !std::isfinite(extent)) ThrowInvalidData("polygon has zero size");
  vertices = RemoveRedundantVertices(std::move(vertices), 1e-12 * extent);
  if (vertices.size() < 3) {
    ThrowInvalidData("polygon is degenerate: fewer than 3 distinct corners (collinear points?)");
  }
  std::vector<Point> points;
  points.reserve(vertices.size());
  for (const Vec2& p : vertices) points.emplace_back(p.x(), p.y());
  if (!CGAL::is_simple_2(points.begin(), points.end(), Kernel())) {
    ThrowInvalidData("polygon is not simple: its boundary intersects itself");
  }
  double area = SignedArea(vertices);
  if (!(std::abs(area) > 1e-12 * extent * extent)) ThrowInvalidData("polygon has zero area");
  if (area < 0.0) {
    std::reverse(vertices.begin() + 1, vertices.end());  // keep vertex 0 first
    area = -area;
  }
  vertices_ = std::move(vertices);
  area_ = area;
  area_centroid_ = ComputeAreaCentroid(vertices_, area_);
  box_lo_ = box_hi_ = vertices_.front();
  for (const Vec2& p : vertices_) {
    box_lo_ = box_lo_.cwiseMin(p);
    box_hi_ = box_hi_.cwiseMax(p);
    max_abs_ = std::max({max_abs_, std::abs(p.x()), std::abs(p.y())});
  }
}

Vec2 Polygon::EdgeDirection(int i) const { return (vertex(i + 1) - vertex(i)).normalized(); }

double Polygon::EdgeLength(int i) const { return (vertex(i + 1) - vertex(i)).norm(); }

Vec2 Polygon::InwardNormal(int i) const {
  const Vec2 d = EdgeDirection(i);
  return Vec2(-d.y(), d.x());  // left of a CCW edge
}

bool Polygon::IsConvex() const {
  for (int i = 0; i < size(); ++i) {
    if (Cross(vertex(i) - vertex(i - 1), vertex(i + 1) - vertex(i)) < 0.0) return false;
  }
  return true;
}

double Polygon::BoundaryDistance(const Vec2& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < size(); ++i) best = std::min(best, PointSegmentDistance(p, vertex(i), vertex(i + 1)));
  return best;
}

namespace {

// The point of edge i of `polygon` nearest p.
Vec2 NearestOnEdge(const Polygon& polygon, int i, const Vec2& p) {
  const Vec2 a = polygon.vertex(i), d = polygon.vertex(i + 1) - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return a + t * d;
}

}  // namespace

int Polygon::ClosestEdge(const Vec2& p) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < size(); ++i) {
    const double dist = (p - NearestOnEdge(*this, i, p)).norm();
    if (dist < best_d) {
      best_d = dist;
      best = i;
    }
  }
  return best;
}

Vec2 Polygon::ClosestBoundaryPoint(const Vec2& p) const {
  const int edge = ClosestEdge(p);
  return edge < 0 ? vertex(0) : NearestOnEdge(*this, edge, p);
}

bool Polygon::BoundaryFartherThan(const Vec2& p, double distance) const {
  // BoundaryDistance is the smallest edge distance that is not NaN (std::min drops
  // NaN), or infinity; it exceeds `distance` exactly when no edge distance is
  // <= distance and infinity > distance.
  if (std::isnan(distance)) return false;
  // An edge whose bounding box lies more than `reach` from p along x or y is farther
  // than `distance` however PointSegmentDistance rounds: its closest point stays
  // within a few ulps of max_abs_ of the box, and the norm is at least the axis gap
  // minus a few ulps of it. The 1e-9 relative slack is ~10^6 times that rounding.
  const double reach = distance + 1e-9 * (max_abs_ + std::abs(distance)) + 1e-150;
  const std::size_t n = vertices_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = vertices_[i];
    const Vec2& b = vertices_[i + 1 == n ? 0 : i + 1];
    if (p.x() - std::max(a.x(), b.x()) > reach || std::min(a.x(), b.x()) - p.x() > reach ||
        p.y() - std::max(a.y(), b.y()) > reach || std::min(a.y(), b.y()) - p.y() > reach) {
      continue;
    }
    if (PointSegmentDistance(p, a, b) <= distance) return false;
  }
  return std::numeric_limits<double>::infinity() > distance;
}

bool Polygon::ContainsStrictly(const Vec2& p, double tol) const {
  // Outside the bounding box nothing toggles the crossing parity below: at or above
  // the top or below the bottom no edge straddles p.y; right of the box every crossing
  // x is left of p (the interpolated x stays within a few ulps of max_abs_ of the
  // box); left of it every straddling edge toggles, and a closed boundary has an even
  // number of them. So the answer there is false, as the full test would say.
  const double slack = 1e-9 * max_abs_;
  if (!(p.y() >= box_lo_.y() && p.y() < box_hi_.y() && p.x() >= box_lo_.x() - slack &&
        p.x() <= box_hi_.x() + slack)) {
    if (!std::isnan(p.x()) && !std::isnan(p.y())) return false;
  }
  // Even-odd crossing test; points within tol of the boundary count as outside.
  bool inside = false;
  const std::size_t n = vertices_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = vertices_[i];
    const Vec2& b = vertices_[i + 1 == n ? 0 : i + 1];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x > p.x()) inside = !inside;
    }
  }
  return inside && BoundaryFartherThan(p, tol);
}

AreaMoments ComputeAreaMoments(const Polygon& polygon) {
  AreaMoments m;
  const int n = polygon.size();
  for (int i = 0; i < n; ++i) {
    const Vec2& p = polygon.vertex(i);
    const Vec2& q = polygon.vertex(i + 1);
    const double c = p.x() * q.y() - q.x() * p.y();
    m.a += c / 2;
    m.sx += c * (p.x() + q.x()) / 6;
    m.sy += c * (p.y() + q.y()) / 6;
    m.sxx += c * (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) / 12;
    m.syy += c * (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) / 12;
    m.sxy += c * (p.x() * q.y() + 2 * p.x() * p.y() + 2 * q.x() * q.y() + q.x() * p.y()) / 24;
  }
  return m;
}

double PlateInertia(const Polygon& polygon, const Vec2& com, double mass) {
  const AreaMoments m = ComputeAreaMoments(polygon);
  // The polar moment about com: the integral of |p - com|^2.
  const double polar = m.sxx + m.syy - 2 * (com.x() * m.sx + com.y() * m.sy) + com.squaredNorm() * m.a;
  return mass / m.a * polar;
}

double Polygon::Diameter() const {
  double best = 0.0;
  for (std::size_t i = 0; i < vertices_.size(); ++i)
    for (std::size_t j = i + 1; j < vertices_.size(); ++j)
      best = std::max(best, (vertices_[i] - vertices_[j]).norm());
  return best;
}

std::vector<Vec2> ConvexHull(const std::vector<Vec2>& points) {
  std::vector<Point> in;
  in.reserve(points.size());
  for (const Vec2& p : points) in.emplace_back(p.x(), p.y());
  std::vector<Point> out;
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out), Kernel());
  std::vector<Vec2> hull;
  hull.reserve(out.size());
  for (const Point& p : out) hull.emplace_back(p.x(), p.y());
  return hull;
}

std::vector<int> ConvexHullVertexIndices(const Polygon& polygon) {
  // The hull of a simple polygon visits its hull vertices in the polygon's own cyclic
  // order, so matching hull points back to indices in one pass keeps it CCW.
  const std::vector<Vec2> hull = ConvexHull(polygon.vertices());
  std::vector<int> indices;
  for (int i = 0; i < polygon.size(); ++i) {
    if (std::find(hull.begin(), hull.end(), polygon.vertex(i)) != hull.end()) indices.push_back(i);
  }
  return indices;
}

std::vector<RestingEdge> StableRestingEdges(const Polygon& polygon, const Vec2& com,
                                            double min_margin) {
  const std::vector<int> hull = ConvexHullVertexIndices(polygon);
  std::vector<RestingEdge> edges;
  for (std::size_t k = 0; k < hull.size(); ++k) {
    const int i = hull[k];
    const int j = hull[(k + 1) % hull.size()];
    const Vec2& a = polygon.vertex(i);
    const Vec2& b = polygon.vertex(j);
    const double length = (b - a).norm();
    const double t = (com - a).dot(b - a) / length;  // foot of the CoM along the edge
    const double margin = std::min(t, length - t);
    if (margin > min_margin) edges.push_back(RestingEdge{i, j, margin});
  }
  std::sort(edges.begin(), edges.end(),
            [](const RestingEdge& x, const RestingEdge& y) { return x.index < y.index; });
  return edges;
}

}  // namespace tippick
