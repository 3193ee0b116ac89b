#pragma once
/// How much of what the world offers a plan uses: figures that rank plans which all
/// verify, by how much noise they should take.

#include <vector>

#include "tippick/planning/plan.h"

namespace tippick {

/// The largest share of the ground's friction that the plan's waypoints need.
///
/// At each waypoint where the object touches the ground and at least one finger, the
/// least scale k in [0, 1] of the ground contacts' friction at which the ground and
/// ONE of the listed fingers still hold the object (the plan format's rule 4 with
/// that finger alone; found by bisection to 1e-6, equilibrium being monotone in k).
/// 1 where even the full friction needs more than one finger; 0 for a plan without
/// such waypoints. A plan with a share s still holds while the real ground friction
/// is at least s times the planned one (the CoM and contacts as planned). Throws
/// InputError(kInvalidData) where CheckEquilibrium does.
double GroundFrictionShare(const std::vector<Waypoint>& waypoints, const Vec2& com_B, double mass,
                           double gravity);

/// The same for a whole plan (its own CoM, mass and gravity).
double GroundFrictionShare(const Plan& plan);

/// The largest total normal force (N) the fingers need between them at the waypoints
/// where they alone hold the object (no ground contact, two finger contacts): the
/// gentlest distribution with both fingers' friction (MinimumNormalForce, as for
/// `GripperSpec::max_grip_force`). 0 for a plan without such waypoints. A cantilever,
/// the fingers close together with the CoM far beyond them, needs many times the
/// weight.
double GripForceNeeded(const std::vector<Waypoint>& waypoints, const Vec2& com_B, double mass, double gravity);

}  // namespace tippick
