// The paper's picking procedure (Mucchiani et al. 2018, Sec. IV-B), made concrete:
//
//   approach: fingers on an antipodal edge pair, object resting on an edge;
//   tip:      rotate object and gripper rigidly about the pivot (the pole is on the
//             pivot, so nothing slides), switching pivot when another vertex lands;
//   regrasp:  when the next increment would lose equilibrium (the CoM crossed the
//             pivot, Type I <-> Type II), rotate the gripper about finger 1 so that
//             finger 2 swings outside the object to the next boundary point delta away;
//   lift:     once finger 1's normal is inside its friction cone around the vertical
//             and the grasp holds the object without the ground, translate up.
//
// The procedure is written for counter-clockwise tipping; clockwise tipping runs it on
// the mirror image of the object and mirrors the plan back.
//
// Equilibrium criteria (stricter than the plan file's rule 4, so plans verify with
// room to spare and never hang on squeezing):
//   tip:     ground + ONE finger (either), both with friction: the arm may press the
//            object onto the ground, but the fingers never squeeze it between them;
//   regrasp: ground (friction) + finger 1 (friction), the band of Fig. 4(a);
//   lift:    finger 1 (friction) + finger 2 frictionless, finger 1 under the object;
//            with GripperSpec::max_grip_force, the gentlest distribution with both
//            fingers' friction within it.

#include "planning/analytic_procedure.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "planning/certify.h"
#include "planning/grasp_geometry.h"
#include "planning/number_text.h"
#include "planning/quasistatic.h"
#include "planning/recorder.h"
#include "planning/standoff.h"
#include "planning/timing.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/equilibrium.h"
#include "tippick/planning/robustness.h"

namespace tippick::analytic {
namespace {

using namespace quasistatic;  // NOLINT: the shared tolerances and angle helpers

std::string Num(double v) { return NumberText(v, 4); }

// The bare ground, for the gripper-body check while a run records (the ground is
// the same in the mirror image; obstacles are checked on the finished plan).
const CollisionWorld& BareGround() {
  static const CollisionWorld world;
  return world;
}

/// Which contacts act at a waypoint.
enum class Phase { kApproach, kTip, kSwing, kSwingEnd, kLift, kReleased };

/// One run of the counter-clockwise procedure from one grasp.
class Procedure {
 public:
  Procedure(const Setup& setup, const Vec3& start_pose, int pivot, Finger f1, Finger f2,
            const Criteria& criteria)
      : s_(setup), pose_(start_pose), pivot_(pivot), f1_(f1), f2_(f2), c_(criteria) {}

  /// Runs to the end of the lift; the failure reason, or nothing on success.
  std::optional<std::string> Run() {
    if (FingerBelowClearance(f1_, pose_) || FingerBelowClearance(f2_, pose_)) {
      return "a finger would start under the resting object or within its radius of the ground";
    }
    AddStep(MakeStep(StepKind::kApproach));
    Record(Phase::kApproach);
    StandOff();
    bool new_tip_step = true;
    double turned = 0.0;
    const double alpha = c_.lift_tilt;
    for (int guard = 0; guard < 200000; ++guard) {
      if (ground_hit_) return ground_hit_;
      const double tilt = Wrap(Angle(NormalW(f1_, pose_)) - kPi / 2);  // finger 1 normal vs up
      if (std::abs(tilt) <= alpha + kRoundoff) {
        if (TryLift()) return ground_hit_;
        if (tilt >= alpha - kRoundoff) {
          return "no grasp holds the object off the ground while finger 1 is under it";
        }
      }
      if (turned > 2 * kPi) return "the object turned a full revolution without a lift";
      const Vec2 pivot_W = VertexW(pivot_, pose_);
      int landing = -1;
      const double to_switch = SwitchAngle(VerticesW(pose_), pivot_, 1.0, &landing);
      const double to_cone = -tilt - alpha;  // > 0 while finger 1 is still below the cone
      double phi = std::min(to_switch, MaxIncrement(pivot_W));
      bool switching = to_switch <= phi;
      if (to_cone > kRoundoff && to_cone < phi) {
        phi = to_cone;
        switching = false;
      }
      const Vec3 next = RotatedAbout(pivot_W, phi);
      if (FingerBelowClearance(f1_, next)) {
        return "finger 1 reaches the ground before its normal is inside its friction cone";
      }
      if (!TipHolds(next, f1_, f2_)) {
        if (!RegraspForTip(next)) {
          return "equilibrium is lost tipping about vertex " + std::to_string(pivot_) + " at " +
                 Num(pose_.z() * 180 / kPi) + " deg and no regrasp about finger 1 restores it";
        }
        new_tip_step = true;
      }
      // Type I while the CoM is right of the pivot, Type II once it is left (Sec. IV-B):
      // a crossing starts a new tip step even when no regrasp is needed.
      const bool com_right = ToWorld(next, s_.com_B).x() > pivot_W.x();
      if (!new_tip_step && rec_.steps.back().kind == StepKind::kTip && (rec_.steps.back().type == TipType::kI) != com_right) {
        new_tip_step = true;
      }
      if (new_tip_step) {
        PlanStep tip = MakeStep(StepKind::kTip);
        tip.type = com_right ? TipType::kI : TipType::kII;
        tip.pivot = pivot_;
        tip.direction = TurnDirection::kCcw;
        tip.pole = pivot_W;
        AddStep(tip);
        new_tip_step = false;
      }
      if (!StandoffHolds(next)) HandOver(pivot_W, phi, next);
      pose_ = next;
      turned += phi;
      Record(Phase::kTip);
      StandOff();
      if (switching) {
        pivot_ = landing;
        new_tip_step = true;
      }
    }
    return "the procedure did not terminate";
  }

