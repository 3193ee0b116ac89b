#pragma once
// Telling, from the outline alone, that a run of the analytic procedure will fail
// because finger 1 reaches the ground before the lift. Private to src/planning.

#include <algorithm>
#include <cmath>
#include <vector>

#include "planning/analytic_procedure.h"
#include "planning/quasistatic.h"
#include "tippick/mechanics/antipodal.h"

namespace tippick::analytic {

// Tells, from the outline alone, that a run will fail because finger 1 reaches the
// ground before the lift, so that the run need not be simulated.
//
// Why that is exact. Finger 1 stays where it is on the object for the whole run (a
// regrasp swings finger 2), and while tipping the object rolls over its hull: about the
// pivot until the hull vertex behind it lands, then about that one. So the object
// passes through one pose per hull edge, lying on it, turned from the start by the sum
// of the hull's exterior angles in between. Procedure::Run samples each of these poses
// and the one where finger 1's normal meets the friction cone (lift_tilt) around the
// vertical (an increment never goes past a landing and is cut short to meet the cone),
// and fails as soon as finger 1 is below its radius at one. It can lift only from the
// cone on, and every landing before it is passed on the way, whatever else the run
// does (a regrasp does not move the object; any other failure only ends the run
// sooner). So when finger 1 is lower than its radius above a hull edge the object
// lands on before its normal reaches the cone, or where it reaches it, the run fails.
//
// The outline stands in for the run's own landing search (SwitchAngle) only where that
// search cannot pick another vertex: each hull edge used has every other vertex well
// above it. Heights and angles keep a margin (kTolerance, relative to the object's
// size for heights) far beyond the rounding the run's poses pick up, so no answer
// rests on the last bits; in doubt the answer is "not doomed" and the run is simulated.
class RollAhead {
 public:
  RollAhead(const Setup& setup, const Vec3& start, int rest_i, int rest_j)
      : s_(setup), start_(start), rest_i_(rest_i), rest_j_(rest_j) {}

  bool FingerOneGroundedBeforeCone(const Finger& f1, double lift_tilt) {
    if (!prepared_) Prepare();
    if (landings_.empty()) return false;
    const double tilt = quasistatic::Wrap(quasistatic::Angle(Rotate(start_.z(), s_.polygon.InwardNormal(f1.edge))) - kPi / 2);
    if (std::abs(tilt) <= lift_tilt + kTolerance) return false;  // lifts at once, or nearly
    // Rotation until finger 1's normal first enters the cone, from below (Run's to_cone).
    const double to_cone = tilt < 0 ? -lift_tilt - tilt : 2 * kPi - lift_tilt - tilt;
    const double lowest = s_.finger_radius - kTolerance * size_;
    std::size_t m = 0;
    for (; m < landings_.size() && landings_[m].turned < to_cone - kTolerance; ++m) {
      if (!Clean(m)) return false;
      if (HeightTurned(f1.p_B, landings_[m].from, landings_[m].to, 0.0) < lowest) return true;
    }
    // The pose where the normal meets the cone, turned on from the last landing (or the
    // start) about its pivot, is sampled too: Run cuts the increment short to reach it
    // and checks finger 1 there before it tries to lift.
    if (m == landings_.size() || !(landings_[m].turned > to_cone + kTolerance) || !Clean(m)) return false;
    const double turned = m == 0 ? 0.0 : landings_[m - 1].turned;
    if (!(to_cone - turned > kTolerance)) return false;
    const int from = m == 0 ? rest_i_ : landings_[m - 1].from, to = m == 0 ? rest_j_ : landings_[m - 1].to;
    return HeightTurned(f1.p_B, from, to, to_cone - turned) < lowest;
  }

 private:
  static constexpr double kTolerance = 1e-7;  // rad, and metres per metre of object size

  // The object lying on hull edge from -> to, turned from the start by `turned`.
  struct Landing {
    int from, to;
    double turned;
  };

