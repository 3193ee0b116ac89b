// The hybrid model's operations: approach, tip, regrasp and lift.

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

std::vector<Model::Impl::ArmSpot> Model::Impl::ArmSpots(const State& s) const {
  const Vec3 pose = Pose(s);
  const std::vector<Vec2> vertices = VerticesW(pose);
  std::vector<std::pair<Vec2, int>> bases;  // axis in W, pivot vertex
  if (arm->base == ArmBasePlacement::kWorldPoint) {
    bases.emplace_back(arm->p_WB, s.pivot);
  } else {
    int left = s.pivot, right = s.pivot;
    for (int i = 0; i < n; ++i) {
      const Vec2& v = vertices[static_cast<std::size_t>(i)];
      if (v.y() > kOnGround) continue;
      if (v.x() < vertices[static_cast<std::size_t>(left)].x()) left = i;
      if (v.x() > vertices[static_cast<std::size_t>(right)].x()) right = i;
    }
    bases.emplace_back(vertices[static_cast<std::size_t>(left)], left);
    if (right != left) bases.emplace_back(vertices[static_cast<std::size_t>(right)], right);
  }
  std::vector<ArmSpot> spots;
  for (const auto& [base_W, pivot] : bases) {
    const Vec2 base_B = Rotate(-pose.z(), base_W - pose.head<2>());
    const double x = arm->base == ArmBasePlacement::kWorldPoint ? s.x : base_W.x();
    for (const BoundaryPoint& b : Hits(base_B, arm->link_a, 0.0)) spots.push_back(ArmSpot{b.s, pivot, x});
  }
  return spots;
}

State Model::Impl::Approach(const State& s, const Control& c, Trace* trace) const {
  if (s.grasp != kNoGrasp || s.pivot >= n) return Broken(s);
  State out = s;
  if (arm) {
    const std::vector<ArmSpot> spots = ArmSpots(s);
    if (spots.empty()) return Broken(s);
    const int count = static_cast<int>(spots.size());
    const ArmSpot& spot =
        spots[static_cast<std::size_t>(std::clamp(static_cast<int>(std::floor((c.a + 1) / 2 * count)), 0, count - 1))];
    out.u = spot.u;
    out.pivot = spot.pivot;
    out.x = spot.x;
  } else {
    out.u = std::clamp((c.a + 1) / 2, 0.0, 1.0) * perimeter;
  }
  if (out.u >= perimeter) out.u = 0.0;
  const BoundaryPoint f1 = AtArc(out.u);
  const int modes = static_cast<int>(Circle(f1.p_B, f1.s).size());
  if (modes == 0) return Broken(s);
  out.grasp = std::min({modes - 1, kMaxModes - 1, static_cast<int>(std::floor((c.b + 1) / 2 * modes))});
  return Approached(out, trace) ? out : Broken(s);
}

bool Model::Impl::Approached(const State& out, Trace* trace) const {
  if (out.pivot >= n) return false;
  const std::optional<Fingers> f = FingersOf(out);
  if (!f) return false;
  const double margin = GraspedMargin(out, *f);
  if (margin < -kMarginTol) return false;
  PlanStep step;
  step.kind = StepKind::kApproach;
  AddStep(trace, step);
  RecordAt(trace, out, *f, Phase::kBoth, margin);
  return true;
}

double Model::Impl::MaxIncrement(const Vec3& pose, const Vec2& pivot_W, const Fingers& f, const StandoffTurns& turns) const {
  const std::array<Vec2, 2> fingers{ToWorld(pose, f.f1.p_B), ToWorld(pose, f.f2.p_B)};
  double radius = (pose.head<2>() - pivot_W).norm();
  for (std::size_t i = 0; i < 2; ++i) {
    radius = std::max(radius, (fingers[i] - pivot_W).norm());
    if (turns[i]) radius = std::max(radius, (IdleAt(fingers[i], fingers[1 - i], *turns[i]) - pivot_W).norm());
  }
  double phi = options.max_rotation;
  if (radius > 0) phi = std::min(phi, options.max_travel / radius);
  return phi;
}

