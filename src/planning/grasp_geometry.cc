#include "planning/grasp_geometry.h"

#include <algorithm>
#include <cmath>

#include "planning/quasistatic.h"
#include "tippick/planning/plan.h"

namespace tippick::quasistatic {

void WorldVertices(const Polygon& polygon, const Vec3& pose, std::vector<Vec2>* out) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const std::vector<Vec2>& body = polygon.vertices();
  out->resize(body.size());
  for (std::size_t i = 0; i < body.size(); ++i) {
    const Vec2& p = body[i];
    (*out)[i] = Vec2(c * p.x() - s * p.y() + pose.x(), s * p.x() + c * p.y() + pose.y());
  }
}

std::vector<Vec2> WorldVertices(const Polygon& polygon, const Vec3& pose) {
  std::vector<Vec2> out;
  WorldVertices(polygon, pose, &out);
  return out;
}

std::vector<Contact> GroundContacts(const std::vector<Vec2>& vertices_W, double mu) {
  std::vector<Contact> out;
  for (const Vec2& v : vertices_W) {
    if (v.y() <= kOnGround) out.push_back(Contact{Vec2(v.x(), 0.0), Vec2(0, 1), mu});
  }
  return out;
}

// Computing atan2 for every vertex is the cost, so most vertices are ruled out without
// it, exactly. Work in the counter-clockwise frame: m = d turning CCW, m = d mirrored
// (x -> -x) turning CW, where phi(m) = pi - atan2(max(m.y, 0), m.x) is the turn in both
// cases. Take a reference r above the pivot whose phi is surely > 1e-12 (m.x >= 0, or
// m.y >= 1e-6 |m.x|), and a vertex i above the pivot (m.y > 0) with
// cross(m_i, m_r) > 1e-9 |m_i|_1 |m_r|_1. Then the true angles differ by at least
// asin(1e-9 - rounding) ~ 1e-9 rad, phi_i's true angle being the larger, while the
// computed phi is within a few ulps of pi (~1e-15 rad) of its true angle: so
// phi_i > phi_r >= the minimum, and i can neither be the minimum nor tie with it.
// Every other vertex gets its phi by the plain formula of its direction, and the scan
// keeps the plain order and comparisons, so the result is the plain scan's to the bit.
double SwitchAngle(const std::vector<Vec2>& vertices_W, int pivot, double dir, int* landing) {
  double best = INFINITY;
  const int n = static_cast<int>(vertices_W.size());
  const Vec2 pivot_W = vertices_W[static_cast<std::size_t>(pivot)];
  const double mirror = dir > 0 ? 1.0 : -1.0;
  const auto from_pivot = [&](int i) { return Vec2(vertices_W[static_cast<std::size_t>(i)] - pivot_W); };
  // Looked at: not the pivot, nor within 1e-12 of it. |d| as rounded is at least
  // |d.x| (1 - 2 eps), so no square root is needed when a coordinate is >= 2e-12.
  const auto looked_at = [&](int i, const Vec2& d) {
    return i != pivot && (std::abs(d.x()) >= 2e-12 || std::abs(d.y()) >= 2e-12 || !(d.norm() < kRoundoff));
  };
  int ref = -1;
  Vec2 m_ref = Vec2::Zero();
  bool prune = true;
  for (int i = 0; i < n; ++i) {
    const Vec2 d = from_pivot(i);
    if (!looked_at(i, d)) continue;
    if (!(std::abs(d.x()) < 1e150 && std::abs(d.y()) < 1e150)) prune = false;
    const Vec2 m(mirror * d.x(), d.y());
    const bool surely_valid = m.y() > 0 && (m.x() >= 0 || m.y() >= 1e-6 * -m.x());
    if (surely_valid && (ref < 0 || Cross(m_ref, m) > 0)) {
      ref = i;
      m_ref = m;
    }
  }
  const auto phi_of = [&](const Vec2& d) {
    const double up = std::atan2(std::max(d.y(), 0.0), d.x());  // in [0, pi]
    return dir > 0 ? kPi - up : up;
  };
  double phi_ref = 0.0;
  double norm1_ref = 0.0;
  if (prune && ref >= 0) {
    phi_ref = phi_of(from_pivot(ref));
    norm1_ref = std::abs(m_ref.x()) + std::abs(m_ref.y());
  } else {
    ref = -1;
  }
  for (int i = 0; i < n; ++i) {
    const Vec2 d = from_pivot(i);
    if (!looked_at(i, d)) continue;
    double phi;
    if (i == ref) {
      phi = phi_ref;
    } else {
      const Vec2 m(mirror * d.x(), d.y());
      if (ref >= 0 && m.y() > 0 && Cross(m, m_ref) > 1e-9 * ((std::abs(m.x()) + std::abs(m.y())) * norm1_ref)) {
        continue;  // phi > phi_ref: see above
      }
      phi = phi_of(d);
    }
    if (phi > kRoundoff && phi < best) {
      best = phi;
      *landing = i;
    }
  }
  return best;
}

std::vector<CircleHit> CircleHits(const Polygon& polygon, const Vec2& c_B, double r) {
  std::vector<CircleHit> hits;
  for (int i = 0; i < polygon.size(); ++i) {
    const Vec2 a = polygon.vertex(i), d = polygon.vertex(i + 1) - a;
    // |a + t d - c| = r  ->  t^2 |d|^2 + 2 t d.(a - c) + |a - c|^2 - r^2 = 0
    const double qa = d.squaredNorm(), qb = 2 * d.dot(a - c_B), qc = (a - c_B).squaredNorm() - r * r;
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0) continue;
    for (const double sign : {-1.0, 1.0}) {
      const double t = (-qb + sign * std::sqrt(disc)) / (2 * qa);
      if (t < -kRoundoff || t > 1 + kRoundoff) continue;
      hits.push_back(CircleHit{i, t, Vec2(a + std::clamp(t, 0.0, 1.0) * d)});
    }
  }
  return hits;
}

Vec3 RestingPose(const Polygon& polygon, const Vec2& com_B, int i, int j, double start_x) {
  const double theta = -Angle(polygon.vertex(j) - polygon.vertex(i));
  Vec3 pose(0, 0, theta);
  const Vec2 a = ToWorld(pose, polygon.vertex(i));
  const Vec2 c = ToWorld(pose, com_B);
  pose.x() = start_x - c.x();
  pose.y() = -a.y();
  return pose;
}

}  // namespace tippick::quasistatic
