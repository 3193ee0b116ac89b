#pragma once
// Certification of quasistatic states that both planners share: the ground and one
// finger holding the object, and the hand-over between two such holds. Private to
// src/planning.

#include <functional>
#include <optional>
#include <vector>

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

}  // namespace tippick::quasistatic