State Model::Impl::Tip(const State& s, const Control& c, Trace* trace) const {
  if (s.grasp >= kMaxModes || s.pivot >= n) return Broken(s);
  const double total = std::abs(c.a) * options.max_tip;
  if (!(total > 1e-6)) return Broken(s);
  const double dir = c.a > 0 ? 1.0 : -1.0;
  const std::optional<Fingers> f = FingersOf(s);
  if (!f) return Broken(s);
  // The pivot: the ground vertex on the side the object turns towards; with the
  // arm, the one at its motor axis.
  State cur = s;
  const std::vector<Vec2> start_vertices = VerticesW(Pose(s));
  if (arm) {
    const std::vector<Vec2>& vertices = start_vertices;
    int pivot = -1;
    for (int i = 0; i < n; ++i) {
      const Vec2& v = vertices[static_cast<std::size_t>(i)];
      if (v.y() <= kOnGround && (v - Base(s)).norm() <= arm->reach_tolerance) pivot = i;
    }
    if (pivot < 0) return Broken(s);
    cur.pivot = pivot;
    cur.x = vertices[static_cast<std::size_t>(pivot)].x();
  } else {
    const std::vector<Vec2>& vertices = start_vertices;
    int pivot = s.pivot;
    for (int i = 0; i < n; ++i) {
      const Vec2& v = vertices[static_cast<std::size_t>(i)];
      if (v.y() > kOnGround) continue;
      const double x_best = vertices[static_cast<std::size_t>(pivot)].x();
      if ((dir > 0 && v.x() < x_best) || (dir < 0 && v.x() > x_best)) pivot = i;
    }
    cur.pivot = pivot;
    cur.x = vertices[static_cast<std::size_t>(pivot)].x();
  }
  const StandoffTurns standoff_turns = StandoffTurnsOf(*f);
  // Lift guards: where a lift with the under finger's normal inside half its cone,
  // and inside the allowed fraction of it, first becomes possible.
  const double guard_fractions[2] = {0.5 * options.lift_cone_fraction, options.lift_cone_fraction};
  bool lift_at_start[2];
  for (int g = 0; g < 2; ++g) lift_at_start[g] = LiftMargin(*f, Pose(cur), guard_fractions[g]) >= -kMarginTol;
  double turned = 0.0;
  while (turned < total - kRoundoff) {
    const Vec3 pose = Pose(cur);
    const std::vector<Vec2> vertices = VerticesW(pose);
    const Vec2 pivot_W(cur.x, 0.0);
    int landing = -1;
    const double to_switch = quasistatic::SwitchAngle(vertices, cur.pivot, dir, &landing);
    double phi = std::min(total - turned, MaxIncrement(pose, pivot_W, *f, standoff_turns));
    const bool switching = to_switch <= phi;
    if (switching) phi = to_switch;
    State next = cur;
    next.theta = cur.theta + dir * phi;  // unwrapped: waypoints turn continuously
    const Vec3 next_pose = Pose(next);
    const std::vector<Vec2> next_vertices = VerticesW(next_pose);
    if (switching && !arm) {  // the arm turns about its axis only: it stops where another vertex lands
      next.pivot = landing;
      next.x = next_vertices[static_cast<std::size_t>(landing)].x();
    }
    double margin = GraspedMargin(next, *f);
    if (arm && !ArmMoves(Base(cur), ToWorld(pose, f->f1.p_B), ToWorld(pose, f->f2.p_B),
                         ToWorld(next_pose, f->f1.p_B), ToWorld(next_pose, f->f2.p_B))) {
      margin = -INFINITY;  // a joint would pass its end
    }
    if (margin < -kMarginTol) {
      // A guard: the tip ends at the last state that holds (where a regrasp is due,
      // or an obstacle is near); with no increment at all it is impossible.
      if (turned == 0.0) return Broken(s);
      break;
    }
    if (trace) {
      const State from = StandoffHolds(*trace, next, *f) ? cur : HandOver(trace, cur, dir * phi, *f);
      // Type I while the CoM is right of the pivot, Type II once it is left.
      const bool com_right = ToWorld(next_pose, com_B).x() > pivot_W.x();
      const TipType type = com_right ? TipType::kI : TipType::kII;
      const TurnDirection direction = dir > 0 ? TurnDirection::kCcw : TurnDirection::kCw;
      const PlanStep* last = trace->steps.empty() ? nullptr : &trace->steps.back();
      // A standoff is recorded at `from`, in the step `from` is in: before a new
      // step when only the type changes (the CoM crosses over the pivot on the way
      // to `next`).
      const bool same_tip = last && last->kind == StepKind::kTip && last->pivot == cur.pivot && last->direction == direction;
      if (same_tip) StandOff(trace, from, next, *f, standoff_turns);
      if (!same_tip || last->type != type) {
        PlanStep step;
        step.kind = StepKind::kTip;
        step.type = type;
        step.pivot = cur.pivot;
        step.direction = direction;
        step.pole = pivot_W;
        AddStep(trace, step);
      }
      if (!same_tip) StandOff(trace, from, next, *f, standoff_turns);
      RecordTip(trace, next_pose, *f, trace->holder >= 0 ? HolderMargin(*f, trace->holder, next_pose) : margin);
    }
    turned += phi;
    cur = next;
    if (switching) break;  // the operation ends where the pivot switches
    // Another guard: it ends where a lift becomes possible.
    bool lift_guard = false;
    for (int g = 0; g < 2; ++g) {
      lift_guard = lift_guard || (!lift_at_start[g] && LiftMargin(*f, next_pose, guard_fractions[g]) >= -kMarginTol);
    }
    if (lift_guard) break;
  }
  return cur;
}

