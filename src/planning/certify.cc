#include "planning/certify.h"

#include <algorithm>
#include <cmath>

#include "planning/quasistatic.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/equilibrium.h"
#include "tippick/planning/plan.h"
#include "tippick/planning/problem.h"

namespace tippick::quasistatic {

bool PushesWithGravity(const std::vector<Contact>& ground, const Contact& finger, const Vec2& com_W) {
  constexpr double kBalance = 1e-4;  // m
  if (ground.size() != 1) return false;
  const Vec2& pivot = ground[0].p_W;
  const double lean = com_W.x() - pivot.x();  // gravity turns the object by -sign(lean)
  const double push = Cross(finger.p_W - pivot, finger.n_W);
  return std::abs(lean) > kBalance && push * -lean > 0;
}

double OneFingerMargin(const std::vector<Contact>& ground, const Contact& finger, double mass, const Vec2& com_W,
                       double g) {
  if (PushesWithGravity(ground, finger, com_W)) return -INFINITY;
  std::vector<Contact> contacts = ground;
  contacts.push_back(finger);
  return CheckEquilibrium(contacts, mass, com_W, g).margin;
}

std::optional<int> StandoffHolder(double margin1, double margin2) {
  if (!(std::max(margin1, margin2) >= -kMarginTol)) return std::nullopt;
  return margin2 > margin1 ? 1 : 0;
}

std::optional<Handover> FindHandover(const std::function<bool(double)>& old_holds,
                                     const std::function<bool(double)>& new_holds, double turn) {
  double old_lo = 0.0, old_hi = turn, new_lo = 0.0, new_hi = turn;  // bands [0, old_lo], [new_hi, turn]
  for (int it = 0; it < 50; ++it) {
    const double a = 0.5 * (old_lo + old_hi), b = 0.5 * (new_lo + new_hi);
    (old_holds(a) ? old_lo : old_hi) = a;
    (new_holds(b) ? new_hi : new_lo) = b;
  }
  const double mid = 0.5 * (old_lo + new_hi);
  // The switch: off no farther into the turn than the old band's end or the middle,
  // on no nearer than the new band's start or the middle.
  const double off = std::abs(old_lo) < std::abs(mid) ? old_lo : mid;
  const double on = std::abs(new_hi) > std::abs(mid) ? new_hi : mid;
  if (std::abs(off) > 1e-9 && std::abs(on - off) < 1e-6 && old_holds(off) && new_holds(on)) return Handover{off, on};
  return std::nullopt;
}

namespace {

Contact At(const HoldModel& m, const FaceContact& f, const Vec3& pose, double mu) {
  return Contact{ToWorld(pose, f.p_B), Rotate(pose.z(), m.polygon->InwardNormal(f.edge)), mu};
}

double Tilt(const HoldModel& m, const FaceContact& f, const Vec3& pose) {
  return std::abs(Wrap(Angle(Rotate(pose.z(), m.polygon->InwardNormal(f.edge))) - kPi / 2));
}

bool OnFaceAfter(const HoldModel& m, const FaceContact& f, double slide) {
  const double len = m.polygon->EdgeLength(f.edge);
  const double keep = ContactInset(len) + slide - kRoundoff;
  return f.along >= keep && len - f.along >= keep;
}

}  // namespace

double LiftHoldMargin(const HoldModel& m, const Vec3& pose, const FaceContact& under, const FaceContact& other,
                      double max_tilt, bool squeeze_free, bool tilt_as_turned) {
  const Vec2 grasp = 0.5 * (ToWorld(pose, under.p_B) + ToWorld(pose, other.p_B));
  const Vec2 com_W = ToWorld(pose, m.com_B);
  const double turn = HoldTurn(grasp, com_W, m.mass * m.gravity, m.hold_stiffness);
  const double slide = std::abs(turn) * 0.5 * m.delta;
  if (!OnFaceAfter(m, under, slide) || !OnFaceAfter(m, other, slide)) return -INFINITY;
  const Vec3 turned(pose.x(), pose.y(), pose.z() + turn);
  if (Tilt(m, under, pose) > max_tilt || (tilt_as_turned && Tilt(m, under, turned) > max_tilt)) return -INFINITY;
  const double mu_other = squeeze_free ? 0.0 : m.mu_finger;
  // The force bound as planned (GripForceNeeded, robustness.h, prices the plan so).
  if (!GripWithin(At(m, under, pose, m.mu_finger), At(m, other, pose, mu_other), m.mu_finger, m.mass, com_W, m.gravity,
                  m.max_grip_force)) {
    return -INFINITY;
  }
  // The hold must hold as planned and as the hold's give turns it (a hold that the
  // fingers' pushes alone carry, CoM between them, tips off one finger when the turn
  // carries the CoM past it). The ground lets go of the object at once, so the turn
  // swings to up to kHoldOvershoot times its static value.
  double margin = INFINITY;
  for (const Vec3& at : {pose, SwungPose(pose, turn)}) {
    const Contact c_under = At(m, under, at, m.mu_finger), c_other = At(m, other, at, mu_other);
    const Vec2 com_at = ToWorld(at, m.com_B);
    if (squeeze_free) {
      // The push must hold with its contact a little to either side (quasistatic.h).
      for (const Contact& aside : LiftPushesAside(c_other)) {
        if (CheckEquilibrium({c_under, aside}, m.mass, com_at, m.gravity).margin < -kMarginTol) margin = -INFINITY;
      }
    }
    margin = std::min(margin, CheckEquilibrium({c_under, c_other}, m.mass, com_at, m.gravity).margin);
  }
  return margin;
}

}  // namespace tippick::quasistatic
