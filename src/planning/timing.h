#pragma once
// Waypoint times at the nominal speeds, which both planners record their waypoints
// with (SlowStopsNearBalance, plan.h, then slows some tips). Private to src/planning.

#include "tippick/planning/plan.h"

namespace tippick::quasistatic {

/// The time from `from` to `to` at the nominal speeds (kAngularSpeed for the object's
/// turn, kLinearSpeed for the object's and each finger's travel), s; at least
/// kContactChangeTime when a finger comes onto the object or leaves it.
double NominalDuration(const Waypoint& from, const Waypoint& to);

}  // namespace tippick::quasistatic