  // The landings of one turn, in the order the object rolls onto them; none when the
  // start is not a hull edge or the hull turns by too little at a vertex.
  void Prepare() {
    prepared_ = true;
    const Polygon& poly = s_.polygon;
    const int n = poly.size();
    Vec2 lo = poly.vertex(0), hi = poly.vertex(0);
    for (const Vec2& v : poly.vertices()) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    size_ = (hi - lo).norm();
    // A polygon turning left by more than kTolerance at every vertex is strictly convex
    // and its own hull; any other needs its hull worked out.
    convex_ = true;
    for (int i = 0; i < n && convex_; ++i) {
      convex_ = ExteriorAngle(poly.vertex(i - 1), poly.vertex(i), poly.vertex(i + 1)) > kTolerance;
    }
    std::vector<int> hull;
    if (convex_) {
      for (int i = 0; i < n; ++i) hull.push_back(i);
    } else {
      hull = ConvexHullVertexIndices(poly);
    }
    const int h = static_cast<int>(hull.size());
    const auto it = std::find(hull.begin(), hull.end(), rest_i_);
    if (h < 3 || it == hull.end()) return;
    const int k = static_cast<int>(it - hull.begin());
    const auto hull_vertex = [&](int m) { return hull[static_cast<std::size_t>(((m % h) + h) % h)]; };
    if (hull_vertex(k + 1) != rest_j_) return;
    double turned = 0.0;
    for (int m = 1; m <= h; ++m) {
      // Landing on the edge from hull vertex k - m to k - m + 1, after pivoting on the
      // latter: the turn is the exterior angle there.
      const int from = hull_vertex(k - m), to = hull_vertex(k - m + 1);
      const double exterior = ExteriorAngle(poly.vertex(from), poly.vertex(to), poly.vertex(hull_vertex(k - m + 2)));
      if (!(exterior > kTolerance)) {
        landings_.clear();
        return;
      }
      turned += exterior;
      if (turned >= 2 * kPi - kTolerance) break;
      landings_.push_back(Landing{from, to, turned});
    }
    clean_.assign(landings_.size(), -1);
  }

  // Height of body point p when the object, lying on the hull edge from -> to, has
  // turned on by `turn` about `from` (its pivot from there on).
  double HeightTurned(const Vec2& p, int from, int to, double turn) const {
    const Vec2 u = s_.polygon.vertex(from);
    const Vec2 along = (s_.polygon.vertex(to) - u).normalized();
    const Vec2 d = p - u;
    return d.dot(along) * std::sin(turn) + Cross(along, d) * std::cos(turn);
  }

  // The left turn (rad, in (-pi, pi]) of the boundary a -> b -> c at b.
  static double ExteriorAngle(const Vec2& a, const Vec2& b, const Vec2& c) {
    const Vec2 in = b - a, out = c - b;
    return std::atan2(Cross(in, out), in.dot(out));
  }

  // Every vertex but the edge's own lies well above hull edge m (inside the hull), so
  // the run lands on exactly this edge's start next and pivots there. On a strictly
  // convex polygon the height above an edge's line rises and then falls along the
  // boundary, so the edge's two neighbours are the lowest of the others.
  bool Clean(std::size_t m) {
    if (clean_[m] < 0) {
      const int from = landings_[m].from, to = landings_[m].to;
      const Vec2 u = s_.polygon.vertex(from), w = s_.polygon.vertex(to);
      const double min_cross = kTolerance * size_ * (w - u).norm();  // height * |w - u|
      const auto above = [&](int i) { return Cross(w - u, s_.polygon.vertex(i) - u) > min_cross; };
      bool clean = true;
      if (convex_) {
        clean = above(from - 1) && above(to + 1);
      } else {
        for (int i = 0; i < s_.polygon.size() && clean; ++i) clean = i == from || i == to || above(i);
      }
      clean_[m] = clean ? 1 : 0;
    }
    return clean_[m] == 1;
  }

  const Setup& s_;
  Vec3 start_;
  int rest_i_, rest_j_;
  bool prepared_ = false;
  bool convex_ = false;  // strictly convex: the polygon is its own hull
  double size_ = 0.0;  // the diagonal of the object's bounding box, m
  std::vector<Landing> landings_;
  std::vector<signed char> clean_;  // per landing: -1 not yet known, 0 no, 1 yes
};

}  // namespace tippick::analytic
