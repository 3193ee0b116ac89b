#pragma once
/// The defaults every planner, the replay and the command line share, each named once
/// with its unit and its reason. Options structs and flags take their defaults from
/// here.

#include "tippick/types.h"

namespace tippick::defaults {

/// Ground friction where neither the command line nor the object file gives one: about
/// that of a wooden or laminated table top (data/surfaces.yaml lists measured ones).
inline constexpr double kGroundFriction = 0.6;

/// Finger friction where neither the command line nor the object file gives one:
/// rigid plastic or metal fingertips on the paper's objects.
inline constexpr double kFingerFriction = 0.5;

/// Finger radius, m: the paper's fingers are rods about 8 mm across; a finger keeps at
/// least its radius above the ground.
inline constexpr double kFingerRadius = 0.004;

/// How high a lift takes the object, m: its lowest vertex this far above the ground,
/// also with the object turned in the hold (LiftRise).
inline constexpr double kLiftHeight = 0.020;

/// While tipping, how far the finger the object does not need stands off its face, m:
/// two fingers at a fixed distance on a turning object overconstrain it, and a rigid
/// pair on a chord of parallel faces wedges it (docs/simulation.md, "The chord wedge").
inline constexpr double kTipClearance = 0.0002;

/// The most a waypoint moves the object or a finger from the last, m, and turns the
/// object, rad (one degree): dense enough that straight-line interpolation between
/// waypoints stays within the plan format's rule 5 (3 mm, 3 degrees) with room.
inline constexpr double kMaxTravel = 0.002;
inline constexpr double kMaxRotation = kPi / 180;

}  // namespace tippick::defaults
