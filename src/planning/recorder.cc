#include "planning/recorder.h"

#include <cmath>

#include "planning/standoff.h"
#include "planning/timing.h"

namespace tippick::quasistatic {

void Recorder::Record(const Vec3& pose, const std::array<Vec2, 2>& fingers_W,
                      const std::array<std::optional<Vec2>, 2>& normals_W, const std::vector<Contact>& ground,
                      double mu_finger) {
  Waypoint w;
  w.step = static_cast<int>(steps.size()) - 1;
  w.object_pose = pose;
  w.fingers = fingers_W;
  for (const Contact& c : ground) w.contacts.push_back(PlanContact{Body::kGround, c.p_W, c.n_W, c.mu});
  for (std::size_t i = 0; i < 2; ++i) {
    if (normals_W[i]) {
      w.contacts.push_back(PlanContact{FingerBody(static_cast<int>(i)), fingers_W[i], *normals_W[i], mu_finger});
    }
  }
  if (!waypoints.empty()) w.t = waypoints.back().t + NominalDuration(waypoints.back(), w);
  waypoints.push_back(std::move(w));
}

void Recorder::TurnIdle(double to, double delta, double max_travel, const std::function<void()>& record) {
  const double from = turn;
  const int n = TurnWaypoints(from, to, delta, max_travel);
  for (int k = 1; k <= n; ++k) {
    turn = k == n ? to : from + (to - from) * k / n;
    record();
  }
  turn = to;
}

int TurnWaypoints(double from, double to, double delta, double max_travel) {
  return static_cast<int>(std::ceil(std::abs(to - from) * delta / max_travel));
}

std::array<Vec2, 2> StandingOff(const std::array<Vec2, 2>& fingers_W, int holder, double turn) {
  std::array<Vec2, 2> out = fingers_W;
  const std::size_t h = static_cast<std::size_t>(holder), idle = 1 - h;
  out[idle] = IdleAt(fingers_W[h], fingers_W[idle], turn);
  return out;
}

}  // namespace tippick::quasistatic