double Model::Impl::LowestOnArc(double cy, double a0, double swing) const {
  const double lo = std::min(a0, a0 + swing), hi = std::max(a0, a0 + swing);
  // Does [lo, hi] contain -pi/2 + 2 pi k?
  const double k = std::ceil((lo + kPi / 2) / (2 * kPi));
  const bool bottom = -kPi / 2 + 2 * kPi * k <= hi;
  const double s = bottom ? -1.0 : std::min(std::sin(lo), std::sin(hi));
  return cy + problem.gripper.delta * s;
}

std::optional<Model::Impl::Landing> Model::Impl::SwingTarget(const BoundaryPoint& stay, const BoundaryPoint& move, double dir) const {
  const double start = Angle(move.p_B - stay.p_B);
  const BoundaryPoint* next = nullptr;
  double next_turn = INFINITY;
  const std::vector<BoundaryPoint> hits = Circle(stay.p_B, stay.s);
  for (const BoundaryPoint& h : hits) {
    const double offset = Wrap(Angle(h.p_B - stay.p_B) - start);
    if (std::abs(offset) < 1e-9) continue;  // the moving finger itself
    double turn = dir * offset;
    if (turn <= 0) turn += 2 * kPi;
    if (turn < next_turn) {
      next_turn = turn;
      next = &h;
    }
  }
  if (!next || !next->usable) return std::nullopt;
  return Landing{*next, dir * next_turn};
}

bool Model::Impl::SwingClearsCorners(const Vec2& stay, const Vec2& from, const Vec2& to, double start, double swing) const {
  const double clear = options.swing_clearance;
  if (!(clear > 0)) return true;
  for (int v = 0; v < poly.size(); ++v) {
    const Vec2& q = poly.vertex(v);
    if ((q - from).norm() < clear || (q - to).norm() < clear) continue;
    if (std::abs((q - stay).norm() - problem.gripper.delta) >= clear) continue;
    // The corner's angle from the start, measured in the swing's direction.
    const double at = Wrap(Angle(q - stay) - start);
    const double ahead = swing > 0 ? (at < 0 ? at + 2 * kPi : at) : (at > 0 ? at - 2 * kPi : at);
    if (std::abs(ahead) < std::abs(swing)) return false;
  }
  return true;
}

