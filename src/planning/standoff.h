#pragma once
// The idle finger standing off while the object tips (AnalyticPlannerOptions::
// tip_clearance, hybrid::ModelOptions::tip_clearance): the geometry both planners
// share. While the ground and one finger (the holder) hold the object, the gripper
// turns about the holder until the other finger is a small clearance off its face,
// so that two fingers at a fixed distance never overconstrain the turning object
// (docs/simulation.md, "the chord wedge"). Private to src/planning.

#include <optional>

#include "tippick/geometry/polygon.h"
#include "tippick/types.h"

namespace tippick::quasistatic {

/// Where the idle finger stands when the gripper is turned by `turn` (rad, CCW)
/// about the holder, world frame.
Vec2 IdleAt(const Vec2& holder_W, const Vec2& idle_W, double turn);

/// The gripper's turn about the holder, away from the object, that puts the idle
/// finger `clearance` off the object (to 1.05 clearances; the smallest such turn up
/// to 10 degrees, found on a 0.025 degree grid and bisected), or else as far off as
/// such a turn gets it, if that is at least a quarter clearance (parallel faces less
/// than a clearance narrower than delta: the finger line then ends on their normal).
/// Nothing when the finger line is within 3 degrees of the idle face's normal
/// (turning barely moves the finger off), or the finger would come within
/// `finger_radius` of the ground, or the turn slides the idle finger along its face
/// to within ContactInset of the face's ends (the finger would come back onto the
/// object across the corner, not onto its face: docs/planner.md, "Holds the search
/// must not use"). Fingers in the body frame of the object at `pose`; `idle_edge` is
/// the idle finger's face.
std::optional<double> IdleTurn(const Polygon& polygon, const Vec3& pose, const Vec2& holder_B, const Vec2& idle_B,
                               int idle_edge, double delta, double clearance, double finger_radius);

}  // namespace tippick::quasistatic
