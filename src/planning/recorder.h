#pragma once
// The record both planners write a plan into as they go: its steps, its waypoints
// (each timed from the last at the nominal speeds, NominalDuration), and while the
// object tips the idle finger standing off (standoff.h): which finger holds the object
// alone and how far the gripper is turned about it. Private to src/planning.

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "tippick/mechanics/contact.h"
#include "tippick/planning/plan.h"

namespace tippick::quasistatic {

class Recorder {
 public:
  std::vector<PlanStep> steps;
  std::vector<Waypoint> waypoints;
  /// While tipping: the finger holding the object alone while the other stands off
  /// (0: finger 1, 1: finger 2), -1 with both on it; and the gripper's turn about the
  /// holder that stands the other off, rad.
  int holder = -1;
  double turn = 0.0;

  void AddStep(const PlanStep& step) { steps.push_back(step); }

  /// The idle finger stands off: a holder is set and the gripper turned about it.
  bool IdleStandsOff() const { return holder >= 0 && turn != 0.0; }

  /// Records a waypoint of the current step: the object at `pose`, the fingers at
  /// fingers_W, the `ground` contacts (none once lifted), and a contact for each
  /// finger with an inward normal given (world frame) at its position with friction
  /// mu_finger. Its time is the last waypoint's plus NominalDuration.
  void Record(const Vec3& pose, const std::array<Vec2, 2>& fingers_W,
              const std::array<std::optional<Vec2>, 2>& normals_W, const std::vector<Contact>& ground,
              double mu_finger);

  /// Turns the gripper about the holder from `turn` to `to` with the object still:
  /// calls `record` at waypoints at most max_travel of the idle finger's travel apart
  /// (it is `delta` from the holder), with `turn` set for each; `turn` ends at `to`.
  void TurnIdle(double to, double delta, double max_travel, const std::function<void()>& record);
};

/// How many waypoints a turn of the gripper from `from` to `to` (rad) about a holding
/// finger records: the idle finger, `delta` from the holder, moves at most max_travel
/// between them.
int TurnWaypoints(double from, double to, double delta, double max_travel);

/// fingers_W with the idle finger (not `holder`) turned by `turn` about the holder.
std::array<Vec2, 2> StandingOff(const std::array<Vec2, 2>& fingers_W, int holder, double turn);

}  // namespace tippick::quasistatic
