// The geometry of the hybrid model's states: boundary points, grasps, poses, and the arm.

#include "planning/hybrid_impl.h"

#include <algorithm>
#include <cmath>

#include "planning/grasp_geometry.h"
#include "planning/quasistatic.h"
#include "planning/standoff.h"
#include "planning/timing.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/equilibrium.h"

namespace tippick::hybrid {

using namespace quasistatic;  // NOLINT: the shared tolerances and angle helpers

Model::Impl::BoundaryPoint Model::Impl::Point(int edge, double t) const {
  const double len = poly.EdgeLength(edge);
  const double inset = ContactInset(len);
  BoundaryPoint b;
  b.edge = edge;
  b.p_B = poly.vertex(edge) + t * (poly.vertex(edge + 1) - poly.vertex(edge));
  b.s = cumulative[static_cast<std::size_t>(edge)] + t * len;
  b.usable = t * len >= inset - kRoundoff && (1 - t) * len >= inset - kRoundoff;
  return b;
}

Model::Impl::BoundaryPoint Model::Impl::AtArc(double u) const {
  u = std::fmod(u, perimeter);
  if (u < 0) u += perimeter;
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
  const int edge = std::clamp(static_cast<int>(it - cumulative.begin()) - 1, 0, n - 1);
  const double len = poly.EdgeLength(edge);
  return Point(edge, std::clamp((u - cumulative[static_cast<std::size_t>(edge)]) / len, 0.0, 1.0));
}

std::vector<Model::Impl::BoundaryPoint> Model::Impl::Circle(const Vec2& c_B, double u) const { return Hits(c_B, problem.gripper.delta, u); }

std::vector<Model::Impl::BoundaryPoint> Model::Impl::Hits(const Vec2& c_B, double r, double u) const {
  std::vector<BoundaryPoint> hits;
  for (const CircleHit& hit : CircleHits(poly, c_B, r)) {
    const BoundaryPoint b = Point(hit.edge, std::clamp(hit.t, 0.0, 1.0));
    const bool seen = std::any_of(hits.begin(), hits.end(),
                                  [&](const BoundaryPoint& h) { return (h.p_B - b.p_B).norm() < kSame; });
    if (!seen) hits.push_back(b);
  }
  auto after = [&](const BoundaryPoint& b) {
    const double d = std::fmod(b.s - u + perimeter, perimeter);
    return d < 0 ? d + perimeter : d;
  };
  std::stable_sort(hits.begin(), hits.end(),
                   [&](const BoundaryPoint& x, const BoundaryPoint& y) { return after(x) < after(y); });
  return hits;
}

std::optional<Model::Impl::Fingers> Model::Impl::FingersOf(const State& s) const {
  if (s.grasp < 0 || s.grasp >= kMaxModes) return std::nullopt;
  const BoundaryPoint f1 = AtArc(s.u);
  const std::vector<BoundaryPoint> modes = Circle(f1.p_B, f1.s);
  if (s.grasp >= static_cast<int>(modes.size())) return std::nullopt;
  return Fingers{f1, modes[static_cast<std::size_t>(s.grasp)]};
}

Vec2 Model::Impl::GraspW(const Fingers& f, const Vec3& pose) const {
  return 0.5 * (ToWorld(pose, f.f1.p_B) + ToWorld(pose, f.f2.p_B));
}

Vec3 Model::Impl::Pose(const State& s) const {
  const int v = s.pivot % n;
  const Vec2 p = Rotate(s.theta, poly.vertex(v));
  const Vec2 up = s.pivot >= n ? LiftOffset(s).value_or(Vec2(0.0, LiftRiseOf(s))) : Vec2(0.0, 0.0);
  Vec3 pose(s.x - p.x(), -p.y() + up.y(), s.theta);
  if (arm) pose.x() += up.x();  // the arm's lift moves sideways too
  return pose;
}

Vec2 Model::Impl::Base(const State& s) const {
  return arm->base == ArmBasePlacement::kWorldPoint ? arm->p_WB : Vec2(s.x, 0.0);
}

double Model::Impl::Branch(double angle, const JointLimits& j) {
  double c = std::fmod(angle - j.min, 2 * kPi);
  if (c < 0) c += 2 * kPi;
  return j.min + c;
}

Vec2 Model::Impl::Joints(const Vec2& base, const Vec2& f1_W, const Vec2& f2_W) const {
  return Vec2(Branch(Angle(f1_W - base), arm->theta1), Branch(Angle(f2_W - f1_W) - arm->phi_offset, arm->theta2));
}

bool Model::Impl::ArmTakes(const Vec2& base, const Vec2& f1_W, const Vec2& f2_W) const {
  if (!arm) return true;
  if (std::abs((f1_W - base).norm() - arm->link_a) > arm->reach_tolerance) return false;
  const Vec2 q = Joints(base, f1_W, f2_W);
  return q.x() <= arm->theta1.max + kRoundoff && q.y() <= arm->theta2.max + kRoundoff;
}

bool Model::Impl::ArmMoves(const Vec2& base, const Vec2& f1_from, const Vec2& f2_from, const Vec2& f1_to,
              const Vec2& f2_to) const {
  if (!arm) return true;
  const Vec2 jump = Joints(base, f1_to, f2_to) - Joints(base, f1_from, f2_from);
  return std::abs(jump.x()) < kPi && std::abs(jump.y()) < kPi;
}

double Model::Impl::LiftRiseOf(const State& s) const {
  State ground = s;
  ground.pivot = s.pivot % n;
  const std::optional<Fingers> f = FingersOf(s);
  const Vec3 pose = Pose(ground);
  if (!f) return options.lift_height;  // no grasp: the pivot's height, 0, is the lowest
  const Vec2 grasp = GraspW(*f, pose);
  return LiftRise(VerticesW(pose), grasp, ToWorld(pose, com_B), problem.object.mass * problem.gravity,
                  options.lift_height, problem.gripper.hold_stiffness);
}

std::optional<Model::Impl::LiftArc> Model::Impl::ArmLiftArc(const State& s) const {
  State ground = s;
  ground.pivot = s.pivot % n;
  const Vec2 centre = Base(s);
  const Vec2 d = ToWorld(Pose(ground), AtArc(s.u).p_B) - centre;
  const double r = d.norm();
  if (!(r > 0) || std::abs(d.x()) < 1e-9) return std::nullopt;
  const double top = (d.y() + LiftRiseOf(s)) / r;  // sin of the final angle
  if (top > 1.0) return std::nullopt;
  LiftArc arc{centre, r, Angle(d), 0.0};
  if (d.x() > 0) {
    arc.a1 = std::asin(top);  // counter-clockwise up to the top
  } else {
    if (arc.a0 < 0) arc.a0 += 2 * kPi;  // clockwise up to the top
    arc.a1 = kPi - std::asin(top);
  }
  return arc;
}

std::optional<Vec2> Model::Impl::LiftOffset(const State& s) const {
  if (!arm) return Vec2(0.0, LiftRiseOf(s));
  const std::optional<LiftArc> arc = ArmLiftArc(s);
  if (!arc) return std::nullopt;
  return arc->At(1.0) - arc->At(0.0);
}

std::vector<Vec2> Model::Impl::VerticesW(const Vec3& pose) const { return WorldVertices(poly, pose); }

}  // namespace tippick::hybrid