  /// The gripper body hit the ground while the run recorded (Run then returned that).
  bool Collided() const { return ground_hit_.has_value(); }

  /// The run's steps and waypoints.
  Recorder& record() { return rec_; }
  int regrasps = 0;

 private:
  Vec2 VertexW(int i, const Vec3& pose) const { return ToWorld(pose, s_.polygon.vertex(i)); }
  Vec2 FingerW(const Finger& f, const Vec3& pose) const { return ToWorld(pose, f.p_B); }
  // The grasp: the midpoint of the finger contacts, world frame (where the hold turns
  // the object, HoldTurn and LiftRise).
  Vec2 GraspW(const Finger& a, const Finger& b, const Vec3& pose) const {
    return 0.5 * (FingerW(a, pose) + FingerW(b, pose));
  }
  Vec2 NormalW(const Finger& f, const Vec3& pose) const {
    return Rotate(pose.z(), s_.polygon.InwardNormal(f.edge));
  }

  // All vertices in the world at `pose`, with one sine and cosine for the lot. A tip
  // increment asks for the same pose several times (equilibrium at the next pose, its
  // waypoint, the next switch angle), so the last answer is kept for a bitwise equal
  // pose. The reference is valid until the next call.
  const std::vector<Vec2>& VerticesW(const Vec3& pose) const {
    if (vertices_cached_ && std::memcmp(vertices_pose_.data(), pose.data(), sizeof(double) * 3) == 0) {
      return vertices_W_;
    }
    WorldVertices(s_.polygon, pose, &vertices_W_);
    vertices_pose_ = pose;
    vertices_cached_ = true;
    return vertices_W_;
  }

  std::vector<Contact> GroundContacts(const Vec3& pose) const {
    return quasistatic::GroundContacts(VerticesW(pose), s_.mu_ground);
  }

  Contact FingerContact(const Finger& f, const Vec3& pose, double mu) const {
    return Contact{FingerW(f, pose), NormalW(f, pose), mu};
  }

  bool FingerBelowClearance(const Finger& f, const Vec3& pose) const {
    return FingerW(f, pose).y() < s_.finger_radius - kRoundoff;
  }

  bool Holds(const std::vector<Contact>& contacts, const Vec3& pose) {
    const EquilibriumResult eq =
        CheckEquilibrium(contacts, s_.mass, ToWorld(pose, s_.com_B), s_.gravity);
    return eq.margin >= -kMarginTol;
  }