State Model::Impl::Regrasp(const State& s, const Control& c, bool about_finger1, Trace* trace) const {
  if (s.grasp >= kMaxModes || s.pivot >= n) return Broken(s);
  if (arm && !about_finger1) return Broken(s);  // finger 1 would leave the arm's circle
  const std::optional<Fingers> f = FingersOf(s);
  if (!f) return Broken(s);
  const BoundaryPoint& stay = about_finger1 ? f->f1 : f->f2;
  const BoundaryPoint& move = about_finger1 ? f->f2 : f->f1;
  const Vec3 pose = Pose(s);
  const std::vector<Contact> ground = GroundContacts(VerticesW(pose));
  // While the other finger is off, on less of the ground's friction (kRegraspFrictionShare).
  const double hold = WithOneFinger(FrictionScaled(ground, kRegraspFrictionShare), stay, pose);
  if (hold < -kMarginTol) return Broken(s);
  const std::optional<Landing> landing = SwingTarget(stay, move, c.a >= 0 ? 1.0 : -1.0);
  if (!landing) return Broken(s);

  // The new state, and the landing certified like any tipping state.
  State out = s;
  if (about_finger1) {
    const std::vector<BoundaryPoint> modes = Circle(stay.p_B, stay.s);
    out.grasp = kBroken;
    for (std::size_t k = 0; k < modes.size() && k < static_cast<std::size_t>(kMaxModes); ++k) {
      if ((modes[k].p_B - landing->point.p_B).norm() < kSame) out.grasp = static_cast<int>(k);
    }
  } else {
    out.u = landing->point.s;
    const std::vector<BoundaryPoint> modes = Circle(landing->point.p_B, landing->point.s);
    out.grasp = kBroken;
    for (std::size_t k = 0; k < modes.size() && k < static_cast<std::size_t>(kMaxModes); ++k) {
      if ((modes[k].p_B - stay.p_B).norm() < 1e-8) out.grasp = static_cast<int>(k);
    }
  }
  if (out.grasp == kBroken) return Broken(s);
  const std::optional<Fingers> g = FingersOf(out);
  if (!g) return Broken(s);
  // Grasp modes are indices into the circle's hits, and a grazing hit can be found
  // about one centre and missed about the other by rounding: the state must name
  // the fingers the swing put there, or the operation is refused.
  {
    const Vec2 want1 = about_finger1 ? stay.p_B : landing->point.p_B;
    const Vec2 want2 = about_finger1 ? landing->point.p_B : stay.p_B;
    if ((g->f1.p_B - want1).norm() > 1e-8 || (g->f2.p_B - want2).norm() > 1e-8) {
      return Broken(s);
    }
  }
  const double landed = GraspedMargin(out, *g);
  if (landed < -kMarginTol) return Broken(s);

  // The swing. Outside the object: the arc ends at the next crossing of the circle
  // with the boundary, so its interior is all inside or all outside; its midpoint
  // tells. Above the ground: the arc's lowest point, in closed form. The gripper
  // clear of obstacles and the ground: at the recorded waypoints, the density every
  // plan is collision-checked at.
  const double per = std::min(options.max_rotation, options.max_travel / problem.gripper.delta);
  const int record_n = std::max(1, static_cast<int>(std::ceil(std::abs(landing->swing) / per)));
  const double start = Angle(move.p_B - stay.p_B);
  const Vec2 stay_W = ToWorld(pose, stay.p_B);
  auto swung = [&](int k, int of) {
    const double a = start + landing->swing * k / of;
    return Vec2(stay.p_B + problem.gripper.delta * Vec2(std::cos(a), std::sin(a)));
  };
  if (poly.ContainsStrictly(swung(1, 2), 0.0)) return Broken(s);
  if (LowestOnArc(stay_W.y(), start + pose.z(), landing->swing) < problem.gripper.finger_radius - kRoundoff) {
    return Broken(s);
  }
  if (!SwingClearsCorners(stay.p_B, move.p_B, landing->point.p_B, start, landing->swing)) return Broken(s);
  Vec2 previous_W = ToWorld(pose, swung(0, record_n));
  for (int k = 1; k <= record_n; ++k) {
    const Vec2 p_W = ToWorld(pose, swung(k, record_n));
    if (k < record_n) {  // the landing itself was certified above
      if (about_finger1 ? Collides(pose, stay_W, p_W, false) : Collides(pose, p_W, stay_W, false)) {
        return Broken(s);
      }
      if (arm && !ArmTakes(Base(s), stay_W, p_W)) return Broken(s);  // theta2 through its range
    }
    if (arm && !ArmMoves(Base(s), stay_W, previous_W, stay_W, p_W)) return Broken(s);
    previous_W = p_W;
  }
  if (trace) {
    PlanStep step;
    step.kind = StepKind::kRegrasp;
    step.about = about_finger1 ? Body::kFinger1 : Body::kFinger2;
    step.from_edge = move.edge;
    step.to_edge = landing->point.edge;
    // A moving finger standing off about the staying one is already on its way
    // out: the swing goes on from there. Otherwise both fingers touch first.
    const int stay_index = about_finger1 ? 0 : 1;
    const double done = trace->holder == stay_index && trace->turn * landing->swing > 0 &&
                                std::abs(trace->turn) < std::abs(landing->swing)
                            ? trace->turn
                            : 0.0;
    if (done == 0.0) StandBack(trace, pose, *f);
    trace->holder = -1;
    trace->turn = 0.0;
    AddStep(trace, step);
    const int rest_n = std::max(1, static_cast<int>(std::ceil(std::abs(landing->swing - done) / per)));
    for (int k = 1; k < rest_n; ++k) {
      const double a = start + done + (landing->swing - done) * k / rest_n;
      const Vec2 p_W = ToWorld(pose, Vec2(stay.p_B + problem.gripper.delta * Vec2(std::cos(a), std::sin(a))));
      if (about_finger1) {
        Record(trace, pose, *f, stay_W, p_W, Phase::kOnlyFinger1, hold);
      } else {
        Record(trace, pose, *f, p_W, stay_W, Phase::kOnlyFinger2, hold);
      }
    }
    RecordAt(trace, out, *g, Phase::kBoth, landed);
    ++trace->regrasps;
  }
  return out;
}

