#pragma once
// Internal to the replay (physics.cc): the fingers' paths along a plan.

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "tippick/geometry/polygon.h"
#include "tippick/planning/plan.h"
#include "tippick/types.h"

namespace tippick {

/// Adds a finger's turn about the other finger from waypoint `from` on to `turns` (one
/// per waypoint): it holds while the finger (`name`) stays on that contact, fades out over
/// the stretch after where it touches nothing (its next swing), and is gone from its next
/// landing on, the plan's own landing; kept to the end if it never lands again.
void AddTurn(const Plan& plan, Body name, std::size_t from, double turn, std::vector<double>& turns);

/// Away from the object for a point p_B (body frame) outside it: the unit direction from
/// the nearest boundary point to p_B, or, within `on_boundary` of the boundary, the
/// outward normal of the face it is on. Nothing for a point `within` or farther off,
/// nor for NaN.
std::optional<Vec2> AwayFrom(const Polygon& polygon, const Vec2& p_B, double on_boundary,
                             double within = INFINITY);

/// Finger centres at each waypoint: each finger's surface on its contact point, or the
/// plan's gap off the object for a finger standing just off it; the radius displacement
/// blended over the stretches where the finger is away from the object; a swing's moving
/// centre turned about the staying one. Both fingers are moved by `offset`, and finger 2
/// is turned by `turn` about finger 1 (GuardedApproach).
std::vector<std::array<Vec2, 2>> FingerCentres(const Plan& plan, const Vec2& offset, double clearance,
                                               double turn);

}  // namespace tippick
