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

#include "tippick/planning/analytic_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <optional>
#include <string>

#include "tippick/errors.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/equilibrium.h"
#include "planning/quasistatic.h"
#include "planning/standoff.h"
#include "planning/timing.h"
#include "planning/number_text.h"
#include "tippick/planning/robustness.h"
#include "tippick/planning/verify.h"

namespace tippick {
namespace {

using namespace quasistatic;  // NOLINT: the shared tolerances and angle helpers

std::string Num(double v) { return NumberText(v, 4); }

PlanStep Step(const char* kind) {
  PlanStep step;
  step.kind = kind;
  return step;
}

/// A finger touching the object: body point and the edge it lies on.
struct Finger {
  Vec2 p_B = Vec2::Zero();
  int edge = 0;
};

/// The object and gripper as one run of the procedure sees them.
struct Setup {
  Polygon polygon;
  Vec2 com_B;
  double mass, gravity, delta, finger_radius, mu_ground, mu_finger;
  double max_grip_force;  ///< N, the lift's bound on the fingers' total normal force
  double hold_stiffness;  ///< N m/rad, the hold's give the lift allows for (LiftRise)
  AnalyticPlannerOptions options;
  GripperGeometry gripper_body;
  bool mirrored = false;   ///< the mirror image (clockwise tipping)
  bool obstacles = false;  ///< the scene has obstacles
};

// The bare ground, for the gripper-body check while a run records (the ground is
// the same in the mirror image; obstacles are checked on the finished plan).
const CollisionWorld& BareGround() {
  static const CollisionWorld world;
  return world;
}

/// How demanding a run of the procedure is about equilibrium (see the file comment).
struct Criteria {
  double lift_tilt = 0.0;     ///< finger 1's normal from the vertical at the lift, rad
  bool squeeze_free = true;   ///< false: the paper's model, both fingers with friction
};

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
    AddStep(Step("approach"));
    Record(Phase::kApproach);
    StandOff();
    bool new_tip_step = true;
    double turned = 0.0;
    const double alpha = c_.lift_tilt;
    for (int guard = 0; guard < 200000; ++guard) {
      if (ground_hit_) return ground_hit_;
      const double tilt = Wrap(Angle(NormalW(f1_, pose_)) - kPi / 2);  // finger 1 normal vs up
      if (std::abs(tilt) <= alpha + 1e-12) {
        if (TryLift()) return ground_hit_;
        if (tilt >= alpha - 1e-12) {
          return "no grasp holds the object off the ground while finger 1 is under it";
        }
      }
      if (turned > 2 * kPi) return "the object turned a full revolution without a lift";
      const Vec2 pivot_W = VertexW(pivot_, pose_);
      int landing = -1;
      const double to_switch = SwitchAngle(pivot_W, &landing);
      const double to_cone = -tilt - alpha;  // > 0 while finger 1 is still below the cone
      double phi = std::min(to_switch, MaxIncrement(pivot_W));
      bool switching = to_switch <= phi;
      if (to_cone > 1e-12 && to_cone < phi) {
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
      if (!new_tip_step && steps.back().kind == "tip" && (steps.back().type == "I") != com_right) {
        new_tip_step = true;
      }
      if (new_tip_step) {
        PlanStep tip = Step("tip");
        tip.type = com_right ? "I" : "II";
        tip.pivot = pivot_;
        tip.direction = "ccw";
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

  std::vector<PlanStep> steps;
  std::vector<Waypoint> waypoints;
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
    const double c = std::cos(pose.z()), s = std::sin(pose.z());
    const std::vector<Vec2>& body = s_.polygon.vertices();
    vertices_W_.resize(body.size());
    for (std::size_t i = 0; i < body.size(); ++i) {
      const Vec2& p = body[i];
      vertices_W_[i] = Vec2(c * p.x() - s * p.y() + pose.x(), s * p.x() + c * p.y() + pose.y());
    }
    vertices_pose_ = pose;
    vertices_cached_ = true;
    return vertices_W_;
  }

  std::vector<Contact> GroundContacts(const Vec3& pose) const {
    std::vector<Contact> out;
    for (const Vec2& v : VerticesW(pose)) {
      if (v.y() <= kOnGround) out.push_back(Contact{v, Vec2(0, 1), s_.mu_ground});
    }
    return out;
  }

  Contact FingerContact(const Finger& f, const Vec3& pose, double mu) const {
    return Contact{FingerW(f, pose), NormalW(f, pose), mu};
  }

  bool FingerBelowClearance(const Finger& f, const Vec3& pose) const {
    return FingerW(f, pose).y() < s_.finger_radius - 1e-12;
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

  // The equilibrium margin of the ground, its friction scaled by `share`, and finger f
  // alone, with friction, at `pose`.
  double OneFingerMargin(const Finger& f, const Vec3& pose, double share = 1.0) {
    std::vector<Contact> contacts = FrictionScaled(GroundContacts(pose), share);
    contacts.push_back(FingerContact(f, pose, s_.mu_finger));
    return CheckEquilibrium(contacts, s_.mass, ToWorld(pose, s_.com_B), s_.gravity).margin;
  }

  bool LiftHolds(const Vec3& pose, const Finger& f1, const Finger& f2) {
    const double tilt = std::abs(Wrap(Angle(NormalW(f1, pose)) - kPi / 2));
    if (tilt > c_.lift_tilt + 1e-12) return false;
    const double mu2 = c_.squeeze_free ? 0.0 : s_.mu_finger;
    // The hold as held and as the hold's give swings it when the ground lets go
    // (kHoldOvershoot).
    const Vec2 grasp = GraspW(f1, f2, pose);
    const double turn = HoldTurn(grasp, ToWorld(pose, s_.com_B), s_.mass * s_.gravity, s_.hold_stiffness);
    for (const Vec3& at : {pose, SwungPose(pose, turn)}) {
      const Contact under = FingerContact(f1, at, s_.mu_finger), other = FingerContact(f2, at, mu2);
      if (!Holds({under, other}, at)) return false;
      if (c_.squeeze_free) {
        for (const Contact& aside : LiftPushesAside(other)) {
          if (!Holds({under, aside}, at)) return false;
        }
      }
    }
    // The force bound as planned (GripForceNeeded, robustness.h, prices the plan so).
    const Contact under = FingerContact(f1, pose, s_.mu_finger), other = FingerContact(f2, pose, mu2);
    return GripWithin(under, other, s_.mu_finger, s_.mass, ToWorld(pose, s_.com_B), s_.gravity, s_.max_grip_force);
  }

  // Rotation (CCW, rad) about the pivot until the next vertex lands on the ground:
  // the smallest phi(d) = pi - atan2(max(d.y, 0), d.x) > 1e-12 over the vertices d
  // from the pivot, the first vertex with it landing.
  //
  // Computing atan2 for every vertex is the cost, so most are ruled out without it,
  // exactly: take a reference r above the pivot whose phi is surely > 1e-12 (d.x >= 0,
  // or d.y >= 1e-6 |d.x|), and a vertex i above the pivot (d.y > 0) with
  // cross(d_i, d_r) > 1e-9 |d_i|_1 |d_r|_1. Then the true angles differ by at least
  // asin(1e-9 - rounding) ~ 1e-9 rad, phi_i's true angle being the larger, while the
  // computed phi is within a few ulps of pi (~1e-15 rad) of its true angle: so
  // phi_i > phi_r >= the minimum, and i can neither be the minimum nor tie with it.
  // Every other vertex gets its phi as before, and the scan keeps the original
  // order and comparisons, so the result is the same to the last bit.
  double SwitchAngle(const Vec2& pivot_W, int* landing) const {
    double best = INFINITY;
    const std::vector<Vec2>& vertices = VerticesW(pose_);
    const int n = s_.polygon.size();
    // Vertex i from the pivot, and whether it is looked at (not the pivot, nor within
    // 1e-12 of it). |d| as rounded is at least |d.x| (1 - 2 eps), so no square root is
    // needed to know that it is not below 1e-12 when a coordinate is at least 2e-12.
    const auto from_pivot = [&](int i) { return Vec2(vertices[static_cast<std::size_t>(i)] - pivot_W); };
    const auto looked_at = [&](int i, const Vec2& d) {
      return i != pivot_ && (std::abs(d.x()) >= 2e-12 || std::abs(d.y()) >= 2e-12 || !(d.norm() < 1e-12));
    };
    int ref = -1;
    Vec2 d_ref = Vec2::Zero();
    bool prune = true;
    for (int i = 0; i < n; ++i) {
      const Vec2 d = from_pivot(i);
      if (!looked_at(i, d)) continue;
      if (!(std::abs(d.x()) < 1e150 && std::abs(d.y()) < 1e150)) prune = false;
      const bool surely_valid = d.y() > 0 && (d.x() >= 0 || d.y() >= 1e-6 * -d.x());
      if (surely_valid && (ref < 0 || Cross(d_ref, d) > 0)) {
        ref = i;
        d_ref = d;
      }
    }
    const auto phi_of = [](const Vec2& d) { return kPi - std::atan2(std::max(d.y(), 0.0), d.x()); };
    double phi_ref = 0.0;
    double norm1_ref = 0.0;
    if (prune && ref >= 0) {
      phi_ref = phi_of(d_ref);
      norm1_ref = std::abs(d_ref.x()) + std::abs(d_ref.y());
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
        if (ref >= 0 && d.y() > 0 &&
            Cross(d, d_ref) > 1e-9 * ((std::abs(d.x()) + std::abs(d.y())) * norm1_ref)) {
          continue;  // phi > phi_ref: see above
        }
        phi = phi_of(d);
      }
      if (phi > 1e-12 && phi < best) {
        best = phi;
        *landing = i;
      }
    }
    return best;
  }

  // Largest rotation about `center` that keeps every moving point within max_travel:
  // the object's origin and the fingers where the waypoints have them (an idle finger
  // standing off is farther from the pivot than its contact).
  double MaxIncrement(const Vec2& center) const {
    double radius = (pose_.head<2>() - center).norm();
    radius = std::max(radius, (FingerW(f1_, pose_) - center).norm());
    radius = std::max(radius, (FingerW(f2_, pose_) - center).norm());
    if (IdleStandsOff()) radius = std::max(radius, (IdleAt(holder_, turn_, pose_) - center).norm());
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
    for (int i = 0; i < poly.size(); ++i) {
      const Vec2 a = poly.vertex(i), d = poly.vertex(i + 1) - a;
      const double len = d.norm();
      // |a + t d - c| = r  ->  t^2 |d|^2 + 2 t d.(a - c) + |a - c|^2 - r^2 = 0
      const double qa = d.squaredNorm(), qb = 2 * d.dot(a - c), qc = (a - c).squaredNorm() - r * r;
      const double disc = qb * qb - 4 * qa * qc;
      if (disc < 0) continue;
      for (double sign : {-1.0, 1.0}) {
        const double t = (-qb + sign * std::sqrt(disc)) / (2 * qa);
        if (t < -1e-12 || t > 1 + 1e-12) continue;
        const Vec2 p = a + std::clamp(t, 0.0, 1.0) * d;
        double offset = Wrap(Angle(p - c) - start);
        if (std::abs(offset) < 1e-9) continue;  // finger 2 itself
        const double inset = ContactInset(len);
        const bool usable = t * len >= inset - 1e-12 && (1 - t) * len >= inset - 1e-12;
        hits.push_back(Hit{offset, Finger{p, i}, usable});
      }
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
    const int before = holder_;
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
      double old_lo = 0.0, old_hi = phi, new_lo = 0.0, new_hi = phi;  // bands [0, old_lo], [new_hi, phi]
      for (int it = 0; it < 50; ++it) {
        const double a = 0.5 * (old_lo + old_hi), b = 0.5 * (new_lo + new_hi);
        (old_holds(a) ? old_lo : old_hi) = a;
        (new_holds(b) ? new_hi : new_lo) = b;
      }
      const double mid = 0.5 * (old_lo + new_hi);
      const double off = std::min(old_lo, mid), on = std::max(new_hi, mid);
      if (off > 1e-9 && on - off < 1e-6 && old_holds(off) && new_holds(on)) {
        pose_ = at(off);
        Record(Phase::kTip);
        StandBack();
        if (on > off) {
          pose_ = at(on);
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
    const double done = holder_ == 0 && turn_ * landing.swing > 0 ? turn_ : 0.0;
    if (done == 0.0) StandBack();
    holder_ = -1;
    turn_ = 0.0;
    const Vec2 c = f1_.p_B;
    const double start = Angle(f2_.p_B - c) + done;
    const double swing = landing.swing - done;
    PlanStep regrasp = Step("regrasp");
    regrasp.about = "finger1";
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
    AddStep(Step("lift"));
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

  void AddStep(const PlanStep& step) { steps.push_back(step); }

  // --- the idle finger standing off while tipping (AnalyticPlannerOptions::tip_clearance)

  bool StandsOff() const { return c_.squeeze_free && s_.options.tip_clearance > 0; }

  // Ground and finger i (0 or 1) alone hold the object at `pose`: the margin, or -inf.
  double HolderMargin(int i, const Vec3& pose) {
    const Finger& f = i == 0 ? f1_ : f2_;
    return FingerBelowClearance(f, pose) ? -INFINITY : OneFingerMargin(f, pose);
  }

  // The gripper is turned about a holding finger: the other, idle, stands off its face.
  bool IdleStandsOff() const { return holder_ >= 0 && turn_ != 0.0; }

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

  // Turns the gripper about the holder from turn_ to `to` with the object still,
  // recording waypoints at most max_travel of finger travel apart.
  void TurnIdle(double to) {
    const double from = turn_;
    const int n = static_cast<int>(std::ceil(std::abs(to - from) * s_.delta / s_.options.max_travel));
    for (int k = 1; k <= n; ++k) {
      turn_ = k == n ? to : from + (to - from) * k / n;
      Record(Phase::kTip);
    }
    turn_ = to;
  }

  // After a tip waypoint: with both fingers on the object, the finger the object needs
  // least (the other holds it with the larger margin) stands off.
  // With `holder` >= 0, only that finger may hold.
  void StandOff(int holder = -1) {
    if (!StandsOff() || holder_ >= 0) return;
    const double m0 = holder == 1 ? -INFINITY : HolderMargin(0, pose_);
    const double m1 = holder == 0 ? -INFINITY : HolderMargin(1, pose_);
    if (!(std::max(m0, m1) >= -kMarginTol)) return;
    holder = m1 > m0 ? 1 : 0;
    if (const std::optional<double> turn = IdleTurn(holder, pose_)) {
      holder_ = holder;
      TurnIdle(*turn);
    }
  }

  // Both fingers back on the object, at the current pose.
  void StandBack() {
    if (holder_ < 0) return;
    TurnIdle(0.0);
    holder_ = -1;
  }

  // The standoff can go on to `next`: the holder still holds there alone and the idle
  // finger stays clear of the ground.
  bool StandoffHolds(const Vec3& next) {
    if (holder_ < 0) return true;
    return HolderMargin(holder_, next) >= -kMarginTol && IdleAt(holder_, turn_, next).y() >= s_.finger_radius;
  }

  void Record(Phase phase) {
    Waypoint w;
    w.step = static_cast<int>(steps.size()) - 1;
    w.object_pose = pose_;
    w.fingers = {FingerW(f1_, pose_), FingerW(f2_, pose_)};
    bool touching[2] = {phase != Phase::kReleased,
                        phase == Phase::kApproach || phase == Phase::kTip || phase == Phase::kSwingEnd ||
                            phase == Phase::kLift};
    if (phase == Phase::kTip && IdleStandsOff()) {
      w.fingers[static_cast<std::size_t>(1 - holder_)] = IdleAt(holder_, turn_, pose_);
      touching[1 - holder_] = false;
    }
    // Fail fast on a bare table: a gripper body in the ground dooms the run (every
    // plan is checked again in the real world when it is finished; with obstacles
    // only then, so that a reason names the obstacle in the way first).
    if (!ground_hit_ && !s_.obstacles) {
      // In the real world: with the CoM on the finger line the bar goes to the left of
      // finger 1 -> finger 2, which a mirror would flip.
      std::array<Vec2, 2> fingers = w.fingers;
      Vec2 com = ToWorld(pose_, s_.com_B);
      if (s_.mirrored) {
        for (Vec2& f : fingers) f.x() = -f.x();
        com.x() = -com.x();
      }
      if (BareGround().GripperBodyCollides(fingers, com, s_.finger_radius, s_.gripper_body)) {
        ground_hit_ = "the gripper body hits the ground at " + Num(pose_.z() * 180 / kPi) + " deg";
      }
    }
    if (phase != Phase::kLift) {
      for (const Contact& c : GroundContacts(pose_)) {
        w.contacts.push_back(PlanContact{"ground", c.p_W, c.n_W, c.mu});
      }
    }
    if (touching[0]) {
      w.contacts.push_back(PlanContact{"finger1", w.fingers[0], NormalW(f1_, pose_), s_.mu_finger});
    }
    if (touching[1]) {
      w.contacts.push_back(PlanContact{"finger2", w.fingers[1], NormalW(f2_, pose_), s_.mu_finger});
    }
    if (!waypoints.empty()) w.t = waypoints.back().t + NominalDuration(waypoints.back(), w);
    waypoints.push_back(w);
  }

  const Setup& s_;
  Vec3 pose_;
  int pivot_;
  Finger f1_, f2_;
  Criteria c_;
  int holder_ = -1;    // while tipping, the finger holding the object alone (0, 1); -1: both touch
  double turn_ = 0.0;  // the gripper's turn about holder_ that stands the other finger off, rad
  std::optional<std::string> ground_hit_;  // set by Record when the gripper body is in the ground
  // VerticesW's last answer and its pose.
  mutable std::vector<Vec2> vertices_W_;
  mutable Vec3 vertices_pose_ = Vec3::Zero();
  mutable bool vertices_cached_ = false;
};

// --- runs that cannot lift ----------------------------------------------------------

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
    const double tilt = Wrap(Angle(Rotate(start_.z(), s_.polygon.InwardNormal(f1.edge))) - kPi / 2);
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

// --- mirror images, for clockwise tipping -----------------------------------------

// Mirror x -> -x of a polygon, listed CCW again with vertex 0 kept first:
// mirrored vertex k is original vertex (n - k) % n.
int MirrorVertex(int k, int n) { return (n - k) % n; }
// Mirrored edge k runs from original vertex n-k to n-k-1: original edge (n - k - 1) mod n.
int MirrorEdge(int k, int n) { return ((n - k - 1) % n + n) % n; }
Vec2 MirrorX(const Vec2& p) { return Vec2(-p.x(), p.y()); }

std::vector<Vec2> MirrorPolygon(const std::vector<Vec2>& v) {
  const int n = static_cast<int>(v.size());
  std::vector<Vec2> out;
  for (int k = 0; k < n; ++k) out.push_back(MirrorX(v[static_cast<std::size_t>(MirrorVertex(k, n))]));
  return out;
}

// Maps a plan of the mirrored object back to the original (both maps are involutions).
void MirrorPlanBack(std::vector<PlanStep>& steps, std::vector<Waypoint>& waypoints, int n) {
  for (PlanStep& s : steps) {
    if (s.kind == "tip") {
      s.pivot = MirrorVertex(s.pivot, n);
      s.pole = MirrorX(s.pole);
      s.direction = s.direction == "ccw" ? "cw" : "ccw";
      s.type = s.type == "I" ? "II" : "I";
    } else if (s.kind == "regrasp") {
      s.from_edge = MirrorEdge(s.from_edge, n);
      s.to_edge = MirrorEdge(s.to_edge, n);
    }
  }
  for (Waypoint& w : waypoints) {
    w.object_pose = Vec3(-w.object_pose.x(), w.object_pose.y(), -w.object_pose.z());
    for (Vec2& f : w.fingers) f = MirrorX(f);
    for (PlanContact& c : w.contacts) {
      c.point = MirrorX(c.point);
      c.normal = MirrorX(c.normal);
    }
  }
}

// --- the resting start ------------------------------------------------------------

// Pose with hull edge (i -> j) on the ground, the object above it, CoM at x = start_x.
Vec3 RestingPose(const Polygon& poly, const Vec2& com_B, int i, int j, double start_x) {
  const double theta = -Angle(poly.vertex(j) - poly.vertex(i));
  Vec3 pose(0, 0, theta);
  const Vec2 a = ToWorld(pose, poly.vertex(i));
  const Vec2 c = ToWorld(pose, com_B);
  pose.x() = start_x - c.x();
  pose.y() = -a.y();
  return pose;
}

// Default resting edge: the stable one closest to the object's own "bottom" (an edge
// running along +x in the body frame), so objects start as they are drawn.
int ChooseRestEdge(const std::vector<RestingEdge>& edges, const Polygon& poly) {
  int best = edges.front().index;
  double best_cos = -2.0;
  for (const RestingEdge& e : edges) {
    const Vec2 d = (poly.vertex(e.end_vertex) - poly.vertex(e.index)).normalized();
    if (d.x() > best_cos + 1e-12) {
      best_cos = d.x();
      best = e.index;
    }
  }
  return best;
}

struct Attempt {
  std::vector<PlanStep> steps;
  std::vector<Waypoint> waypoints;
  double antipodal_margin = 0.0;
  int regrasps = 0;
  Criteria criteria;
  double friction_share = 0.0;  ///< GroundFrictionShare of the plan
  double grip_force = 0.0;      ///< GripForceNeeded of the plan, N (priced only where it decides)
};

// Needs no more of the ground's friction than quasistatic::kGroundFrictionShare.
bool FrictionRobust(const Attempt& a) { return a.friction_share <= kGroundFrictionShare; }

// The antipodal pair as found, and for two facing parallel edges the same pair slid
// along them (it stays antipodal): where the fingers sit along the faces decides the
// moment arm a finger has about the pivot, so several places are worth trying.
std::vector<std::pair<Finger, Finger>> GraspVariants(const Polygon& poly, const AntipodalPair& pair) {
  std::vector<std::pair<Finger, Finger>> out{{Finger{pair.point_a, pair.edge_a}, Finger{pair.point_b, pair.edge_b}}};
  const Vec2 da = poly.EdgeDirection(pair.edge_a), db = poly.EdgeDirection(pair.edge_b);
  if (std::abs(da.x() * db.y() - da.y() * db.x()) > 1e-12 || da.dot(db) > 0) return out;
  const double la = poly.EdgeLength(pair.edge_a), lb = poly.EdgeLength(pair.edge_b);
  const double ta = (pair.point_a - poly.vertex(pair.edge_a)).dot(da);
  const double tb = (pair.point_b - poly.vertex(pair.edge_b)).dot(db);
  const double ia = ContactInset(la), ib = ContactInset(lb);
  // Sliding by s along da moves point a to ta + s and point b to tb - s.
  const double s_min = std::max(ia - ta, tb - (lb - ib));
  const double s_max = std::min(la - ia - ta, tb - ib);
  if (!(s_max - s_min > 1e-6)) return out;
  for (const double f : {0.1, 0.9, 0.3, 0.7}) {
    const double s = s_min + f * (s_max - s_min);
    out.push_back({Finger{pair.point_a + s * da, pair.edge_a}, Finger{pair.point_b + s * da, pair.edge_b}});
  }
  return out;
}

// Between the two directions: squeeze-free first, then the lift deeper in the friction
// cone, then a plan that leaves the ground's friction a margin (FrictionRobust), or
// failing that the one that needs less of it, then the antipodal pair's margin, then
// fewer regrasps.
bool Preferred(const Attempt& a, const Attempt& b) {
  if (a.criteria.squeeze_free != b.criteria.squeeze_free) return a.criteria.squeeze_free;
  if (std::abs(a.criteria.lift_tilt - b.criteria.lift_tilt) > 1e-12) {
    return a.criteria.lift_tilt < b.criteria.lift_tilt;
  }
  if (FrictionRobust(a) != FrictionRobust(b)) return FrictionRobust(a);
  if (!FrictionRobust(a) && std::abs(a.friction_share - b.friction_share) > 1e-6) {
    return a.friction_share < b.friction_share;
  }
  if (std::abs(a.antipodal_margin - b.antipodal_margin) > 1e-12) return a.antipodal_margin > b.antipodal_margin;
  return a.regrasps < b.regrasps;
}

// Could a run with these criteria from a pair of this margin give an attempt that is
// Preferred over `best`? Preferred looks at the criteria, then the friction share,
// then the margin, and only then at the regrasps, fewer being better; so the answer is
// Preferred for the same criteria and margin with no need of friction and no regrasps
// at all. When it is no, every attempt of the run loses to `best` whatever the run
// does.
bool CouldBePreferred(const Criteria& criteria, double margin, const Attempt& best) {
  Attempt fewest_regrasps;
  fewest_regrasps.criteria = criteria;
  fewest_regrasps.antipodal_margin = margin;
  fewest_regrasps.regrasps = 0;
  fewest_regrasps.friction_share = 0.0;
  return Preferred(fewest_regrasps, best);
}

// Runs the CCW procedure on one (possibly mirrored) object; the first success in
// antipodal-margin order, or the reasons of the failures.
// `accept` judges a finished run (in the real, unmirrored world: verification and
// collisions) and returns why it is rejected, or nothing.
using AcceptFn = std::function<std::optional<std::string>(Attempt&)>;

// `pairs` is FindAntipodalPairs(setup.polygon, setup.delta, setup.mu_finger), found
// once per polygon by the caller.
//
// `to_beat`, when given, is the plan the other direction found from the same start;
// the caller keeps an attempt of this direction only if it is Preferred over that
// plan, and then uses neither this direction's failure reasons nor a losing attempt.
// So a run that cannot give a Preferred attempt (CouldBePreferred) is skipped: were
// it the first to succeed, its attempt would be dropped, and so would the attempt of
// any later run, the first success ending the search. The search then finds the same
// first Preferred attempt, or none, as without skipping; only `reason` differs, and it
// goes unused.
// Which equilibrium criteria a search uses (docs/planner.md): the squeeze-free ones,
// or the paper's own model.
enum class Model { kSqueezeFree, kPaper };

std::optional<Attempt> RunDirection(const Setup& setup, Model model, const std::vector<AntipodalPair>& pairs,
                                    int rest_i, int rest_j, double start_x, const AcceptFn& accept,
                                    const Attempt* to_beat, std::string* reason) {
  const Vec3 start = RestingPose(setup.polygon, setup.com_B, rest_i, rest_j, start_x);
  if (pairs.empty()) {
    *reason = "no antipodal contact pair at delta = " + Num(setup.delta) + " m with finger friction " +
              Num(setup.mu_finger);
    return std::nullopt;
  }
  // Lift first with finger 1's normal well inside its friction cone (half the cone's
  // angle), so the held object does not depend on the last bit of friction; only if
  // no grasp manages that, anywhere in the cone.
  // The paper's own model (Lemma 1), searched on its own (Model::kPaper): both fingers
  // with friction, which may rely on the fingers squeezing the object; such plans are
  // marked as not squeeze-free.
  const double alpha = std::atan(setup.mu_finger);
  std::string first_reason;
  bool first_collision = false;
  RollAhead roll(setup, start, rest_i, rest_j);
  // The extra passes and the slid variants are tried for the best few pairs only, so a
  // polygon with many pairs (a finely faceted outline) costs what one pass costs.
  constexpr std::size_t kPairsForExtras = 4;
  // Within a pass the first attempt wins if it leaves the ground's friction its margin.
  // If it does not, every attempt of the pass is made, and the one within the margin
  // that needs the least grip force between the fingers wins (the grasps higher up a
  // face need less friction to tip and more force to lift: docs/planner.md), or with
  // none within it, the one that needs the least friction.
  std::optional<Attempt> hungry, robust;
  const Vec2 com_real = setup.mirrored ? MirrorX(setup.com_B) : setup.com_B;  // where `accept` puts attempts
  for (const Criteria criteria : {Criteria{0.5 * alpha, true}, Criteria{alpha, true}, Criteria{alpha, false}}) {
    if (criteria.squeeze_free != (model == Model::kSqueezeFree)) continue;
    const bool full_pass = criteria.squeeze_free && criteria.lift_tilt == alpha;
    for (std::size_t rank = 0; rank < pairs.size(); ++rank) {
      if (!full_pass && rank >= kPairsForExtras) break;
      const AntipodalPair& pair = pairs[rank];
      if (to_beat != nullptr && !CouldBePreferred(criteria, pair.margin, *to_beat)) continue;
      std::vector<std::pair<Finger, Finger>> grasps = GraspVariants(setup.polygon, pair);
      if (rank >= kPairsForExtras) grasps.resize(1);
      for (const std::pair<Finger, Finger>& grasp : grasps) {
        for (int assign = 0; assign < 2; ++assign) {
          const Finger& a = assign == 0 ? grasp.first : grasp.second;
          const Finger& b = assign == 0 ? grasp.second : grasp.first;
          // A run known to fail is skipped once its failure could not change the reason
          // reported (the first failure and the first collision are in) or no reason is
          // reported at all (`to_beat`).
          const bool reason_settled = to_beat != nullptr || (!first_reason.empty() && first_collision);
          if (reason_settled && roll.FingerOneGroundedBeforeCone(a, criteria.lift_tilt)) continue;
          Procedure run(setup, start, rest_i, a, b, criteria);
          std::optional<std::string> failure = run.Run();
          if (!failure) {
            Attempt attempt{run.steps, run.waypoints, pair.margin, run.regrasps, criteria};
            failure = accept(attempt);
            if (!failure) {
              // `accept` has put the attempt back in the real (unmirrored) world.
              attempt.friction_share = GroundFrictionShare(attempt.waypoints, com_real, setup.mass, setup.gravity);
              if (!FrictionRobust(attempt)) {
                if (!hungry || attempt.friction_share < hungry->friction_share) hungry = std::move(attempt);
                continue;
              }
              if (!hungry && !robust) return attempt;  // the first attempt of the pass
              attempt.grip_force = GripForceNeeded(attempt.waypoints, com_real, setup.mass, setup.gravity);
              if (!robust || attempt.grip_force < robust->grip_force - 1e-9) robust = std::move(attempt);
              continue;
            }
          }
          // The first failure, and the first collision: an obstacle in the way is
          // what a user most needs to hear about.
          const std::string why =
              *failure + " (edges " + std::to_string(a.edge) + " and " + std::to_string(b.edge) + ")";
          const bool collision = failure->find("hits") != std::string::npos;
          if (first_reason.empty()) {
            first_reason = why;
          } else if (collision && !first_collision) {
            first_reason += "; also " + why;
          }
          first_collision = first_collision || collision;
        }
      }
    }
    // The pass is over; a later pass runs only when this one found nothing.
    if (robust) return robust;
    if (hungry) return hungry;
  }
  *reason = first_reason;
  return std::nullopt;
}

}  // namespace

Plan PlanAnalytic(const PlanningProblem& problem, const AnalyticPlannerOptions& options,
                  AnalyticPlanInfo* info) {
  const auto clock_start = std::chrono::steady_clock::now();
  ValidateProblem(problem);
  const ObjectModel& object = problem.object;
  const Polygon& poly = object.polygon;
  const int n = poly.size();

  Plan plan = PlanSkeleton(problem, "analytic", 0);

  const std::vector<RestingEdge> resting = StableRestingEdges(poly, object.com);
  if (resting.empty()) ThrowInvalidData(object.name + ": the object has no stable resting edge");
  // The start: the given rest edge, or else the object's own bottom first and then,
  // if nothing works from there, the other stable edges (most stable first).
  std::vector<RestingEdge> starts;
  if (problem.rest_edge >= 0) {
    const auto it = std::find_if(resting.begin(), resting.end(),
                                 [&](const RestingEdge& e) { return e.index == problem.rest_edge; });
    if (it == resting.end()) {
      ThrowInvalidData("rest edge " + std::to_string(problem.rest_edge) + " is not a stable resting edge of " +
                       object.name);
    }
    starts.push_back(*it);
  } else {
    const int bottom = ChooseRestEdge(resting, poly);
    for (const RestingEdge& e : resting) {
      if (e.index == bottom) starts.insert(starts.begin(), e);
    }
    std::vector<RestingEdge> others;
    for (const RestingEdge& e : resting) {
      if (e.index != bottom) others.push_back(e);
    }
    std::stable_sort(others.begin(), others.end(),
                     [](const RestingEdge& a, const RestingEdge& b) { return a.margin > b.margin; });
    starts.insert(starts.end(), others.begin(), others.end());
    // Each start costs a whole search, and a finely faceted outline (a 128-gon) has as
    // many nearly equal stable edges as facets: a problem infeasible from all of them
    // took 7.5 s. Every bundled and test object has at most 8 stable edges.
    constexpr std::size_t kMaxStarts = 8;
    if (starts.size() > kMaxStarts) starts.resize(kMaxStarts);
  }

  std::optional<Attempt> best;
  std::string reasons;
  // The pairs of the object and, when clockwise tipping is tried, of its mirror image:
  // the same for every start, so found once.
  const std::vector<AntipodalPair> pairs = FindAntipodalPairs(poly, problem.gripper.delta, problem.mu_finger);
  std::optional<Polygon> mirrored;
  std::optional<std::vector<AntipodalPair>> mirrored_pairs;
  if (pairs.empty()) {
    starts.clear();  // the same answer from every start
    reasons = "no antipodal contact pair at delta = " + Num(problem.gripper.delta) + " m with finger friction " +
              Num(problem.mu_finger);
  }
  const CollisionWorld world(problem.scene);
  const bool has_obstacles = world.obstacle_count() > 0;
  const double start_x = problem.scene.start_x;
  if (has_obstacles) {
    std::vector<RestingEdge> clear;
    for (std::size_t s = 0; s < starts.size(); ++s) {
      std::vector<Vec2> at_start;
      const Vec3 pose = RestingPose(poly, object.com, starts[s].index, starts[s].end_vertex, start_x);
      for (const Vec2& v : poly.vertices()) at_start.push_back(ToWorld(pose, v));
      if (s == 0) {
        ValidateSceneStart(problem.scene, Polygon(at_start));  // the object as placed: bad input
      } else if (world.ObjectCollides(poly, pose)) {
        continue;  // another way to lie there is not available
      }
      clear.push_back(starts[s]);
    }
    starts = clear;
  }

  // Both tipping directions from one start, with these options and criteria; keeps the
  // Preferred attempt in `best` (and its steps in `plan`). False when none succeeds,
  // with the reasons in `why`.
  auto search = [&](const RestingEdge& rest, const AnalyticPlannerOptions& opts, Model model, std::string* why) {
    bool found = false;
    for (int dir = 0; dir < 2; ++dir) {
      const bool cw = dir == 1;
      if ((cw && !opts.try_cw) || (!cw && !opts.try_ccw)) continue;
      if (cw && !mirrored) mirrored.emplace(MirrorPolygon(poly.vertices()));
      const Polygon& mirrored_or_not = cw ? *mirrored : poly;
      const Vec2 com_B = cw ? MirrorX(object.com) : object.com;
      // The mirrored hull edge i -> j runs from mirror(j) to mirror(i).
      const int rest_i = cw ? MirrorVertex(rest.end_vertex, n) : rest.index;
      const int rest_j = cw ? MirrorVertex(rest.index, n) : rest.end_vertex;
      const Setup setup{mirrored_or_not, com_B, object.mass, problem.gravity, problem.gripper.delta,
                        problem.gripper.finger_radius, problem.mu_ground, problem.mu_finger,
                        problem.gripper.max_grip_force, problem.gripper.hold_stiffness, opts,
                        problem.gripper_body, cw, has_obstacles};
      if (cw && !mirrored_pairs) {
        mirrored_pairs = FindAntipodalPairs(setup.polygon, setup.delta, setup.mu_finger);
      }
      const std::vector<AntipodalPair>& direction_pairs = cw ? *mirrored_pairs : pairs;
      Plan candidate = plan;
      const AcceptFn accept = [&](Attempt& attempt) -> std::optional<std::string> {
        if (cw) MirrorPlanBack(attempt.steps, attempt.waypoints, n);
        candidate.steps = attempt.steps;
        candidate.waypoints = attempt.waypoints;
        if (problem.task == "place") ReverseIntoPlace(candidate);
        SlowStopsNearBalance(&candidate);
        const VerifyReport report = VerifyPlan(candidate);
        if (!report.valid) return "plan failed verification: " + report.violation;
        // Collisions with the obstacles, and of the gripper's bar and shafts with the
        // ground (also on a bare table).
        const std::string hit = world.FirstCollision(candidate, problem.gripper_body);
        if (!hit.empty()) return hit;
        return std::nullopt;
      };
      std::string reason;
      const std::optional<Attempt> attempt =
          RunDirection(setup, model, direction_pairs, rest_i, rest_j, cw ? -start_x : start_x, accept,
                       best ? &*best : nullptr, &reason);
      if (!attempt) {
        *why += std::string(why->empty() ? "" : "; ") + (cw ? "cw: " : "ccw: ") + reason;
        continue;
      }
      if (!best || Preferred(*attempt, *best)) {
        best = attempt;
        plan.steps = candidate.steps;
        plan.waypoints = candidate.waypoints;
      }
      found = true;
    }
    return found;
  };

  // Squeeze-free, start by start (the object's bottom first). The idle finger's
  // standoff is preferred, not required: where no squeeze-free plan from a start stands
  // it off (the hexagonal prisms of tests/data), one with both fingers on the object
  // while it tips is tried from that start before the next start.
  AnalyticPlannerOptions touching = options;
  touching.tip_clearance = 0.0;
  for (const RestingEdge& rest : starts) {
    std::string rest_reasons, unused;
    if (search(rest, options, Model::kSqueezeFree, &rest_reasons)) break;
    if (options.tip_clearance > 0 && search(rest, touching, Model::kSqueezeFree, &unused)) break;
    reasons += std::string(reasons.empty() ? "" : " | ") + "resting on edge " + std::to_string(rest.index) +
               ": " + rest_reasons;
  }
  // Only then, and only when allowed, the paper's model, which may rest on squeezing.
  if (!best && options.allow_squeeze) {
    for (const RestingEdge& rest : starts) {
      std::string unused;
      if (search(rest, options, Model::kPaper, &unused)) break;
    }
  }
  if (info != nullptr && best) {
    *info = AnalyticPlanInfo{best->criteria.squeeze_free, best->criteria.lift_tilt, best->antipodal_margin,
                             best->regrasps};
  }
  if (!best) {
    plan.status = "infeasible";
    plan.reason = reasons;
    plan.steps.clear();
    plan.waypoints.clear();
  }
  plan.planning_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return plan;
}

}  // namespace tippick
