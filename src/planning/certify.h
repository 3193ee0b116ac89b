#pragma once
// Certification of quasistatic states that both planners share: the ground and one
// finger holding the object, and the hand-over between two such holds. Private to
// src/planning.

#include <functional>
#include <optional>
#include <vector>

#include "tippick/geometry/polygon.h"
#include "tippick/mechanics/contact.h"
#include "tippick/types.h"

namespace tippick::quasistatic {

/// On one ground vertex, the finger's push turns the object about it the way gravity
/// does (the CoM more than kBalance off the vertex's vertical): the friction the
/// finger could pull with may balance it on paper, but falling, the object moves off
/// the finger, which cannot pull it back (docs/planner.md, "Holds the search must not
/// use"). False on more or fewer than one ground contact.
bool PushesWithGravity(const std::vector<Contact>& ground, const Contact& finger, const Vec2& com_W);

/// The equilibrium margin (m, CheckEquilibrium) of the ground contacts and one finger
/// holding the object of `mass` with its CoM at com_W under gravity g; -infinity when
/// the finger pushes with gravity (PushesWithGravity).
double OneFingerMargin(const std::vector<Contact>& ground, const Contact& finger, double mass, const Vec2& com_W,
                       double g);

/// While the object tips with both fingers on it, the finger that goes on holding it
/// while the other stands off (0: finger 1, 1: finger 2): the one whose hold with the
/// ground alone has the larger margin (m), finger 1 on a tie; none when neither holds.
std::optional<int> StandoffHolder(double margin1, double margin2);

/// Where one hold hands over to the other within a turn: the holder lets go at turn
/// `off` and the other takes over at `on` (rad, from the turn's start).
struct Handover {
  double off = 0.0;
  double on = 0.0;
};

/// The hand-over within a turn of `turn` rad (signed) from a pose where `old_holds`
/// (the holder alone, margin > 0) but not the other: each band, [0, a] where the old
/// hold holds and [b, turn] where the new one does, is found by 50 bisections; where
/// the bands overlap, the two switch in the overlap's middle with the object still,
/// and where they only meet (a box at its balance, both margins 0) the object turns
/// across the meeting point with both fingers on it, by less than 1 urad. None when
/// the switch would be at the turn's start (within 1 nrad) or the bands are farther
/// apart, or when the holds do not hold at the switch.
std::optional<Handover> FindHandover(const std::function<bool(double)>& old_holds,
                                     const std::function<bool(double)>& new_holds, double turn);

/// A finger on the object's face: body point, the face (edge) and how far along the
/// face from its first vertex it sits, m.
struct FaceContact {
  Vec2 p_B = Vec2::Zero();
  int edge = 0;
  double along = 0.0;
};

/// What a lift's hold depends on besides the fingers.
struct HoldModel {
  const Polygon* polygon = nullptr;
  Vec2 com_B = Vec2::Zero();
  double mass = 0.0, gravity = 0.0;
  double delta = 0.0;                ///< finger distance, m
  double mu_finger = 0.0;
  double hold_stiffness = INFINITY;  ///< N m/rad (GripperSpec::hold_stiffness)
  double max_grip_force = INFINITY;  ///< N (GripperSpec::max_grip_force)
};

/// The certifying margin (m) of a lift at `pose` held by `under`, the finger under the
/// object (friction mu_finger), and `other` (a plain push when squeeze_free, else with
/// friction too); -infinity when a condition fails. The conditions: the hold's give
/// (HoldTurn) turns the object about the grasp, sliding each finger along its face by
/// up to half delta times the turn, which must leave both ContactInset from their
/// faces' ends; under's normal is within max_tilt (rad) of the vertical as held (and,
/// with tilt_as_turned, as turned); the gentlest distribution needs at most max_grip_force (GripWithin); and
/// the fingers hold the object as held and as swung by kHoldOvershoot times the turn
/// (SwungPose), squeeze-free also with the push kContactPlacement to either side
/// (LiftPushesAside). The margin is the smaller of the two holds'.
///
/// The OMPL search's lifts hold the tilt also as turned: it takes the first lift it
/// meets, often at the cone's edge. The analytic procedure lifts where finger 1's
/// normal first reaches its criteria's tilt (half the cone, then the whole), and
/// holding it as turned too makes it tip on: of the 36 golden analytic plans it
/// changed 30 and left the bottle brush (51 mm) without a plan (docs/decisions.md).
double LiftHoldMargin(const HoldModel& model, const Vec3& pose, const FaceContact& under, const FaceContact& other,
                      double max_tilt, bool squeeze_free, bool tilt_as_turned);

}  // namespace tippick::quasistatic
