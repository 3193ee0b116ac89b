#pragma once
// What the analytic planner and the hybrid model of the OMPL search share: the
// tolerances that decide contact and equilibrium, the nominal speeds that time
// waypoints, and two angle helpers. Private to src/planning.

#include <array>
#include <cmath>
#include <vector>

#include "tippick/mechanics/grip_force.h"
#include "tippick/types.h"

namespace tippick::quasistatic {

inline constexpr double kOnGround = 1e-9;     // m: a vertex this close to y = 0 touches
/// m or rad: a length or an angle this small is rounding, not geometry (a few hundred
/// ulps of the metre-sized coordinates the planners work in). Comparisons that must not
/// flip on rounding allow it.
inline constexpr double kRoundoff = 1e-12;
inline constexpr double kMarginTol = 1e-9;    // m: equilibrium margin that still counts
inline constexpr double kAngularSpeed = 0.5;  // rad/s, nominal, for waypoint times
inline constexpr double kLinearSpeed = 0.02;  // m/s, nominal, for waypoint times

/// The least time of an interval in which a finger comes onto the object or leaves it,
/// s. A landing whose last interval is short comes in at the swing's full speed, and a
/// compliant gripper's finger strikes the object with its mount's momentum (the water
/// bottle's finger 1: 1.15 N, turning the bottle 0.33 deg towards its balance). Leaving
/// gets the same least time, so that a place, a pick reversed, lands as slowly
/// (docs/planner.md, "Contacts made and broken slowly").
inline constexpr double kContactChangeTime = 0.05;

/// The share of the ground's friction a plan should need at most
/// (GroundFrictionShare). Real friction is known to +-20 % (the paper's noise model),
/// so a plan that needs more than 0.8 of it fails on some surfaces; the rest of the
/// margin is for the CoM and the contacts being off, which move the need too. Measured
/// on the Table I plans (docs/planner.md): those needing up to 0.55 never slid at the
/// pivot in 30 noisy trials, the one at 0.60 slid in 3, those at 0.76-0.97 in 6-10.
inline constexpr double kGroundFrictionShare = 0.5;

/// The share of the ground's friction a regrasp's hold (the ground and the finger
/// that stays) may need at most: real friction is known to +-20 % (the paper's noise
/// model). A regrasp holds the object on one finger for seconds while that finger
/// turns against its face and the other lands; replays of regrasps that needed 0.94 to
/// 0.99 of it dropped the object or slid at the pivot (docs/planner.md, "Holds the
/// search must not use"). Tips are not held to it: they pass through such states.
inline constexpr double kRegraspFrictionShare = 0.8;

/// The contacts with their friction coefficients scaled by `share`.
inline std::vector<Contact> FrictionScaled(std::vector<Contact> contacts, double share) {
  for (Contact& c : contacts) c.mu *= share;
  return contacts;
}

/// The angle in (-pi, pi].
inline double Wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

/// Direction of v, rad.
inline double Angle(const Vec2& v) { return std::atan2(v.y(), v.x()); }

/// m: how far a finger's real contact may be from its planned one along the face (the
/// outline and the arm are known no better). A lift that the under finger's friction
/// and the other finger's plain push hold counts only with the push this far to either
/// side as well (LiftPushesAside). Without it, two fingers exactly across parallel
/// faces (delta equal to the width) pass: their planned points are 0.2-0.5 nm apart
/// along the face, a lever that only a force of 1e8-1e9 N could use; in truth the
/// object then hangs on the fingers squeezing it.
inline constexpr double kContactPlacement = 1e-4;

/// `other` with its point moved kContactPlacement along its face, each way.
inline std::array<Contact, 2> LiftPushesAside(const Contact& other) {
  const Vec2 along(-other.n_W.y(), other.n_W.x());
  std::array<Contact, 2> out{other, other};
  out[0].p_W += kContactPlacement * along;
  out[1].p_W -= kContactPlacement * along;
  return out;
}

/// How far the hold's give (HoldTurn) may swing the lifted object, as a multiple of
/// its static turn: the ground lets go at once, and a load put on an undamped spring
/// at once deflects it to twice its static deflection.
inline constexpr double kHoldOvershoot = 2.0;

/// `pose` turned by kHoldOvershoot times the hold's static turn `turn` (rad): where a
/// lift's hold must still hold. (The turn is about the grasp; equilibrium does not
/// depend on where the turned object is, so the pose turns about its own origin.)
inline Vec3 SwungPose(const Vec3& pose, double turn) {
  return Vec3(pose.x(), pose.y(), pose.z() + kHoldOvershoot * turn);
}

/// The lift's force bound (GripperSpec::max_grip_force): the gentlest distribution
/// holding the object on the two fingers, both with friction mu_finger, needs at most
/// max_force of normal force between them. True at once for max_force = +infinity.
inline bool GripWithin(const Contact& under, const Contact& other, double mu_finger, double mass,
                       const Vec2& com_W, double g, double max_force) {
  if (std::isinf(max_force)) return true;
  Contact a = under, b = other;
  a.mu = b.mu = mu_finger;
  return MinimumNormalForce({a, b}, {true, true}, mass, com_W, g) <= max_force;
}

}  // namespace tippick::quasistatic
