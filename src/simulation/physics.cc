#include "tippick/simulation/physics.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>

#include "tippick/errors.h"
#include "tippick/geometry/polygon.h"

namespace tippick {
namespace {

// A rigid planar transform: p -> R(theta) p + t.
struct Pose2 {
  Vec2 t = Vec2::Zero();
  double theta = 0;
  Vec2 Apply(const Vec2& p) const { return Rotate(theta, p) + t; }
  Pose2 Inverse() const { return {-Rotate(-theta, t), -theta}; }
};

Pose2 PoseOf(const Vec3& p) { return {p.head<2>(), p.z()}; }

// Largest distance between where two poses put the object's hull vertices.
double HullDistance(const std::vector<Vec2>& hull, const Pose2& a, const Pose2& b) {
  double worst = 0;
  for (const Vec2& v : hull) worst = std::max(worst, (a.Apply(v) - b.Apply(v)).norm());
  return worst;
}

// Signed distance of a world point from the object's boundary at `pose`: < 0 inside.
double SignedDistance(const Polygon& polygon, const Vec3& pose, const Vec2& p_W) {
  const Vec2 p_B = Rotate(-pose.z(), Vec2(p_W - pose.head<2>()));
  const double d = polygon.BoundaryDistance(p_B);
  return polygon.ContainsStrictly(p_B) ? -d : d;
}

// The smallest turn of finger 2 about finger 1 (landed `offset` away) that puts its
// contact point on the boundary, searched in 0.1 mrad steps either way up to 0.05 rad (3 deg)
// and then bisected; nothing when there is none. A larger turn would be another grasp,
// not the planned one placed a little off.
std::optional<double> TouchingTurn(const Plan& plan, const Polygon& polygon, const Vec2& offset) {
  const Waypoint& w = plan.waypoints.front();
  const Vec2 f1 = w.fingers[0] + offset;
  const Vec2 arm = w.fingers[1] - w.fingers[0];
  const auto inside = [&](double turn) { return SignedDistance(polygon, w.object_pose, f1 + Rotate(turn, arm)) < 0; };
  if (std::abs(SignedDistance(polygon, w.object_pose, f1 + arm)) < 1e-12) return 0.0;
  const double step = 1e-4;
  for (int k = 1; k * step <= 0.05; ++k) {
    for (const double sign : {1.0, -1.0}) {
      double a = sign * (k - 1) * step, b = sign * k * step;
      if (inside(a) == inside(b)) continue;
      for (int it = 0; it < 60; ++it) {
        const double mid = (a + b) / 2;
        (inside(mid) == inside(a) ? a : b) = mid;
      }
      return (a + b) / 2;
    }
  }
  return std::nullopt;
}

}  // namespace

GuardedPlacement GuardedApproach(const Plan& plan, const Vec2& offset) {
  // A place starts with the object already held: there is no approach to guard.
  if (offset.isZero(0.0) || plan.waypoints.empty() || plan.task != Task::kPick) return {offset, 0.0};
  const Waypoint& w = plan.waypoints.front();
  if (!FindContact(w, Body::kFinger1) || !FindContact(w, Body::kFinger2)) return {offset, 0.0};
  const Polygon polygon(plan.polygon);
  if (const std::optional<double> turn = TouchingTurn(plan, polygon, offset)) return {offset, *turn};
  // Finger 2 clear of the object with no touch near: the fingers miss, as placed.
  if (SignedDistance(polygon, w.object_pose, w.fingers[1] + offset) >= 0) return {offset, 0.0};
  // No placement there touches without cutting into the object (a straddle on a
  // taper, towards its wide end): the approach stops where the fingers still fit.
  double fits = 0.0, cuts = 1.0;
  for (int it = 0; it < 30; ++it) {
    const double mid = (fits + cuts) / 2;
    (TouchingTurn(plan, polygon, mid * offset) ? fits : cuts) = mid;
  }
  return {fits * offset, TouchingTurn(plan, polygon, fits * offset).value_or(0.0)};
}

namespace {

// Adds a finger's turn about the other finger from waypoint `from` on to `turns` (one
// per waypoint): it holds while the finger (`name`) stays on that contact, fades out over
// the stretch after where it touches nothing (its next swing), and is gone from its next
// landing on, the plan's own landing; kept to the end if it never lands again.
void AddTurn(const Plan& plan, Body name, std::size_t from, double turn, std::vector<double>& turns) {
  const std::size_t n = turns.size();
  std::size_t k = from;
  while (k < n && FindContact(plan.waypoints[k], name)) turns[k++] += turn;
  std::size_t land = k;
  while (land < n && !FindContact(plan.waypoints[land], name)) ++land;
  for (std::size_t j = k; j < land; ++j)
    turns[j] += land == n ? turn : turn * double(land - j) / double(land - k + 1);
}

// Away from the object for a point p_B (body frame) outside it: the unit direction from
// the nearest boundary point to p_B, or, within `on_boundary` of the boundary, the
// outward normal of the face it is on. Nothing for a point `within` or farther off,
// nor for NaN.
std::optional<Vec2> AwayFrom(const Polygon& polygon, const Vec2& p_B, double on_boundary,
                             double within = INFINITY) {
  const Vec2 d = p_B - polygon.ClosestBoundaryPoint(p_B);
  const double gap = d.norm();
  if (!(gap < within)) return std::nullopt;  // also NaN
  if (gap > on_boundary) return Vec2(d / gap);
  const int edge = polygon.ClosestEdge(p_B);
  if (edge < 0) return std::nullopt;
  return Vec2(-polygon.InwardNormal(edge));
}

// For a point finger outside the object but within 1 mm of it (a tip's idle finger
// standing off), the unit direction from the nearest boundary point to it; for one on
// the boundary (a place's finger where the last regrasp leaves it, touching without
// force), the outward normal of the face it is on; nothing otherwise.
std::optional<Vec2> JustOff(const Polygon& polygon, const Waypoint& w, const Vec2& p_W) {
  const Vec2 p_B = Rotate(-w.object_pose.z(), Vec2(p_W - w.object_pose.head<2>()));
  if (polygon.ContainsStrictly(p_B, 1e-7)) return std::nullopt;
  const std::optional<Vec2> away = AwayFrom(polygon, p_B, 1e-7, 1e-3);
  if (!away) return std::nullopt;
  return Rotate(w.object_pose.z(), *away);
}

// A regrasp turns the gripper about the staying finger's axis, its centre: the moving
// finger's centre swings about it. Between the last waypoint where the moving finger is
// placed (`anchored`: a contact, or standing off) and the next, its centre goes round
// the staying one by the plan's swing angle (unwrapped along the waypoints), the
// distance and the angle's small mismatch at the landing blended in by the fraction of
// the swing done. (The plan's point fingers swing about the staying point, and a
// radius displacement blended between two faces shrinks mid-swing: on a swing that
// leaves a face nearly along it, the finger's surface then ran through the face.)
void SwingAboutCentres(const Plan& plan, const std::vector<std::array<bool, 2>>& anchored,
                       std::vector<std::array<Vec2, 2>>& centres) {
  const std::size_t n = plan.waypoints.size();
  for (std::size_t a = 0; a + 1 < n; ++a) {
    const auto index = static_cast<std::size_t>(plan.waypoints[a + 1].step);
    const PlanStep* step = index < plan.steps.size() ? &plan.steps[index] : nullptr;
    if (!step || step->kind != StepKind::kRegrasp || (step->about != Body::kFinger1 && step->about != Body::kFinger2)) continue;
    const std::size_t stay = step->about == Body::kFinger1 ? 0 : 1, move = 1 - stay;
    if (!anchored[a][move] || anchored[a + 1][move]) continue;  // a: the swing's last placed waypoint
    std::size_t b = a + 1;
    while (b < n && !anchored[b][move]) ++b;
    if (b == n) break;
    // The stay finger holds still through the swing; the plan's swing angle per waypoint.
    bool still = true;
    std::vector<double> swung(b - a + 1, 0.0);
    for (std::size_t k = a + 1; k <= b && still; ++k) {
      const Waypoint& w0 = plan.waypoints[k - 1];
      const Waypoint& w1 = plan.waypoints[k];
      still = (centres[k][stay] - centres[a][stay]).norm() < 1e-9;
      const Vec2 r0 = w0.fingers[move] - w0.fingers[stay], r1 = w1.fingers[move] - w1.fingers[stay];
      swung[k - a] = swung[k - a - 1] + std::atan2(Cross(r0, r1), r0.dot(r1));
    }
    const double total = swung.back();
    if (!still || !(std::abs(total) > 1e-9)) {
      a = b - 1;
      continue;
    }
    const Vec2 c = centres[a][stay];
    const Vec2 from = centres[a][move] - c, to = centres[b][move] - c;
    const double mismatch = std::remainder(std::atan2(Cross(from, to), from.dot(to)) - total, 2 * kPi);
    for (std::size_t k = a + 1; k < b; ++k) {
      const double u = swung[k - a] / total;
      const double radius = (1 - u) * from.norm() + u * to.norm();
      centres[k][move] = c + radius * Rotate(swung[k - a] + u * mismatch, Vec2(from.normalized()));
    }
    a = b - 1;
  }
}

// Finger centres along the plan: each finger's surface on its contact point, or the
// plan's gap off the object for a finger standing just off it; the radius
// displacement blended over the stretches where the finger is away from the object.
// Both fingers are moved by `offset`, and finger 2 is turned by `turn` about finger 1
// (GuardedApproach).
std::vector<std::array<Vec2, 2>> FingerCentres(const Plan& plan, const Vec2& offset,
                                               double clearance, double turn) {
  const std::size_t n = plan.waypoints.size();
  const Polygon polygon(plan.polygon);
  std::vector<std::array<Vec2, 2>> centres(n);
  std::vector<std::array<bool, 2>> anchored(n, {false, false});  // placed by a contact or a standoff
  for (int i = 0; i < 2; ++i) {
    const Body name = FingerBody(i);
    // Finger 2's guarded turn, from its first contact on (GuardedApproach gives a
    // turn only when waypoint 0 lists it).
    std::vector<double> rotation(n, 0.0);
    if (i == 1 && turn != 0.0) AddTurn(plan, name, 0, turn, rotation);
    std::vector<std::optional<Vec2>> shift(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Waypoint& w = plan.waypoints[k];
      const auto step = static_cast<std::size_t>(w.step);
      // A regrasp's swing passes faces and corners on its way: it runs whole from the
      // contact it leaves to the one it lands on (SwingAboutCentres; a displacement off
      // a corner it passes near its landing would swing the finger's surface through it).
      const bool swing = step < plan.steps.size() && plan.steps[step].kind == StepKind::kRegrasp;
      if (const PlanContact* c = FindContact(w, name)) {
        shift[k] = -(plan.finger_radius + clearance) * Rotate(rotation[k], c->normal.normalized());
      } else if (const std::optional<Vec2> away =
                     swing ? std::nullopt : JustOff(polygon, w, w.fingers[static_cast<std::size_t>(i)])) {
        // A finger standing just off the object (a tip's idle finger): its surface
        // keeps that gap, as the plan's point finger does.
        shift[k] = (plan.finger_radius + clearance) * *away;
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      Vec2 s = Vec2::Zero();
      if (shift[k]) {
        s = *shift[k];
      } else {
        std::optional<std::size_t> before, after;
        for (std::size_t j = k; j-- > 0;)
          if (shift[j]) { before = j; break; }
        for (std::size_t j = k + 1; j < n; ++j)
          if (shift[j]) { after = j; break; }
        if (before && after) {
          const double u = double(k - *before) / double(*after - *before);
          s = (1 - u) * *shift[*before] + u * *shift[*after];
        } else if (before) {
          s = *shift[*before];
        } else if (after) {
          s = *shift[*after];
        }
      }
      const std::array<Vec2, 2>& f = plan.waypoints[k].fingers;
      const Vec2 point = i == 0 ? f[0] : Vec2(f[0] + Rotate(rotation[k], Vec2(f[1] - f[0])));
      centres[k][static_cast<std::size_t>(i)] = point + s + offset;
      anchored[k][static_cast<std::size_t>(i)] = shift[k].has_value();
    }
  }
  SwingAboutCentres(plan, anchored, centres);
  return centres;
}

// Polygon vertices that waypoint w has on the ground.
std::vector<int> GroundVertices(const Plan& plan, const Waypoint& w) {
  std::vector<int> out;
  const Pose2 inv = PoseOf(w.object_pose).Inverse();
  for (const PlanContact& c : w.contacts) {
    if (c.with != Body::kGround) continue;
    const Vec2 p_B = inv.Apply(c.point);
    int best = -1;
    double best_d = 1e-4;
    for (std::size_t v = 0; v < plan.polygon.size(); ++v) {
      const double d = (plan.polygon[v] - p_B).norm();
      if (d < best_d) { best_d = d; best = static_cast<int>(v); }
    }
    if (best >= 0) out.push_back(best);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The plan as a function of plan time: segment lookup and linear interpolation.
class PlanTrack {
 public:
  PlanTrack(const Plan& plan, std::vector<std::array<Vec2, 2>> centres)
      : plan_(plan), centres_(std::move(centres)), turn_(plan.waypoints.size(), {0.0, 0.0}) {
    for (const Waypoint& w : plan.waypoints) ground_.push_back(GroundVertices(plan, w));
  }
  double start() const { return plan_.waypoints.front().t; }
  double end() const { return plan_.waypoints.back().t; }

  // Moves the segment cursor to plan time tau (monotone in tau).
  void Seek(double tau) {
    const std::size_t last = plan_.waypoints.size() - 1;
    while (k_ + 1 < last && plan_.waypoints[k_ + 1].t <= tau) ++k_;
    if (last == 0) { u_ = 0; return; }
    const double t0 = plan_.waypoints[k_].t, t1 = plan_.waypoints[k_ + 1].t;
    u_ = t1 > t0 ? std::clamp((tau - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
  }
  std::size_t next() const { return std::min(k_ + 1, plan_.waypoints.size() - 1); }
  // Finger i's centre: finger 1 turned by its guard turn about finger 2, then finger 2
  // by its own about where finger 1 is.
  Vec2 Centre(int i) const {
    std::array<Vec2, 2> c;
    for (std::size_t f = 0; f < 2; ++f) c[f] = (1 - u_) * centres_[k_][f] + u_ * centres_[next()][f];
    for (std::size_t f = 0; f < 2; ++f) {
      const double turn = (1 - u_) * turn_[k_][f] + u_ * turn_[next()][f];
      if (turn != 0.0) c[f] = c[1 - f] + Rotate(turn, Vec2(c[f] - c[1 - f]));
    }
    return c[static_cast<std::size_t>(i)];
  }
  // Waypoint index the cursor's segment starts at, and how far along it is.
  std::size_t index() const { return k_; }
  double along() const { return u_; }
  // A guarded landing at waypoint `land` turned finger i on by `turn` about the other.
  void TurnFingerFrom(int i, std::size_t land, double turn) {
    std::vector<double> turns(turn_.size(), 0.0);
    AddTurn(plan_, FingerBody(i), land, turn, turns);
    for (std::size_t k = 0; k < turns.size(); ++k) turn_[k][static_cast<std::size_t>(i)] += turns[k];
  }
  Vec2 CentreAt(std::size_t k, int i) const { return centres_[k][static_cast<std::size_t>(i)]; }
  Pose2 ObjectPose() const {
    const Vec3 p = (1 - u_) * plan_.waypoints[k_].object_pose + u_ * plan_.waypoints[next()].object_pose;
    return PoseOf(p);
  }
  int step() const { return plan_.waypoints[next()].step; }
  // Vertices on the ground at both ends of the current segment.
  std::vector<int> Ground() const {
    std::vector<int> both;
    std::set_intersection(ground_[k_].begin(), ground_[k_].end(), ground_[next()].begin(),
                          ground_[next()].end(), std::back_inserter(both));
    return both;
  }
  bool Held() const { return ground_[k_].empty() && ground_[next()].empty(); }

 private:
  const Plan& plan_;
  std::vector<std::array<Vec2, 2>> centres_;
  std::vector<std::array<double, 2>> turn_;  // each finger's extra turn about the other per waypoint (guarded landings), rad
  std::vector<std::vector<int>> ground_;
  std::size_t k_ = 0;
  double u_ = 0;
};

std::string Mm(double metres) {
  std::ostringstream s;
  s.precision(3);
  s << metres * 1000 << " mm";
  return s.str();
}

}  // namespace

const char* FailureReasonName(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone: return "none";
    case FailureReason::kSlidAtPivot: return "slid_at_pivot";
    case FailureReason::kDroppedInRegrasp: return "dropped_in_regrasp";
    case FailureReason::kSlippedOutOfGrasp: return "slipped_out_of_grasp";
    case FailureReason::kKnockedOver: return "knocked_over";
    case FailureReason::kFingersMissed: return "fingers_missed";
  }
  return "unknown";
}

namespace {

// The fingers' path of a replay: the guarded placement, then the centres.
std::vector<std::array<Vec2, 2>> ReplayCentres(const Plan& plan, const PhysicalPerturbation& perturbation,
                                               double finger_clearance) {
  if (plan.waypoints.empty()) return {};
  const GuardedPlacement placed = GuardedApproach(plan, perturbation.finger_offset);
  return FingerCentres(plan, placed.offset, finger_clearance, placed.turn);
}

// SceneOfPlan with the replay's finger centres already known.
SceneSpec SceneWithCentres(const Plan& plan, const PhysicalPerturbation& perturbation,
                           const std::vector<std::array<Vec2, 2>>& centres) {
  if (plan.status != PlanStatus::kSolved || plan.waypoints.empty())
    ThrowInvalidData("simulation: the plan is not solved or has no waypoints");
  if (!(perturbation.mass_scale > 0) || !(perturbation.mu_ground_scale >= 0) || !(perturbation.force_sensing_scale > 0) ||
      !(perturbation.mu_finger_scale >= 0))
    ThrowInvalidData("simulation: mass and force-sensing scales must be positive, friction scales non-negative");
  SceneSpec spec;
  spec.object.polygon = plan.polygon;
  spec.object.com = plan.com + perturbation.com_offset;
  spec.object.mass = plan.mass * perturbation.mass_scale;
  spec.object.pose = plan.waypoints.front().object_pose;
  spec.mu_ground = plan.mu_ground * perturbation.mu_ground_scale;
  spec.mu_finger = plan.mu_finger * perturbation.mu_finger_scale;
  spec.finger_radius = plan.finger_radius;
  spec.fingers = {centres.front()[0], centres.front()[1]};
  spec.gravity = Vec2(0, -plan.gravity);
  return spec;
}

}  // namespace

SceneSpec SceneOfPlan(const Plan& plan, const PhysicalPerturbation& perturbation, double finger_clearance) {
  return SceneWithCentres(plan, perturbation, ReplayCentres(plan, perturbation, finger_clearance));
}

SimulationResult SimulatePlan(const Plan& plan, const SimulationSettings& settings,
                              const PhysicalPerturbation& perturbation,
                              std::vector<SimulationSample>* trace) {
  std::vector<std::array<Vec2, 2>> centres = ReplayCentres(plan, perturbation, settings.finger_clearance);
  const SceneSpec spec = SceneWithCentres(plan, perturbation, centres);
  if (!(settings.time_scale > 0) || !(settings.settle_time >= 0) || !(settings.hold_time >= 0))
    ThrowInvalidData("simulation: time scale must be positive, settle and hold times >= 0");
  PhysicsScene scene(spec, settings);
  PlanTrack track(plan, std::move(centres));
  const std::vector<Vec2> hull = ConvexHull(plan.polygon);
  const bool place = plan.task == Task::kPlace;

  const double plan_start = settings.settle_time;
  // Both move on by the time the plan waits at guarded landings (below).
  double plan_end = plan_start + (track.end() - track.start()) * settings.time_scale;
  const double retreat = place ? 0.5 : 0.0;  // a place lets go: fingers back off 10 mm
  double total = plan_end + retreat + settings.hold_time;
  double waited = 0.0;  // s of simulation time the plan has waited

  // Guarded landings (the paper's guard C0). Where a regrasp swing lands finger 2 and it
  // is not pressing on the object, and where the lift begins with a listed finger that
  // touches nothing (the object a little off the plan, so the lift would start on one
  // finger and swing the object into the other), the plan waits while that finger turns
  // on about the other one, towards the object, at landing_turn_rate: a landing until
  // the finger presses with landing_force, the lift's start until it touches at all,
  // either at most by landing_max_turn.
  struct Landing {
    std::size_t waypoint;  // guarded once the plan reaches it
    int finger;            // 0 or 1
    double dir;            // +1: the finger turns counter-clockwise about the other
    bool lift;             // the lift's start: guarded only if the finger touches nothing
  };
  std::vector<Landing> landings;
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    const Waypoint& w = plan.waypoints[k];
    const Waypoint& before = plan.waypoints[k - 1];
    const auto s_k = static_cast<std::size_t>(w.step);
    if (s_k >= plan.steps.size()) continue;
    if (plan.steps[s_k].kind == StepKind::kRegrasp && FindContact(w, Body::kFinger2) && !FindContact(before, Body::kFinger2)) {
      const double swing = Cross(before.fingers[1] - before.fingers[0], w.fingers[1] - w.fingers[0]);
      landings.push_back(Landing{k, 1, swing >= 0 ? 1.0 : -1.0, false});
    }
    // The lift's first waypoint off the ground: guarded at the last one on it, each
    // listed finger turning the way whose velocity has a positive dot with its contact
    // normal (into the object).
    if (plan.steps[s_k].kind == StepKind::kLift && !FindContact(w, Body::kGround) && FindContact(before, Body::kGround)) {
      for (int f = 0; f < 2; ++f) {
        const PlanContact* c = FindContact(w, FingerBody(f));
        if (!c) continue;
        const Vec2 arm = w.fingers[static_cast<std::size_t>(f)] - w.fingers[static_cast<std::size_t>(1 - f)];
        landings.push_back(Landing{k - 1, f, Cross(arm, c->normal) >= 0 ? 1.0 : -1.0, true});
      }
    }
  }
  std::size_t landing = 0;  // the next landing to guard
  double guard_turn = 0.0;  // the guarded finger's turn at it so far
  const std::size_t last = plan.waypoints.size() - 1;
  std::array<Vec2, 2> away{Vec2::Zero(), Vec2::Zero()};
  if (place) {
    // Back off away from the object: along the outward normal of the face each finger
    // ends on, or straight away from the nearest point of the object for a finger that
    // ends standing off it. (Not a finger's last contact: it may be on another face,
    // before a swing.)
    const Waypoint& end = plan.waypoints[last];
    const Polygon polygon(plan.polygon);
    for (std::size_t f = 0; f < 2; ++f) {
      const Vec2 p_B = Rotate(-end.object_pose.z(), Vec2(end.fingers[f] - end.object_pose.head<2>()));
      if (const std::optional<Vec2> out_B = AwayFrom(polygon, p_B, 1e-5))
        away[f] = 0.010 * Rotate(end.object_pose.z(), *out_B);
    }
  }

  SimulationResult result;
  bool touched = false;
  bool failed = false;
  bool held = false;       // in a stretch the plan holds in the fingers alone
  std::array<Vec2, 2> grasp_ref{Vec2::Zero(), Vec2::Zero()};  // finger centres in the object frame when that stretch began
  const int check_every = std::max(1, static_cast<int>(std::lround(0.002 / settings.timestep)));
  long long n = 0;
  auto fail = [&](FailureReason reason, const std::string& message, int step) {
    result.reason = reason;
    result.message = message;
    result.failure_time = scene.time();
    result.failure_step = step;
    failed = true;
  };

  // Finger targets at simulation time t (moves the track's cursor to t).
  auto targets_at = [&](double t) {
    track.Seek(track.start() + std::clamp(t - plan_start - waited, 0.0, plan_end - plan_start - waited) /
                                   settings.time_scale);
    const double r = place ? std::clamp((t - plan_end) / std::max(retreat, 1e-9), 0.0, 1.0) : 0.0;
    return std::array<Vec2, 2>{track.Centre(0) + r * away[0], track.Centre(1) + r * away[1]};
  };

  while (!failed && scene.time() < total - 0.5 * settings.timestep) {
    const double t = scene.time();
    const std::array<Vec2, 2> now = targets_at(t);
    const std::array<Vec2, 2> next = targets_at(t + settings.timestep);  // leaves the track at t + dt
    for (int i = 0; i < 2; ++i) {
      const auto f = static_cast<std::size_t>(i);
      scene.SetFingerTarget(i, now[f], (next[f] - now[f]) / settings.timestep);
    }
    scene.Step();
    ++n;
    if (n % check_every != 0) continue;

    const int step = track.step();
    const PlanStep* current =
        plan.steps.empty() ? nullptr
                           : &plan.steps[static_cast<std::size_t>(std::clamp(step, 0, int(plan.steps.size()) - 1))];
    const std::string kind_name = current ? ToString(current->kind) : "";
    const Vec3 pose3 = scene.ObjectPose();
    if (!pose3.allFinite()) {
      fail(FailureReason::kKnockedOver, "the simulation diverged", step);
      break;
    }
    const Pose2 actual = PoseOf(pose3);
    const Pose2 planned = track.ObjectPose();
    const ContactReport contacts = scene.Contacts();
    if (trace) {
      SimulationSample sample;
      sample.t = scene.time();
      sample.step = step;
      sample.pose = pose3;
      sample.planned_pose = Vec3(planned.t.x(), planned.t.y(), planned.theta);
      sample.fingers = {scene.FingerPosition(0), scene.FingerPosition(1)};
      sample.contacts = contacts;
      trace->push_back(sample);
    }
    touched = touched || contacts.finger_contacts[0] > 0 || contacts.finger_contacts[1] > 0;

    // (The cursor stands still while the plan waits, so a landing once reached stays
    // reached until it is done.)
    if (landing < landings.size() && !place) {
      const Landing& guard = landings[landing];
      const auto f = static_cast<std::size_t>(guard.finger);
      const std::size_t k = guard.waypoint;
      const bool reached = track.index() >= k || (track.index() + 1 == k && track.along() >= 1.0);
      // A regrasp's landing waits for the finger to press. The lift's start waits only for
      // it to touch (the lift's own give loads it: pressing harder there turns the object),
      // and only while the object is on the ground (on one finger alone, waiting lets it
      // fall off that finger).
      const bool touching = contacts.finger_contacts[f] > 0;
      const bool pressing = touching && perturbation.force_sensing_scale * contacts.finger_force[f].norm() >= settings.landing_force;
      const bool done = guard.lift ? touching || contacts.ground_contacts == 0 : pressing;
      if (reached && (done || std::abs(guard_turn) >= settings.landing_max_turn)) {
        guard_turn = 0.0;
        ++landing;
      } else if (reached) {
        const double dt = check_every * settings.timestep;
        const double turn = guard.dir * settings.landing_turn_rate * dt;
        track.TurnFingerFrom(guard.finger, k, turn);
        guard_turn += turn;
        waited += dt;
        plan_end += dt;
        total += dt;
      }
    }

    // A planned ground contact must stay where the plan keeps it.
    double pivot_slip = 0;
    for (int v : track.Ground()) {
      const Vec2 p = plan.polygon[static_cast<std::size_t>(v)];
      pivot_slip = std::max(pivot_slip, std::abs(actual.Apply(p).x() - planned.Apply(p).x()));
    }
    result.max_pivot_slip = std::max(result.max_pivot_slip, pivot_slip);

    // Drift of the object in the gripper frame while the fingers alone hold it.
    // (Not while settling: a place that starts held first loads the compliant fingers.)
    const bool now_held = t >= plan_start &&
                          (place ? (track.Held() && t < plan_end) : (track.Held() || t >= plan_end));
    if (now_held) {
      // Slip is relative sliding at the contacts: each finger centre's travel in the
      // object's frame since the stretch began. (A turn of the object with both fingers
      // sticking, as the gripper's own compliance lets it sag, moves neither.)
      const Pose2 to_body = actual.Inverse();
      const std::array<Vec2, 2> in_body{to_body.Apply(scene.FingerPosition(0)),
                                        to_body.Apply(scene.FingerPosition(1))};
      if (!held) grasp_ref = in_body;
      held = true;
      const double slip = std::max((in_body[0] - grasp_ref[0]).norm(), (in_body[1] - grasp_ref[1]).norm());
      result.max_grasp_slip = std::max(result.max_grasp_slip, slip);
      if (slip > settings.grasp_slip_limit) {
        fail(FailureReason::kSlippedOutOfGrasp,
             "a finger slipped " + Mm(slip) + " along the object", step);
        break;
      }
    } else {
      held = false;
    }

    const double error = HullDistance(hull, actual, planned);
    result.max_tracking_error = std::max(result.max_tracking_error, error);
    if (pivot_slip > settings.pivot_slip_limit && t < plan_end) {
      fail(FailureReason::kSlidAtPivot,
           "a ground contact slid " + Mm(pivot_slip) + " during " + kind_name, step);
      break;
    }
    // The pose is tracked while the ground has a part in holding the object. While the
    // fingers alone hold it, the slip at the contacts is what is judged: a cantilevered
    // grasp sags on the compliant mount, its far end 10 mm and more off the plan,
    // without a finger moving on the object (and a place starts held).
    const bool tracked = t <= plan_end && !track.Held();
    if (error > settings.track_limit && tracked) {
      std::string what = "the object is " + Mm(error) + " off its planned pose during " + kind_name;
      if (!touched)
        fail(FailureReason::kFingersMissed, what + " and no finger has touched it", step);
      else if (current && current->kind == StepKind::kRegrasp)
        fail(FailureReason::kDroppedInRegrasp, what, step);
      else if (current && current->kind == StepKind::kLift)
        fail(FailureReason::kSlippedOutOfGrasp, what, step);
      else
        fail(FailureReason::kKnockedOver, what, step);
      break;
    }
  }

  result.sim_time = scene.time();
  result.sim_steps = n;
  result.final_pose = scene.ObjectPose();
  const Pose2 final_pose = PoseOf(result.final_pose);
  double lowest = 1e300;
  for (const Vec2& v : hull) lowest = std::min(lowest, final_pose.Apply(v).y());
  result.final_height = lowest;
  result.state_hash = scene.StateHash();
  if (!failed) {
    const int step = plan.waypoints.back().step;
    if (!place) {
      if (lowest < settings.min_final_height)
        fail(FailureReason::kSlippedOutOfGrasp,
             "the object ends " + Mm(lowest) + " above the ground (needs " +
                 Mm(settings.min_final_height) + ")", step);
    } else {
      const Vec3 v = scene.ObjectVelocity();
      const double error = HullDistance(hull, final_pose, PoseOf(plan.waypoints.back().object_pose));
      int on_ground = 0;
      for (const Vec2& p : hull) on_ground += final_pose.Apply(p).y() < 0.001;
      const ContactReport contacts = scene.Contacts();
      if (on_ground < 2 || error > settings.track_limit || v.head<2>().norm() > 0.002 ||
          std::abs(v.z()) > 0.02 || contacts.finger_contacts[0] + contacts.finger_contacts[1] > 0)
        fail(FailureReason::kKnockedOver,
             "after release the object is not resting on its planned edge (" + Mm(error) +
                 " off, " + std::to_string(on_ground) + " hull vertices on the ground)", step);
    }
  }
  result.success = !failed;
  if (result.success) result.failure_time = -1;
  return result;
}

}  // namespace tippick