  // While tipping, the ground and ONE finger must hold the object. A finger can press
  // the object onto the ground (the arm pushes), but the two fingers cannot squeeze it
  // between them (the gripper cannot close), so no state may need both fingers. The
  // other finger rides along and takes over when the CoM crosses the pivot.
  bool TipHolds(const Vec3& pose, const Finger& f1, const Finger& f2) {
    if (FingerBelowClearance(f1, pose) || FingerBelowClearance(f2, pose)) return false;
    if (!c_.squeeze_free) {
      std::vector<Contact> contacts = GroundContacts(pose);
      contacts.push_back(FingerContact(f1, pose, s_.mu_finger));
      contacts.push_back(FingerContact(f2, pose, s_.mu_finger));
      return Holds(contacts, pose);
    }
    return OneFingerMargin(f1, pose) >= -kMarginTol || OneFingerMargin(f2, pose) >= -kMarginTol;
  }

  // On less of the ground's friction (kRegraspFrictionShare): the regrasp waits on it.
  bool RegraspHolds(const Vec3& pose, const Finger& f1) {
    return OneFingerMargin(f1, pose, kRegraspFrictionShare) >= -kMarginTol;
  }

  // The margin of the ground, its friction scaled by `share`, and finger f alone, with
  // friction, at `pose` (certify.h).
  double OneFingerMargin(const Finger& f, const Vec3& pose, double share = 1.0) {
    return quasistatic::OneFingerMargin(FrictionScaled(GroundContacts(pose), share), FingerContact(f, pose, s_.mu_finger),
                                        s_.mass, ToWorld(pose, s_.com_B), s_.gravity);
  }

  // Finger 1 under the object, its normal within the criteria's tilt (certify.h).
  bool LiftHolds(const Vec3& pose, const Finger& f1, const Finger& f2) const {
    const HoldModel hold{&s_.polygon,   s_.com_B,         s_.mass,           s_.gravity,
                         s_.delta,      s_.mu_finger,     s_.hold_stiffness, s_.max_grip_force};
    const auto face = [&](const Finger& f) {
      return FaceContact{f.p_B, f.edge, (f.p_B - s_.polygon.vertex(f.edge)).dot(s_.polygon.EdgeDirection(f.edge))};
    };
    return LiftHoldMargin(hold, pose, face(f1), face(f2), c_.lift_tilt + kRoundoff, c_.squeeze_free, false) >= -kMarginTol;
  }

  // Largest rotation about `center` that keeps every moving point within max_travel:
  // the object's origin and the fingers where the waypoints have them (an idle finger
  // standing off is farther from the pivot than its contact).
  double MaxIncrement(const Vec2& center) const {
    double radius = (pose_.head<2>() - center).norm();
    radius = std::max(radius, (FingerW(f1_, pose_) - center).norm());
    radius = std::max(radius, (FingerW(f2_, pose_) - center).norm());
    if (rec_.IdleStandsOff()) radius = std::max(radius, (IdleAt(rec_.holder, rec_.turn, pose_) - center).norm());
    double phi = s_.options.max_rotation;
    if (radius > 0) phi = std::min(phi, s_.options.max_travel / radius);
    return phi;
  }

  Vec3 RotatedAbout(const Vec2& center, double phi) const {
    const Vec2 origin = center + Rotate(phi, pose_.head<2>() - center);
    return Vec3(origin.x(), origin.y(), pose_.z() + phi);
  }

  // Boundary points delta from finger 1 that finger 2 can swing to, outside the object,
  // each with the signed swing angle about finger 1.
  struct Landing {
    Finger finger;
    double swing = 0.0;
  };

