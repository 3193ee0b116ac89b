// The hybrid quasistatic model of the OMPL search (see hybrid_model.h and
// docs/planner.md). Equilibrium criteria are the analytic planner's, so both planners
// certify the same way:
//   resting (no grasp): the ground alone;
//   tipping, and at a regrasp's landing: ground + ONE finger with friction (the arm
//            may press the object onto the ground; the fingers never squeeze it);
//   during a regrasp: ground + the finger that stays, with friction;
//   lifted:  the finger under the object with friction, its normal within a fraction
//            of its friction cone from the vertical, the other finger frictionless;
//            with GripperSpec::max_grip_force, the gentlest distribution with both
//            fingers' friction within it.
// With an arm (the paper's direct-drive arm, kinematics/dd_arm.h) every grasped state
// must also be one the arm can hold: finger 1 on the circle of radius link_a about
// the motor axis, both joints in range; and the operations become the arm's own
// motions: tips only about the axis, regrasps only about finger 1 (motor 2 alone),
// the lift along finger 1's circle (motor 1 alone).

#include "tippick/planning/hybrid_model.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "tippick/errors.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/equilibrium.h"
#include "planning/grasp_geometry.h"
#include "planning/quasistatic.h"
#include "planning/standoff.h"
#include "planning/start_edges.h"
#include "planning/timing.h"

namespace tippick::hybrid {
namespace {

using namespace quasistatic;  // NOLINT: the shared tolerances and angle helpers
constexpr double kSame = 1e-9;         // m: two boundary points this close are one

State Broken(const State& s) {
  State out = s;
  out.grasp = kBroken;
  return out;
}

// Which contacts a recorded waypoint lists.
enum class Phase { kResting, kBoth, kOnlyFinger1, kOnlyFinger2, kLifted };

}  // namespace

const char* ToString(Action action) {
  switch (action) {
    case Action::kApproach: return "approach";
    case Action::kTip: return "tip";
    case Action::kRegraspAbout1: return "regrasp about finger 1";
    case Action::kRegraspAbout2: return "regrasp about finger 2";
    case Action::kLift: return "lift";
  }
  return "?";
}

struct Model::Impl {
  /// A point on the boundary: body frame, edge, arc length from vertex 0.
  struct BoundaryPoint {
    Vec2 p_B = Vec2::Zero();
    int edge = 0;
    double s = 0.0;
    bool usable = false;  ///< at least ContactInset from both ends of its edge
  };

  /// Both fingers of a grasped state, body frame.
  struct Fingers {
    BoundaryPoint f1, f2;
  };

  Impl(const PlanningProblem& p, const ModelOptions& o)
      : problem(p), options(o), poly(p.object.polygon), com_B(p.object.com), n(poly.size()),
        world(p.scene), obstacles(world.obstacle_count() > 0), arm(p.arm) {
    cumulative.push_back(0.0);
    for (int i = 0; i < n; ++i) cumulative.push_back(cumulative.back() + poly.EdgeLength(i));
    perimeter = cumulative.back();
    alpha = std::atan(p.mu_finger);
  }

  PlanningProblem problem;
  ModelOptions options;
  Polygon poly;
  Vec2 com_B;
  int n;
  std::vector<double> cumulative;  // arc length at vertex i, i = 0..n
  double perimeter = 0.0;
  double alpha = 0.0;              // half-angle of the finger friction cone
  CollisionWorld world;
  bool obstacles;
  std::optional<DdArm> arm;

  // --- geometry of states ---------------------------------------------------------

  BoundaryPoint Point(int edge, double t) const {
    const double len = poly.EdgeLength(edge);
    const double inset = ContactInset(len);
    BoundaryPoint b;
    b.edge = edge;
    b.p_B = poly.vertex(edge) + t * (poly.vertex(edge + 1) - poly.vertex(edge));
    b.s = cumulative[static_cast<std::size_t>(edge)] + t * len;
    b.usable = t * len >= inset - 1e-12 && (1 - t) * len >= inset - 1e-12;
    return b;
  }

  BoundaryPoint AtArc(double u) const {
    u = std::fmod(u, perimeter);
    if (u < 0) u += perimeter;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const int edge = std::clamp(static_cast<int>(it - cumulative.begin()) - 1, 0, n - 1);
    const double len = poly.EdgeLength(edge);
    return Point(edge, std::clamp((u - cumulative[static_cast<std::size_t>(edge)]) / len, 0.0, 1.0));
  }

  // Boundary points at distance delta from c_B, in boundary order after arc length u.
  std::vector<BoundaryPoint> Circle(const Vec2& c_B, double u) const { return Hits(c_B, problem.gripper.delta, u); }

