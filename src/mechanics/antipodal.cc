#include "tippick/mechanics/antipodal.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <tuple>

#include "tippick/errors.h"

namespace tippick {
namespace {

// Contacts stay this far from the corners so a finger never lands on a vertex, where
// the normal is undefined: at most 0.5 mm, and at most 5% of a short edge.
constexpr double kMaxInset = 0.5e-3;
constexpr double kInsetFraction = 0.05;

// Below this |sin| between edge directions the Minkowski difference of two edges is a
// segment, and the contact positions come from the 1-D overlap instead of a 2x2 solve.
constexpr double kParallelSin = 1e-12;
// Slack (rad) so cones that touch exactly (mu = 0 on opposed edges, or 2 alpha equal
// to a corner angle) still count after rounding of the edge normals.
constexpr double kAngleTol = 1e-12;
// Relative slack on lengths, for tangencies of the finger circle and range ends.
constexpr double kRelTol = 1e-12;

// Unsigned angle in [0, pi]; atan2 keeps it accurate near 0 and pi, where acos is not.
double Angle(const Vec2& a, const Vec2& b) { return std::atan2(std::abs(Cross(a, b)), a.dot(b)); }

// An edge shortened by the inset at both ends: start + t * dir for t in [0, length].
struct Segment {
  Vec2 start;
  Vec2 dir;
  double length = 0.0;
  Vec2 normal;  // inward normal of the polygon edge
};

Segment InsetEdge(const Polygon& polygon, int i) {
  const double full = polygon.EdgeLength(i);
  const double inset = ContactInset(full);
  Segment s;
  s.dir = polygon.EdgeDirection(i);
  s.start = polygon.vertex(i) + inset * s.dir;
  s.length = full - 2.0 * inset;
  s.normal = polygon.InwardNormal(i);
  return s;
}

// The finger on edge a pushes along d = (q - p)/|q - p|, the one on edge b along -d.
double ContactMargin(const Vec2& v, const Vec2& n_a, const Vec2& n_b, double alpha) {
  return alpha - std::max(Angle(v, n_a), Angle(-v, n_b));
}

// Best contacts found so far on one edge pair.
class BestPair {
 public:
  BestPair(const Segment& a, const Segment& b, double alpha) : a_(a), b_(b), alpha_(alpha) {}

  // Considers p = a.start + t a.dir, q = b.start + s b.dir; t and s are clamped onto the
  // inset edges, which moves the points by at most the tolerance that admitted them.
  void Offer(double t, double s) {
    t = std::clamp(t, 0.0, a_.length);
    s = std::clamp(s, 0.0, b_.length);
    const Vec2 p = a_.start + t * a_.dir;
    const Vec2 q = b_.start + s * b_.dir;
    const double margin = ContactMargin(q - p, a_.normal, b_.normal, alpha_);
    if (margin >= -kAngleTol && (!found_ || margin > margin_)) {
      found_ = true;
      margin_ = margin;
      p_ = p;
      q_ = q;
    }
  }

  bool found() const { return found_; }
  AntipodalPair Pair(int edge_a, int edge_b) const {
    return AntipodalPair{edge_a, edge_b, p_, q_, std::max(0.0, margin_)};
  }