  std::vector<Landing> SwingTargets(const Vec3& pose) const {
    const Polygon& poly = s_.polygon;
    const Vec2 c = f1_.p_B;
    const double r = s_.delta;
    const double start = Angle(f2_.p_B - c);
    struct Hit {
      double offset;
      Finger finger;
      bool usable;
    };
    std::vector<Hit> hits;
    for (const CircleHit& h : CircleHits(poly, c, r)) {
      const double offset = Wrap(Angle(h.p_B - c) - start);
      if (std::abs(offset) < 1e-9) continue;  // finger 2 itself
      const double len = poly.EdgeLength(h.edge);
      const double inset = ContactInset(len);
      const bool usable = h.t * len >= inset - kRoundoff && (1 - h.t) * len >= inset - kRoundoff;
      hits.push_back(Hit{offset, Finger{h.p_B, h.edge}, usable});
    }
    // How far finger 2 turns about finger 1 to reach a hit, going in direction dir.
    auto turn = [](const Hit& h, double dir) {
      const double t = dir * h.offset;
      return t > 0 ? t : t + 2 * kPi;
    };
    std::vector<Landing> out;
    for (double dir : {1.0, -1.0}) {
      // The nearest crossing of the circle in this direction ends the free arc.
      const Hit* next = nullptr;
      for (const Hit& h : hits) {
        if (!next || turn(h, dir) < turn(*next, dir)) next = &h;
      }
      if (!next || !next->usable) continue;
      const double swing = dir * turn(*next, dir);
      if (!ArcIsFree(pose, start, swing)) continue;
      out.push_back(Landing{next->finger, swing});
    }
    return out;
  }

  // The open arc finger 2 sweeps is outside the object and above the ground.
  // (Both tests are pure, so the cheap one goes first; the height is ToWorld's y with
  // the sine and cosine of the pose worked out once.)
  bool ArcIsFree(const Vec3& pose, double start, double swing) const {
    const double c = std::cos(pose.z()), s = std::sin(pose.z());
    const int samples = std::max(8, static_cast<int>(std::ceil(std::abs(swing) / 0.005)));
    for (int k = 1; k < samples; ++k) {
      const double a = start + swing * k / samples;
      const Vec2 p_B = f1_.p_B + s_.delta * Vec2(std::cos(a), std::sin(a));
      if (s * p_B.x() + c * p_B.y() + pose.y() < s_.finger_radius) return false;
      if (s_.polygon.ContainsStrictly(p_B, 0.0)) return false;
    }
    return true;
  }

  // The holder cannot go on to `next`, the rotation by phi about pivot_W from pose_.
  void HandOver(const Vec2& pivot_W, double phi, const Vec3& next) {
    // The other finger takes over where the holder gives out on the way to `next`
    // (the CoM crossing the pivot, where the ground nearly holds the object alone),
    // or here. Where a band of poses has both holding alone (margins > 0, so that
    // rounding cannot put a waypoint outside), the two switch in its middle with
    // the object still; where the bands only meet (a box: both margins are 0 at
    // the balance), the object turns across the meeting point with both fingers on
    // it: by at most 1 urad, in the Table I plans by 1e-16 rad.
    const int before = rec_.holder;
    const Vec3 start = pose_;  // `next` is the rotation by phi from here
    int after = -1;
    if (before >= 0 && HolderMargin(1 - before, start) < -kMarginTol) {
      after = 1 - before;
      const auto at = [&](double turn) {
        const Vec2 origin = pivot_W + Rotate(turn, Vec2(start.head<2>() - pivot_W));
        return Vec3(origin.x(), origin.y(), start.z() + turn);
      };
      const auto old_holds = [&](double turn) {
        return StandoffHolds(at(turn)) && HolderMargin(before, at(turn)) > 0;
      };
      const auto new_holds = [&](double turn) { return HolderMargin(after, at(turn)) > 0; };
      if (const std::optional<Handover> h = FindHandover(old_holds, new_holds, phi)) {
        pose_ = at(h->off);
        Record(Phase::kTip);
        StandBack();
        if (h->on > h->off) {
          pose_ = at(h->on);
          Record(Phase::kTip);
        }
      } else {
        after = -1;
      }
    }
    StandBack();
    StandOff(after >= 0 ? after : (before >= 0 ? 1 - before : -1));
    if (!StandoffHolds(next)) StandBack();
  }

