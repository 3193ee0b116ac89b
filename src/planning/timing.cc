#include "planning/timing.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "planning/quasistatic.h"
#include "tippick/geometry/polygon.h"

namespace tippick {
namespace {

// The ground contact of a waypoint that touches the ground at one point only.
std::optional<Vec2> OnePivot(const Waypoint& w) {
  std::optional<Vec2> pivot;
  for (const PlanContact& c : w.contacts) {
    if (c.with != Body::kGround) continue;
    if (pivot) return std::nullopt;
    pivot = c.point;
  }
  return pivot;
}

// Interval k (from waypoint k - 1 to k) turns the object about one ground vertex:
// the vertex, the turn's sign, and whether the CoM rises.
struct Turn {
  Vec2 pivot;
  double sign;
  bool rising;
  bool Continues(const Turn& t) const { return t.sign == sign && (t.pivot - pivot).norm() <= 1e-9; }
};

std::optional<Turn> TurnAbout(const Plan& plan, std::size_t k) {
  const Waypoint& a = plan.waypoints[k - 1];
  const Waypoint& b = plan.waypoints[k];
  const double turn = b.object_pose.z() - a.object_pose.z();
  if (turn == 0.0) return std::nullopt;
  const std::optional<Vec2> pa = OnePivot(a), pb = OnePivot(b);
  if (!pa || !pb || (*pa - *pb).norm() > 1e-9) return std::nullopt;
  const double ya = ToWorld(a.object_pose, plan.com).y(), yb = ToWorld(b.object_pose, plan.com).y();
  return Turn{*pb, turn > 0 ? 1.0 : -1.0, yb > ya};
}

// A finger listed on the object at waypoint k whose push turns it against `sign`
// about the pivot.
bool Catches(const Waypoint& w, const Vec2& pivot, double sign) {
  for (const PlanContact& c : w.contacts) {
    if (c.with != Body::kGround && Cross(c.point - pivot, c.normal) * sign < 0) return true;
  }
  return false;
}

// A finger listed on the object at one waypoint and not at the other.
bool ChangesFingerContact(const Waypoint& a, const Waypoint& b) {
  for (const Body finger : {Body::kFinger1, Body::kFinger2})
    if ((FindContact(a, finger) == nullptr) != (FindContact(b, finger) == nullptr)) return true;
  return false;
}

}  // namespace

double quasistatic::NominalDuration(const Waypoint& from, const Waypoint& to) {
  const double rotation = std::abs(to.object_pose.z() - from.object_pose.z());
  double travel = (to.object_pose.head<2>() - from.object_pose.head<2>()).norm();
  for (int f = 0; f < 2; ++f) travel = std::max(travel, (to.fingers[f] - from.fingers[f]).norm());
  const double nominal = std::max(rotation / quasistatic::kAngularSpeed, travel / quasistatic::kLinearSpeed);
  return ChangesFingerContact(from, to) ? std::max(nominal, quasistatic::kContactChangeTime) : nominal;
}

void SlowStopsNearBalance(Plan* plan) {
  std::vector<Waypoint>& w = plan->waypoints;
  const std::size_t n = w.size();
  if (n < 2 || plan->polygon.size() < 3) return;
  const double inertia_com = PlateInertia(Polygon(plan->polygon), plan->com, plan->mass);
  std::vector<double> extra(n, 0.0);  // s added before waypoint k

  std::size_t k = 1;
  while (k < n) {
    const std::optional<Turn> first = TurnAbout(*plan, k);
    if (!first || !first->rising) {
      ++k;
      continue;
    }
    // The run of rising intervals [k, end] about the same vertex, turning the same way.
    // It stops unless the next interval turns on the same way about the vertex (over
    // the balance, the CoM then falling).
    std::size_t end = k;
    bool stops = true;
    while (end + 1 < n) {
      const std::optional<Turn> next = TurnAbout(*plan, end + 1);
      if (!next || !first->Continues(*next)) break;
      if (!next->rising) {
        stops = false;
        break;
      }
      ++end;
    }
    bool caught = false;
    for (std::size_t j = end; stops && j < n && !caught; ++j) {
      if (j > end && (w[j].object_pose != w[end].object_pose || w[j].step != w[end].step)) break;
      caught = Catches(w[j], first->pivot, first->sign);
    }
    if (stops && !caught) {
      for (std::size_t j = k; j <= end; ++j) {
        const Vec2 r = ToWorld(w[j].object_pose, plan->com) - first->pivot;
        const double radius = r.norm();
        const double lean = std::max(std::abs(r.x()), std::min(1e-4, radius));  // 0.1 mm at least
        const double rise = radius - std::sqrt(radius * radius - lean * lean);  // to the balance
        const double inertia = inertia_com + plan->mass * radius * radius;
        const double omega = std::sqrt(plan->mass * plan->gravity * rise / inertia);
        const double turn = std::abs(w[j].object_pose.z() - w[j - 1].object_pose.z());
        extra[j] = std::max(0.0, turn / omega - (w[j].t - w[j - 1].t));
      }
    }
    k = end + 1;
  }
  // Later waypoints move on by what was added (and untouched plans keep their times
  // to the bit).
  double delay = 0.0;
  for (std::size_t j = 1; j < n; ++j) {
    delay += extra[j];
    if (delay > 0) w[j].t += delay;
  }
}

}  // namespace tippick