 private:
  const Segment& a_;
  const Segment& b_;
  double alpha_;
  bool found_ = false;
  double margin_ = 0.0;
  Vec2 p_ = Vec2::Zero();
  Vec2 q_ = Vec2::Zero();
};

// Parameters lambda in [0, length] where |o + lambda e| = radius (e a unit vector).
// A line that misses the circle by rounding only counts as tangent.
int CircleSideHits(const Vec2& o, const Vec2& e, double length, double radius, double hits[2]) {
  const double foot = -o.dot(e);
  const double dist = std::abs(Cross(o, e));
  const double tol = kRelTol * (radius + o.norm() + length);
  if (dist > radius + tol) return 0;
  // Within tol of tangency the two crossings are the foot itself: the square root would
  // turn a length error e into a spread of sqrt(2 r e), a spurious tilt of the line.
  // (r - d)(r + d) rather than r^2 - d^2: no cancellation otherwise.
  const double half = dist >= radius - tol ? 0.0 : std::sqrt((radius - dist) * (radius + dist));
  int count = 0;
  for (const double lambda : {foot - half, foot + half}) {
    if (lambda >= -tol && lambda <= length + tol) hits[count++] = std::clamp(lambda, 0.0, length);
    if (half == 0.0) break;
  }
  return count;
}

// Edges not parallel: v = q - p ranges over the parallelogram P = b - a. The margin is a
// tent in the direction of v peaking at the bisector of n_a and -n_b, so on the finger
// circle |v| = delta the best point is the bisector itself when it lies in P, else the
// nearest end of an arc of the circle inside P, i.e. a crossing of the circle with a
// side of P. Candidates are those few points; BestPair keeps the largest margin.
void SearchSkewEdges(const Segment& a, const Segment& b, double delta, BestPair& best) {
  const Vec2 c = b.start - a.start;
  const double sin_ab = Cross(a.dir, b.dir);

  const Vec2 bisector = a.normal - b.normal;
  if (bisector.norm() > 1e-9) {
    const Vec2 v = delta * bisector.normalized();
    // The point q = p + v lies on b's line; solving for t this way keeps q on that line
    // to rounding even when sin_ab is small and t itself is poorly conditioned.
    const double t = Cross(c - v, b.dir) / sin_ab;
    const double tol_a = kRelTol * (a.length + c.norm() + delta);
    if (t >= -tol_a && t <= a.length + tol_a) {
      const Vec2 p = a.start + std::clamp(t, 0.0, a.length) * a.dir;
      const double s = (p + v - b.start).dot(b.dir);
      const double tol_b = kRelTol * (b.length + c.norm() + delta);
      if (s >= -tol_b && s <= b.length + tol_b) best.Offer(t, s);
    }
  }

  double hits[2];
  for (const double t : {0.0, a.length}) {  // sides where p is an end of a
    const int n = CircleSideHits(c - t * a.dir, b.dir, b.length, delta, hits);
    for (int k = 0; k < n; ++k) best.Offer(t, hits[k]);
  }
  for (const double s : {0.0, b.length}) {  // sides where q is an end of b
    const int n = CircleSideHits(c + s * b.dir, -a.dir, a.length, delta, hits);
    for (int k = 0; k < n; ++k) best.Offer(hits[k], s);
  }
}

// Edges parallel: in the frame of edge a (x along a, y along n_a) edge b lies at height
// h, so |v| = delta fixes the x-offset e = x_q - x_p to +-sqrt(delta^2 - h^2). Both
// offsets are tried; for each, p slides over an interval with constant margin, and the
// middle of it keeps both fingers farthest from the corners.
void SearchParallelEdges(const Segment& a, const Segment& b, double delta, BestPair& best) {
  const Vec2 c = b.start - a.start;
  const double cos_ab = a.dir.dot(b.dir);  // +-1
  const double xb0 = c.dot(a.dir);
  const double xb1 = xb0 + b.length * cos_ab;
  const double h = std::abs(c.dot(a.normal) + 0.5 * b.length * b.dir.dot(a.normal));
  const double tol = kRelTol * (delta + c.norm() + a.length + b.length);
  if (h > delta + tol) return;
  // As for a tangency: an exact fit (delta equal to the gap) stays straight across, which
  // is what mu = 0 needs.
  const double offset = h >= delta - tol ? 0.0 : std::sqrt((delta - h) * (delta + h));
  for (const double e : {offset, -offset}) {
    const double lo = std::max(0.0, std::min(xb0, xb1) - e);
    const double hi = std::min(a.length, std::max(xb0, xb1) - e);
    if (lo <= hi + tol) {
      const double t = 0.5 * (lo + hi);
      best.Offer(t, (t + e - xb0) / cos_ab);
    }
    if (offset == 0.0) break;
  }
}

std::string Describe(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

}  // namespace

double ContactInset(double edge_length) { return std::min(kMaxInset, kInsetFraction * edge_length); }

std::vector<AntipodalPair> FindAntipodalPairs(const Polygon& polygon, double delta, double mu) {
  if (!std::isfinite(delta) || !(delta > 0.0)) {
    ThrowInvalidData("antipodal search: finger distance delta must be finite and > 0, got " +
                     Describe(delta) + " m");
  }
  if (!std::isfinite(mu) || !(mu >= 0.0)) {
    ThrowInvalidData("antipodal search: friction coefficient mu must be finite and >= 0, got " +
                     Describe(mu));
  }
  const double alpha = std::atan(mu);
  // Cheap pre-filter: the two cones share a direction only if angle(n_a, -n_b) <= 2 alpha.
  // The slack is generous; the exact margin test decides.
  const double min_cos = std::cos(2.0 * alpha) - 1e-9;

  const int n = polygon.size();
  std::vector<Segment> edges;
  edges.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) edges.push_back(InsetEdge(polygon, i));

  std::vector<AntipodalPair> pairs;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Segment& a = edges[static_cast<std::size_t>(i)];
      const Segment& b = edges[static_cast<std::size_t>(j)];
      if (-a.normal.dot(b.normal) < min_cos) continue;
      BestPair best(a, b, alpha);
      if (std::abs(Cross(a.dir, b.dir)) <= kParallelSin) {
        SearchParallelEdges(a, b, delta, best);
      } else {
        SearchSkewEdges(a, b, delta, best);
      }
      if (best.found()) pairs.push_back(best.Pair(i, j));
    }
  }

  // Margins equal up to rounding (symmetric shapes) count as ties, so such pairs come
  // out in edge order on every platform rather than by the last bit.
  const auto key = [](const AntipodalPair& x) {
    return std::make_tuple(-std::llround(x.margin * 1e12), x.edge_a, x.edge_b);
  };
  std::sort(pairs.begin(), pairs.end(),
            [&](const AntipodalPair& x, const AntipodalPair& y) { return key(x) < key(y); });
  return pairs;
}

}  // namespace tippick