  // Swings finger 2 about finger 1 to `landing`, recording the waypoints.
  void Swing(const Landing& landing) {
    // Finger 2 standing off about finger 1 is already on its way out: the swing goes
    // on from there. Otherwise both fingers touch first.
    const double done = rec_.holder == 0 && rec_.turn * landing.swing > 0 ? rec_.turn : 0.0;
    if (done == 0.0) StandBack();
    rec_.holder = -1;
    rec_.turn = 0.0;
    const Vec2 c = f1_.p_B;
    const double start = Angle(f2_.p_B - c) + done;
    const double swing = landing.swing - done;
    PlanStep regrasp = MakeStep(StepKind::kRegrasp);
    regrasp.about = Body::kFinger1;
    regrasp.from_edge = f2_.edge;
    regrasp.to_edge = landing.finger.edge;
    AddStep(regrasp);
    const double per = std::min(s_.options.max_rotation, s_.options.max_travel / s_.delta);
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(swing) / per)));
    for (int k = 1; k <= n; ++k) {
      const double a = start + swing * k / n;
      if (k == n) {
        f2_ = landing.finger;  // lands exactly on the boundary point, with its edge
      } else {
        f2_.p_B = c + s_.delta * Vec2(std::cos(a), std::sin(a));
      }
      Record(k == n ? Phase::kSwingEnd : Phase::kSwing);
    }
    ++regrasps;
  }

  bool RegraspForTip(const Vec3& next) {
    if (!RegraspHolds(pose_, f1_)) return false;
    for (const Landing& landing : SwingTargets(pose_)) {
      if (TipHolds(pose_, f1_, landing.finger) && TipHolds(next, f1_, landing.finger)) {
        Swing(landing);
        return true;
      }
    }
    return false;
  }

  bool TryLift() {
    if (!LiftHolds(pose_, f1_, f2_)) {
      if (!RegraspHolds(pose_, f1_)) return false;
      bool found = false;
      for (const Landing& landing : SwingTargets(pose_)) {
        if (LiftHolds(pose_, f1_, landing.finger)) {
          Swing(landing);
          found = true;
          break;
        }
      }
      if (!found) return false;
    }
    StandBack();
    AddStep(MakeStep(StepKind::kLift));
    const Vec2 grasp = GraspW(f1_, f2_, pose_);
    const double rise = LiftRise(VerticesW(pose_), grasp, ToWorld(pose_, s_.com_B), s_.mass * s_.gravity,
                                 s_.options.lift_height, s_.hold_stiffness);
    const int n = std::max(1, static_cast<int>(std::ceil(rise / s_.options.max_travel)));
    const Vec3 base = pose_;
    for (int k = 1; k <= n; ++k) {
      pose_ = base + Vec3(0, rise * k / n, 0);
      Record(Phase::kLift);
    }
    return true;
  }

  void AddStep(const PlanStep& step) { rec_.AddStep(step); }

  // --- the idle finger standing off while tipping (AnalyticPlannerOptions::tip_clearance)

  bool StandsOff() const { return c_.squeeze_free && s_.options.tip_clearance > 0; }

  // Ground and finger i (0 or 1) alone hold the object at `pose`: the margin, or -inf.
  double HolderMargin(int i, const Vec3& pose) {
    const Finger& f = i == 0 ? f1_ : f2_;
    return FingerBelowClearance(f, pose) ? -INFINITY : OneFingerMargin(f, pose);
  }


  // Where the idle finger stands at `pose` with the gripper turned by `turn` about the
  // holding finger.
  Vec2 IdleAt(int holder, double turn, const Vec3& pose) const {
    return quasistatic::IdleAt(FingerW(holder == 0 ? f1_ : f2_, pose), FingerW(holder == 0 ? f2_ : f1_, pose), turn);
  }

  // The gripper's turn about `holder` that stands the idle finger off (standoff.h).
  std::optional<double> IdleTurn(int holder, const Vec3& pose) const {
    const Finger& h = holder == 0 ? f1_ : f2_;
    const Finger& idle = holder == 0 ? f2_ : f1_;
    return quasistatic::IdleTurn(s_.polygon, pose, h.p_B, idle.p_B, idle.edge, s_.delta,
                                 s_.options.tip_clearance, s_.finger_radius);
  }

  // Turns the gripper about the holder from rec_.turn to `to` with the object still,
  // recording waypoints at most max_travel of finger travel apart.
  void TurnIdle(double to) { rec_.TurnIdle(to, s_.delta, s_.options.max_travel, [&] { Record(Phase::kTip); }); }

  // After a tip waypoint: with both fingers on the object, the finger the object needs
  // least (the other holds it with the larger margin) stands off.
  // With `holder` >= 0, only that finger may hold.
  void StandOff(int holder = -1) {
    if (!StandsOff() || rec_.holder >= 0) return;
    const double m0 = holder == 1 ? -INFINITY : HolderMargin(0, pose_);
    const double m1 = holder == 0 ? -INFINITY : HolderMargin(1, pose_);
    const std::optional<int> chosen = StandoffHolder(m0, m1);
    if (!chosen) return;
    holder = *chosen;
    if (const std::optional<double> turn = IdleTurn(holder, pose_)) {
      rec_.holder = holder;
      TurnIdle(*turn);
    }
  }

  // Both fingers back on the object, at the current pose.
  void StandBack() {
    if (rec_.holder < 0) return;
    TurnIdle(0.0);
    rec_.holder = -1;
  }

  // The standoff can go on to `next`: the holder still holds there alone and the idle
  // finger stays clear of the ground.
  bool StandoffHolds(const Vec3& next) {
    if (rec_.holder < 0) return true;
    return HolderMargin(rec_.holder, next) >= -kMarginTol && IdleAt(rec_.holder, rec_.turn, next).y() >= s_.finger_radius;
  }

  void Record(Phase phase) {
    std::array<Vec2, 2> fingers{FingerW(f1_, pose_), FingerW(f2_, pose_)};
    std::array<bool, 2> touching{phase != Phase::kReleased, phase == Phase::kApproach || phase == Phase::kTip ||
                                                                phase == Phase::kSwingEnd || phase == Phase::kLift};
    if (phase == Phase::kTip && rec_.IdleStandsOff()) {
      fingers = StandingOff(fingers, rec_.holder, rec_.turn);
      touching[static_cast<std::size_t>(1 - rec_.holder)] = false;
    }
    CheckGroundHit(fingers);
    const std::array<std::optional<Vec2>, 2> normals{
        touching[0] ? std::optional<Vec2>(NormalW(f1_, pose_)) : std::nullopt,
        touching[1] ? std::optional<Vec2>(NormalW(f2_, pose_)) : std::nullopt};
    rec_.Record(pose_, fingers, normals, phase != Phase::kLift ? GroundContacts(pose_) : std::vector<Contact>{},
                s_.mu_finger);
  }

  // Fail fast on a bare table: a gripper body in the ground dooms the run (every plan
  // is checked again in the real world when it is finished; with obstacles only then,
  // so that a reason names the obstacle in the way first).
  void CheckGroundHit(std::array<Vec2, 2> fingers) {
    if (ground_hit_ || s_.obstacles) return;
    // In the real world: with the CoM on the finger line the bar goes to the left of
    // finger 1 -> finger 2, which a mirror would flip.
    Vec2 com = ToWorld(pose_, s_.com_B);
    if (s_.mirrored) {
      for (Vec2& f : fingers) f.x() = -f.x();
      com.x() = -com.x();
    }
    if (BareGround().GripperBodyCollides(fingers, com, s_.finger_radius, s_.gripper_body)) {
      ground_hit_ = "the gripper body hits the ground at " + Num(pose_.z() * 180 / kPi) + " deg";
    }
  }

  const Setup& s_;
  Vec3 pose_;
  int pivot_;
  Finger f1_, f2_;
  Criteria c_;
  Recorder rec_;  // steps, waypoints, and the idle finger's standoff (holder, turn)
  std::optional<std::string> ground_hit_;  // set by Record when the gripper body is in the ground
  // VerticesW's last answer and its pose.
  mutable std::vector<Vec2> vertices_W_;
  mutable Vec3 vertices_pose_ = Vec3::Zero();
  mutable bool vertices_cached_ = false;
};

}  // namespace

ProcedureRun RunProcedure(const Setup& setup, const Vec3& start, int pivot, const Finger& f1, const Finger& f2,
                          const Criteria& criteria) {
  Procedure run(setup, start, pivot, f1, f2, criteria);
  ProcedureRun out;
  if (std::optional<std::string> failure = run.Run()) {
    out.failure = RunFailure{std::move(*failure), run.Collided()};
    return out;
  }
  out.steps = std::move(run.record().steps);
  out.waypoints = std::move(run.record().waypoints);
  out.regrasps = run.regrasps;
  return out;
}

}  // namespace tippick::analytic