  // Boundary points at distance r from c_B, in boundary order after arc length u.
  std::vector<BoundaryPoint> Hits(const Vec2& c_B, double r, double u) const {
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

  std::optional<Fingers> FingersOf(const State& s) const {
    if (s.grasp < 0 || s.grasp >= kMaxModes) return std::nullopt;
    const BoundaryPoint f1 = AtArc(s.u);
    const std::vector<BoundaryPoint> modes = Circle(f1.p_B, f1.s);
    if (s.grasp >= static_cast<int>(modes.size())) return std::nullopt;
    return Fingers{f1, modes[static_cast<std::size_t>(s.grasp)]};
  }

  // The grasp: the midpoint of the finger contacts, world frame (where the hold turns
  // the object, HoldTurn and LiftRise).
  Vec2 GraspW(const Fingers& f, const Vec3& pose) const {
    return 0.5 * (ToWorld(pose, f.f1.p_B) + ToWorld(pose, f.f2.p_B));
  }

  Vec3 Pose(const State& s) const {
    const int v = s.pivot % n;
    const Vec2 p = Rotate(s.theta, poly.vertex(v));
    const Vec2 up = s.pivot >= n ? LiftOffset(s).value_or(Vec2(0.0, LiftRiseOf(s))) : Vec2(0.0, 0.0);
    Vec3 pose(s.x - p.x(), -p.y() + up.y(), s.theta);
    if (arm) pose.x() += up.x();  // the arm's lift moves sideways too
    return pose;
  }

  // --- the arm ------------------------------------------------------------------------

  // The arm's motor axis for state s: the given point, or (first_pole) the pivot,
  // which never moves while the arm holds the object (tips turn about the axis only).
  Vec2 Base(const State& s) const {
    return arm->base == ArmBasePlacement::kWorldPoint ? arm->p_WB : Vec2(s.x, 0.0);
  }

  // A joint angle on the branch [min, min + 2 pi) of its range. A joint cannot pass
  // min + 2 pi k (for a range of 2 pi or less that is outside it or its end; wider
  // ranges are used only up to min + 2 pi), so along a motion this branch is
  // continuous, and a jump in it means the motion would pass the joint's end.
  static double Branch(double angle, const JointLimits& j) {
    double c = std::fmod(angle - j.min, 2 * kPi);
    if (c < 0) c += 2 * kPi;
    return j.min + c;
  }

  // (theta1, theta2) holding finger 1 at f1_W and finger 2 at f2_W: theta1 = the angle
  // of finger 1 about the axis, theta2 = phi - phi_offset.
  Vec2 Joints(const Vec2& base, const Vec2& f1_W, const Vec2& f2_W) const {
    return Vec2(Branch(Angle(f1_W - base), arm->theta1), Branch(Angle(f2_W - f1_W) - arm->phi_offset, arm->theta2));
  }

  // The arm holds finger 1 at f1_W and finger 2 at f2_W: finger 1 on the circle of
  // radius link_a about the axis (within the reach tolerance), both joints in range.
  // True without an arm.
  bool ArmTakes(const Vec2& base, const Vec2& f1_W, const Vec2& f2_W) const {
    if (!arm) return true;
    if (std::abs((f1_W - base).norm() - arm->link_a) > arm->reach_tolerance) return false;
    const Vec2 q = Joints(base, f1_W, f2_W);
    return q.x() <= arm->theta1.max + 1e-12 && q.y() <= arm->theta2.max + 1e-12;
  }

  // The arm moves from one finger pose to the next, a small step apart, without
  // passing a joint's end. True without an arm.
  bool ArmMoves(const Vec2& base, const Vec2& f1_from, const Vec2& f2_from, const Vec2& f1_to,
                const Vec2& f2_to) const {
    if (!arm) return true;
    const Vec2 jump = Joints(base, f1_to, f2_to) - Joints(base, f1_from, f2_from);
    return std::abs(jump.x()) < kPi && std::abs(jump.y()) < kPi;
  }

  // How far the lift raises the object of state s (lifted or not): from its pose on
  // the ground until it clears it by lift_height, also turned in the hold (LiftRise).
  double LiftRiseOf(const State& s) const {
    State ground = s;
    ground.pivot = s.pivot % n;
    const std::optional<Fingers> f = FingersOf(s);
    const Vec3 pose = Pose(ground);
    if (!f) return options.lift_height;  // no grasp: the pivot's height, 0, is the lowest
    const Vec2 grasp = GraspW(*f, pose);
    return LiftRise(VerticesW(pose), grasp, ToWorld(pose, com_B), problem.object.mass * problem.gravity,
                    options.lift_height, problem.gripper.hold_stiffness);
  }

  // The arm's lift: motor 1 alone turns finger 1 about the axis (phi fixed), from
  // angle a0 to a1 on the circle of radius r, towards the circle's top, until the
  // object has risen LiftRiseOf(s). None when the circle does not rise that far or finger
  // 1 is straight above the axis (the motion would start sideways).
  struct LiftArc {
    Vec2 centre = Vec2::Zero();
    double r = 0.0, a0 = 0.0, a1 = 0.0;
    Vec2 At(double f) const {
      const double a = a0 + f * (a1 - a0);
      return centre + r * Vec2(std::cos(a), std::sin(a));
    }
  };
  std::optional<LiftArc> ArmLiftArc(const State& s) const {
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

  // The lifted pose's translation from the pose on the ground.
  std::optional<Vec2> LiftOffset(const State& s) const {
    if (!arm) return Vec2(0.0, LiftRiseOf(s));
    const std::optional<LiftArc> arc = ArmLiftArc(s);
    if (!arc) return std::nullopt;
    return arc->At(1.0) - arc->At(0.0);
  }

  std::vector<Vec2> VerticesW(const Vec3& pose) const { return WorldVertices(poly, pose); }

  // --- mechanics --------------------------------------------------------------------

  std::vector<Contact> GroundContacts(const std::vector<Vec2>& vertices_W) const {
    return quasistatic::GroundContacts(vertices_W, problem.mu_ground);
  }

  Contact FingerContact(const BoundaryPoint& f, const Vec3& pose, double mu) const {
    return Contact{ToWorld(pose, f.p_B), Rotate(pose.z(), poly.InwardNormal(f.edge)), mu};
  }

  double Margin(const std::vector<Contact>& contacts, const Vec3& pose) const {
    return CheckEquilibrium(contacts, problem.object.mass, ToWorld(pose, com_B), problem.gravity).margin;
  }

  double WithOneFinger(const std::vector<Contact>& ground, const BoundaryPoint& f, const Vec3& pose) const {
    const Contact finger = FingerContact(f, pose, problem.mu_finger);
    if (PushesWithGravity(ground, finger, pose)) return -INFINITY;
    std::vector<Contact> contacts = ground;
    contacts.push_back(finger);
    return Margin(contacts, pose);
  }

  // On one ground vertex, the finger's push turns the object about it the way gravity
  // does (the CoM more than kBalance off the vertex): the friction the finger can pull
  // with may balance it on paper, but falling, the object moves off the finger, which
  // cannot pull it back (docs/planner.md, "Holds the search must not use").
  bool PushesWithGravity(const std::vector<Contact>& ground, const Contact& finger, const Vec3& pose) const {
    constexpr double kBalance = 1e-4;  // m
    if (ground.size() != 1) return false;
    const Vec2& pivot = ground[0].p_W;
    const double lean = ToWorld(pose, com_B).x() - pivot.x();  // gravity turns the object by -sign(lean)
    const double push = Cross(finger.p_W - pivot, finger.n_W);
    return std::abs(lean) > kBalance && push * -lean > 0;
  }

  double TipMargin(const std::vector<Contact>& ground, const Fingers& f, const Vec3& pose) const {
    return std::max(WithOneFinger(ground, f.f1, pose), WithOneFinger(ground, f.f2, pose));
  }

  double Tilt(const BoundaryPoint& f, const Vec3& pose) const {
    return std::abs(Wrap(Angle(Rotate(pose.z(), poly.InwardNormal(f.edge))) - kPi / 2));
  }

  // The finger stays ContactInset from its face's ends also when it slides by `slide`
  // along the face.
  bool OnFaceAfter(const BoundaryPoint& b, double slide) const {
    const double len = poly.EdgeLength(b.edge);
    const double along = b.s - cumulative[static_cast<std::size_t>(b.edge)];
    const double keep = ContactInset(len) + slide - 1e-12;
    return along >= keep && len - along >= keep;
  }

  // `fraction` of the friction cone's half-angle bounds the under finger's tilt, as
  // held and as turned in the hold (HoldTurn); the turn, which rolls the object about
  // the grasp, must leave both fingers on their faces; and the fingers must hold the
  // object as held and as swung by kHoldOvershoot times the turn (SwungPose).
  double LiftMargin(const Fingers& f, const Vec3& pose, double fraction) const {
    double best = -INFINITY;
    const double max_tilt = fraction * alpha + 1e-12;
    const Vec2 grasp = GraspW(f, pose), com_W = ToWorld(pose, com_B);
    const double turn = HoldTurn(grasp, com_W, problem.object.mass * problem.gravity, problem.gripper.hold_stiffness);
    const double slide = std::abs(turn) * 0.5 * problem.gripper.delta;
    if (!OnFaceAfter(f.f1, slide) || !OnFaceAfter(f.f2, slide)) return -INFINITY;
    const Vec3 turned(pose.x(), pose.y(), pose.z() + turn);
    for (int under = 0; under < 2; ++under) {
      const BoundaryPoint& a = under == 0 ? f.f1 : f.f2;
      const BoundaryPoint& b = under == 0 ? f.f2 : f.f1;
      if (Tilt(a, pose) > max_tilt || Tilt(a, turned) > max_tilt) continue;
      // The force bound as planned (GripForceNeeded, robustness.h, prices the plan so).
      if (!GripWithin(FingerContact(a, pose, problem.mu_finger), FingerContact(b, pose, 0.0), problem.mu_finger,
                      problem.object.mass, com_W, problem.gravity, problem.gripper.max_grip_force)) {
        continue;
      }
      // The hold must hold as planned and as the hold's give turns it (a hold that the
      // fingers' pushes alone carry, CoM between them, tips off one finger when the
      // turn carries the CoM past it). The ground lets go of the object at once, so the
      // turn swings to up to kHoldOvershoot times its static value.
      double margin = INFINITY;
      for (const Vec3& at : {pose, SwungPose(pose, turn)}) {
        const Contact c_under = FingerContact(a, at, problem.mu_finger), c_other = FingerContact(b, at, 0.0);
        // The push must hold with its contact a little to either side (quasistatic.h).
        for (const Contact& aside : LiftPushesAside(c_other)) {
          if (Margin({c_under, aside}, at) < -kMarginTol) margin = -INFINITY;
        }
        margin = std::min(margin, Margin({c_under, c_other}, at));
      }
      best = std::max(best, margin);
    }
    return best;
  }

  bool AboveGround(const Vec2& finger_W) const { return finger_W.y() >= problem.gripper.finger_radius - 1e-12; }

  // Object, fingers and gripper body against the obstacles, and the gripper's bar
  // and shafts against the ground (also on a bare table).
  bool Collides(const Vec3& pose, const Vec2& f1_W, const Vec2& f2_W, bool with_object = true) const {
    const double r = problem.gripper.finger_radius;
    if (!obstacles) return world.GripperBodyCollides({f1_W, f2_W}, ToWorld(pose, com_B), r, problem.gripper_body);
    if (with_object && world.ObjectCollides(poly, pose)) return true;
    if (world.FingerCollides(f1_W, r) || world.FingerCollides(f2_W, r)) return true;
    return world.GripperBodyCollides({f1_W, f2_W}, ToWorld(pose, com_B), r, problem.gripper_body);
  }

  // The certifying margin of a grasped state, or -infinity when a geometric
  // condition fails.
  double GraspedMargin(const State& s, const Fingers& f) const {
    if (!f.f1.usable || !f.f2.usable) return -INFINITY;
    const Vec3 pose = Pose(s);
    const Vec2 f1_W = ToWorld(pose, f.f1.p_B), f2_W = ToWorld(pose, f.f2.p_B);
    if (!AboveGround(f1_W) || !AboveGround(f2_W)) return -INFINITY;
    if (arm && ((s.pivot >= n && !LiftOffset(s)) || !ArmTakes(Base(s), f1_W, f2_W))) return -INFINITY;
    const std::vector<Vec2> vertices = VerticesW(pose);
    for (const Vec2& v : vertices) {
      if (v.y() < -kOnGround) return -INFINITY;
    }
    const double margin =
        s.pivot >= n ? LiftMargin(f, pose, options.lift_cone_fraction) : TipMargin(GroundContacts(vertices), f, pose);
    if (margin < -kMarginTol) return margin;
    if (Collides(pose, f1_W, f2_W)) return -INFINITY;
    return margin;
  }

  bool IsValid(const State& s) const {
    if (s.grasp == kBroken || s.pivot < 0 || s.pivot >= 2 * n) return false;
    if (s.grasp == kNoGrasp) {
      if (s.pivot >= n) return false;
      const Vec3 pose = Pose(s);
      const std::vector<Vec2> vertices = VerticesW(pose);
      for (const Vec2& v : vertices) {
        if (v.y() < -kOnGround) return false;
      }
      if (Margin(GroundContacts(vertices), pose) < -kMarginTol) return false;
      return !(obstacles && world.ObjectCollides(poly, pose));
    }
    const std::optional<Fingers> f = FingersOf(s);
    return f && GraspedMargin(s, *f) >= -kMarginTol;
  }

  // --- recording --------------------------------------------------------------------

  void AddStep(Trace* trace, const PlanStep& step) const {
    if (trace) trace->steps.push_back(step);
  }

  void Record(Trace* trace, const Vec3& pose, const Fingers& f, const Vec2& f1_W, const Vec2& f2_W, Phase phase,
              double margin) const {
    if (!trace) return;
    Waypoint w;
    w.step = static_cast<int>(trace->steps.size()) - 1;
    w.object_pose = pose;
    w.fingers = {f1_W, f2_W};
    if (phase != Phase::kLifted) {
      for (const Contact& c : GroundContacts(VerticesW(pose))) {
        w.contacts.push_back(PlanContact{Body::kGround, c.p_W, c.n_W, c.mu});
      }
    }
    if (phase != Phase::kOnlyFinger2 && phase != Phase::kResting) {
      const Contact c = FingerContact(f.f1, pose, problem.mu_finger);
      w.contacts.push_back(PlanContact{Body::kFinger1, f1_W, c.n_W, c.mu});
    }
    if (phase != Phase::kOnlyFinger1 && phase != Phase::kResting) {
      const Contact c = FingerContact(f.f2, pose, problem.mu_finger);
      w.contacts.push_back(PlanContact{Body::kFinger2, f2_W, c.n_W, c.mu});
    }
    if (!trace->waypoints.empty()) w.t = trace->waypoints.back().t + NominalDuration(trace->waypoints.back(), w);
    trace->min_margin = std::min(trace->min_margin, margin);
    trace->waypoints.push_back(w);
  }

  void RecordAt(Trace* trace, const State& s, const Fingers& f, Phase phase, double margin) const {
    if (!trace) return;
    const Vec3 pose = Pose(s);
    Record(trace, pose, f, ToWorld(pose, f.f1.p_B), ToWorld(pose, f.f2.p_B), phase, margin);
  }

  // --- the idle finger standing off while tipping (ModelOptions::tip_clearance) --------
  // The recording: the search's states have both fingers on the object, and the
  // ground and one finger certify every tip increment (whose size allows for where
  // the idle finger would stand, StandoffTurnsOf). The trace stands the finger
  // the object does not need off its face (standoff.h), as the analytic planner's
  // does: from the start of a tip (or the first increment that allows it) until the
  // holder gives out, an obstacle or the ground is in the idle finger's way, or a lift
  // or a regrasp needs both fingers (a swing about the holder goes on from the standoff).

  // Ground and finger i (0, 1) alone hold the object at `pose`: the margin, or -inf.
  double HolderMargin(const Fingers& f, int i, const Vec3& pose) const {
    const BoundaryPoint& b = i == 0 ? f.f1 : f.f2;
    if (!AboveGround(ToWorld(pose, b.p_B))) return -INFINITY;
    return WithOneFinger(GroundContacts(VerticesW(pose)), b, pose);
  }

  // The idle finger, with the gripper turned by `turn` about `holder`, is above the
  // ground and clear of the obstacles, and the arm takes the fingers.
  bool StandoffClear(const State& s, const Vec3& pose, const Fingers& f, int holder, double turn) const {
    std::array<Vec2, 2> w{ToWorld(pose, f.f1.p_B), ToWorld(pose, f.f2.p_B)};
    const std::size_t idle = holder == 0 ? 1 : 0;
    w[idle] = IdleAt(w[static_cast<std::size_t>(holder)], w[idle], turn);
    if (!AboveGround(w[idle])) return false;
    if (arm && !ArmTakes(Base(s), w[0], w[1])) return false;
    return !Collides(pose, w[0], w[1], false);
  }

  // A tip waypoint at `pose`: both fingers on the object, or the holder alone with the
  // other standing off.
  void RecordTip(Trace* trace, const Vec3& pose, const Fingers& f, double margin) const {
    const Vec2 f1_W = ToWorld(pose, f.f1.p_B), f2_W = ToWorld(pose, f.f2.p_B);
    if (trace->holder < 0 || trace->turn == 0.0) {
      Record(trace, pose, f, f1_W, f2_W, Phase::kBoth, margin);
    } else if (trace->holder == 0) {
      Record(trace, pose, f, f1_W, IdleAt(f1_W, f2_W, trace->turn), Phase::kOnlyFinger1, margin);
    } else {
      Record(trace, pose, f, IdleAt(f2_W, f1_W, trace->turn), f2_W, Phase::kOnlyFinger2, margin);
    }
  }

  // Waypoints of a turn of the gripper about the holder from trace->turn to `to`, at
  // most max_travel of finger travel apart, the object still.
  int TurnSteps(double from, double to) const {
    return static_cast<int>(std::ceil(std::abs(to - from) * problem.gripper.delta / options.max_travel));
  }
  void TurnIdle(Trace* trace, const Vec3& pose, const Fingers& f, double to) const {
    const double from = trace->turn, margin = HolderMargin(f, trace->holder, pose);
    const int steps = TurnSteps(from, to);
    for (int k = 1; k <= steps; ++k) {
      trace->turn = k == steps ? to : from + (to - from) * k / steps;
      RecordTip(trace, pose, f, margin);
    }
    trace->turn = to;
  }

  // The gripper's turn about finger `holder` (0, 1) that stands the other off its face
  // (standoff.h), for both holders: a property of the grasp alone (found in the body
  // frame; the ground is checked where a standoff is made), so that a tip's increments
  // can allow for where the idle finger will be recorded whether or not a trace is
  // kept. None for a holder without one, and for both with tip_clearance 0.
  using StandoffTurns = std::array<std::optional<double>, 2>;
  StandoffTurns StandoffTurnsOf(const Fingers& f) const {
    StandoffTurns turns;
    if (!(options.tip_clearance > 0)) return turns;
    for (int holder = 0; holder < 2; ++holder) {
      const BoundaryPoint& h = holder == 0 ? f.f1 : f.f2;
      const BoundaryPoint& idle = holder == 0 ? f.f2 : f.f1;
      turns[static_cast<std::size_t>(holder)] =
          IdleTurn(poly, Vec3::Zero(), h.p_B, idle.p_B, idle.edge, problem.gripper.delta,
                   options.tip_clearance, -INFINITY);
    }
    return turns;
  }

  // With both fingers on the object at state s, before the increment to `next`: the
  // finger the object needs least stands off, where it can (the other holds it alone,
  // here and at `next`, with the larger margin).
  void StandOff(Trace* trace, const State& s, const State& next, const Fingers& f, const StandoffTurns& turns) const {
    if (!(options.tip_clearance > 0) || trace->holder >= 0) return;
    const Vec3 pose = Pose(s), next_pose = Pose(next);
    const double m0 = std::min(HolderMargin(f, 0, pose), HolderMargin(f, 0, next_pose));
    const double m1 = std::min(HolderMargin(f, 1, pose), HolderMargin(f, 1, next_pose));
    if (!(std::max(m0, m1) >= -kMarginTol)) return;
    const int holder = m1 > m0 ? 1 : 0;
    const std::optional<double>& turn = turns[static_cast<std::size_t>(holder)];
    if (!turn) return;
    const int steps = TurnSteps(0.0, *turn);
    for (int k = 1; k <= steps; ++k) {
      if (!StandoffClear(s, pose, f, holder, *turn * k / steps)) return;
    }
    if (!StandoffClear(next, next_pose, f, holder, *turn)) return;
    trace->holder = holder;
    trace->turn = 0.0;
    TurnIdle(trace, pose, f, *turn);
  }

  // Both fingers back on the object at `pose`.
  void StandBack(Trace* trace, const Vec3& pose, const Fingers& f) const {
    if (trace->holder < 0) return;
    TurnIdle(trace, pose, f, 0.0);
    trace->holder = -1;
  }

  // The holder cannot go on through the increment that turns state `cur` by `turn`
  // about its pivot. Returns the state the recording then stands at, both fingers on
  // the object or the other holding alone. As the analytic planner's handover: where a
  // band of poses has both fingers holding alone (margins > 0), they switch in its
  // middle with the object still; where the bands only meet (a box at the balance,
  // both margins 0) the object turns across the meeting point with both on it, by at
  // most 1 urad. Otherwise both turn back onto the object at `cur`, and the increment
  // is made with both on it unless the other can hold it alone.
  State HandOver(Trace* trace, const State& cur, double turn, const Fingers& f) const {
    const int before = trace->holder;
    const int after = 1 - before;
    const auto at = [&](double t) {
      State s = cur;
      s.theta = cur.theta + t;
      return s;
    };
    if (HolderMargin(f, after, Pose(cur)) < -kMarginTol) {
      const auto old_holds = [&](double t) {
        return HolderMargin(f, before, Pose(at(t))) > 0 && StandoffClear(at(t), Pose(at(t)), f, before, trace->turn);
      };
      const auto new_holds = [&](double t) { return HolderMargin(f, after, Pose(at(t))) > 0; };
      // Bands [0, old_lo] and [new_hi, turn] (as fractions of the turn).
      double old_lo = 0.0, old_hi = 1.0, new_lo = 0.0, new_hi = 1.0;
      for (int it = 0; it < 50; ++it) {
        const double a = 0.5 * (old_lo + old_hi), b = 0.5 * (new_lo + new_hi);
        (old_holds(a * turn) ? old_lo : old_hi) = a;
        (new_holds(b * turn) ? new_hi : new_lo) = b;
      }
      const double mid = 0.5 * (old_lo + new_hi);
      const double off = std::min(old_lo, mid) * turn, on = std::max(new_hi, mid) * turn;
      if (std::abs(off) > 1e-9 && std::abs(on - off) < 1e-6 && old_holds(off) && new_holds(on)) {
        const State switch_off = at(off), switch_on = at(on);
        RecordTip(trace, Pose(switch_off), f, HolderMargin(f, before, Pose(switch_off)));
        StandBack(trace, Pose(switch_off), f);
        if (on != off) RecordTip(trace, Pose(switch_on), f, HolderMargin(f, after, Pose(switch_on)));
        return switch_on;
      }
    }
    StandBack(trace, Pose(cur), f);
    return cur;
  }

  // The standoff can go on to state `next`: the holder still holds there alone and
  // the idle finger stays clear.
  bool StandoffHolds(const Trace& trace, const State& next, const Fingers& f) const {
    if (trace.holder < 0) return true;
    const Vec3 pose = Pose(next);
    return HolderMargin(f, trace.holder, pose) >= -kMarginTol &&
           StandoffClear(next, pose, f, trace.holder, trace.turn);
  }

  // --- operations -------------------------------------------------------------------

  // Where the arm can put finger 1 on a resting object: a boundary point link_a
  // from the motor axis; with first_pole the axis is either end of the resting edge
  // (the pole of the first tip), and the state's pivot names that end.
  struct ArmSpot {
    double u = 0.0;
    int pivot = 0;
    double x = 0.0;
  };
  std::vector<ArmSpot> ArmSpots(const State& s) const {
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

  State Approach(const State& s, const Control& c, Trace* trace) const {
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

  // A grasped resting state as the end of an approach: valid, and recorded.
  bool Approached(const State& out, Trace* trace) const {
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

  // Largest rotation about pivot_W that keeps the object's origin, the fingers and
  // where either would stand off (`turns`) within max_travel.
  double MaxIncrement(const Vec3& pose, const Vec2& pivot_W, const Fingers& f, const StandoffTurns& turns) const {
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

  State Tip(const State& s, const Control& c, Trace* trace) const {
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
    while (turned < total - 1e-12) {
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

  // Lowest y of the arc of radius delta about a centre at height cy, from world angle
  // a0 through the signed angle swing.
  double LowestOnArc(double cy, double a0, double swing) const {
    const double lo = std::min(a0, a0 + swing), hi = std::max(a0, a0 + swing);
    // Does [lo, hi] contain -pi/2 + 2 pi k?
    const double k = std::ceil((lo + kPi / 2) / (2 * kPi));
    const bool bottom = -kPi / 2 + 2 * kPi * k <= hi;
    const double s = bottom ? -1.0 : std::min(std::sin(lo), std::sin(hi));
    return cy + problem.gripper.delta * s;
  }

  // A boundary point the moving finger reaches, swinging about the staying one.
  struct Landing {
    BoundaryPoint point;
    double swing = 0.0;  ///< signed angle about the staying finger, rad
  };

  std::optional<Landing> SwingTarget(const BoundaryPoint& stay, const BoundaryPoint& move, double dir) const {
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

  // The arc of radius delta about `stay` from angle `start` through `swing` (body frame)
  // passes no corner of the object nearer than options.swing_clearance, but those that
  // near its ends `from` and `to`. A corner's nearest point on the circle is on its ray
  // from the centre; off the arc, an end of the arc is nearer, and the ends are exempt.
  bool SwingClearsCorners(const Vec2& stay, const Vec2& from, const Vec2& to, double start, double swing) const {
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

  State Regrasp(const State& s, const Control& c, bool about_finger1, Trace* trace) const {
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
    if (LowestOnArc(stay_W.y(), start + pose.z(), landing->swing) < problem.gripper.finger_radius - 1e-12) {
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

  State Lift(const State& s, Trace* trace) const {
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
};

Model::Model(const PlanningProblem& problem, const ModelOptions& options) {
  ValidateProblem(problem);
  if (problem.arm && !problem.arm->p_JF1_E.isZero()) {
    ThrowInvalidData("planning with an arm needs finger1_offset [0, 0] (finger 1 at the pin J)");
  }
  impl_ = std::make_unique<Impl>(problem, options);
}

Model::~Model() = default;

const PlanningProblem& Model::problem() const { return impl_->problem; }
const ModelOptions& Model::options() const { return impl_->options; }
int Model::vertex_count() const { return impl_->n; }
double Model::perimeter() const { return impl_->perimeter; }
Vec3 Model::Pose(const State& s) const { return impl_->Pose(s); }
bool Model::IsValid(const State& s) const { return impl_->IsValid(s); }

std::vector<State> Model::StartStates() const {
  const Impl& m = *impl_;
  std::vector<State> out;
  for (const RestingEdge& e : StartEdges(m.problem, m.world)) {
    // Hull edge i -> j on the ground (the object above it, so i is its left end),
    // the CoM at start_x.
    State s;
    s.theta = -Angle(m.poly.vertex(e.end_vertex) - m.poly.vertex(e.index));
    s.pivot = e.index;
    s.grasp = kNoGrasp;
    const Vec2 com = Rotate(s.theta, m.com_B - m.poly.vertex(e.index));
    s.x = m.problem.scene.start_x - com.x();
    out.push_back(s);
  }
  return out;
}

std::vector<State> Model::GraspedStartStates(const std::vector<State>& starts) const {
  const Impl& m = *impl_;
  std::vector<State> out;
  if (m.arm) {
    // The arm cannot take the antipodal grasps (finger 1 is bound to its circle):
    // every grasp it can make on the start instead.
    for (const State& start : starts) {
      for (const Impl::ArmSpot& spot : m.ArmSpots(start)) {
        State s = start;
        s.u = spot.u < m.perimeter ? spot.u : 0.0;
        s.pivot = spot.pivot;
        s.x = spot.x;
        const Impl::BoundaryPoint f1 = m.AtArc(s.u);
        const int modes = std::min(kMaxModes, static_cast<int>(m.Circle(f1.p_B, f1.s).size()));
        for (s.grasp = 0; s.grasp < modes; ++s.grasp) {
          if (m.Approached(s, nullptr)) out.push_back(s);
        }
      }
    }
    return out;
  }
  const std::vector<AntipodalPair> pairs = FindAntipodalPairs(m.poly, m.problem.gripper.delta, m.problem.mu_finger);
  for (const State& start : starts) {
    for (const AntipodalPair& pair : pairs) {
      for (int assign = 0; assign < 2; ++assign) {
        const Vec2 p1 = assign == 0 ? pair.point_a : pair.point_b;
        const Vec2 p2 = assign == 0 ? pair.point_b : pair.point_a;
        const int e1 = assign == 0 ? pair.edge_a : pair.edge_b;
        State s = start;
        s.u = m.cumulative[static_cast<std::size_t>(e1)] + (p1 - m.poly.vertex(e1)).norm();
        const Impl::BoundaryPoint f1 = m.AtArc(s.u);
        const std::vector<Impl::BoundaryPoint> modes = m.Circle(f1.p_B, f1.s);
        s.grasp = kBroken;
        for (std::size_t k = 0; k < modes.size() && k < static_cast<std::size_t>(kMaxModes); ++k) {
          if ((modes[k].p_B - p2).norm() < 1e-8) s.grasp = static_cast<int>(k);
        }
        if (s.grasp != kBroken && m.Approached(s, nullptr)) out.push_back(s);
      }
    }
  }
  return out;
}

bool Model::LiftHolds(const State& s, double cone_fraction) const {
  if (s.grasp >= kMaxModes || IsLifted(s)) return false;
  const std::optional<Impl::Fingers> f = impl_->FingersOf(s);
  if (!f) return false;
  State up = s;
  up.pivot += vertex_count();
  return impl_->LiftMargin(*f, Pose(up), cone_fraction) >= -kMarginTol;
}

bool Model::RecordApproach(const State& s, Trace* trace) const { return impl_->Approached(s, trace); }

double Model::GoalDistance(const State& s) const {
  if (IsLifted(s)) return 0.0;
  const std::optional<Impl::Fingers> f = impl_->FingersOf(s);
  if (!f) return 1.0 + kPi;
  const Vec3 pose = Pose(s);
  return std::min(impl_->Tilt(f->f1, pose), impl_->Tilt(f->f2, pose));
}

State Model::Apply(const State& s, const Control& c, Trace* trace) const {
  switch (c.action) {
    case Action::kApproach: return impl_->Approach(s, c, trace);
    case Action::kTip: return impl_->Tip(s, c, trace);
    case Action::kRegraspAbout1: return impl_->Regrasp(s, c, true, trace);
    case Action::kRegraspAbout2: return impl_->Regrasp(s, c, false, trace);
    case Action::kLift: return impl_->Lift(s, trace);
  }
  return Broken(s);
}

}  // namespace tippick::hybrid