State Model::Impl::Lift(const State& s, Trace* trace) const {
  if (s.grasp >= kMaxModes || s.pivot >= n) return Broken(s);
  const std::optional<Fingers> f = FingersOf(s);
  if (!f) return Broken(s);
  State out = s;
  out.pivot = s.pivot + n;
  const double margin = GraspedMargin(out, *f);  // the lift criterion at the top
  if (margin < -kMarginTol) return Broken(s);
  const Vec3 base = Pose(s);
  // Straight up; with the arm, finger 1 along its circle about the axis.
  const std::optional<LiftArc> arc = arm ? ArmLiftArc(s) : std::nullopt;
  if (arm && !arc) return Broken(s);
  const double rise = LiftRiseOf(s);
  const double travel = arc ? arc->r * std::abs(arc->a1 - arc->a0) : rise;
  const int steps = std::max(1, static_cast<int>(std::ceil(travel / options.max_travel)));
  auto lifted = [&](int k) {
    if (!arc) return Vec3(base + Vec3(0, rise * k / steps, 0));
    const Vec2 d = arc->At(static_cast<double>(k) / steps) - arc->At(0.0);
    return Vec3(base + Vec3(d.x(), d.y(), 0));
  };
  if (trace) {
    StandBack(trace, base, *f);
    PlanStep step;
    step.kind = StepKind::kLift;
    AddStep(trace, step);
  }
  Vec2 f1_before = ToWorld(base, f->f1.p_B), f2_before = ToWorld(base, f->f2.p_B);
  for (int k = 1; k <= steps; ++k) {
    const Vec3 pose = lifted(k);
    const Vec2 f1_W = ToWorld(pose, f->f1.p_B), f2_W = ToWorld(pose, f->f2.p_B);
    if (Collides(pose, f1_W, f2_W)) return Broken(s);
    if (arm && !ArmTakes(Base(s), f1_W, f2_W)) return Broken(s);  // theta1 through its range
    if (arm && !ArmMoves(Base(s), f1_before, f2_before, f1_W, f2_W)) return Broken(s);
    f1_before = f1_W;
    f2_before = f2_W;
    Record(trace, k == steps ? Pose(out) : pose, *f, f1_W, f2_W, Phase::kLifted, margin);
  }
  return out;
}

}  // namespace tippick::hybrid
