#include "tippick/planning/robustness.h"

#include <algorithm>
#include <cmath>

#include "planning/quasistatic.h"
#include "tippick/mechanics/equilibrium.h"
#include "tippick/mechanics/grip_force.h"

namespace tippick {
namespace {

// The waypoint's contacts with the ground and with the fingers.
void SplitContacts(const Waypoint& w, std::vector<Contact>* ground, std::vector<Contact>* fingers) {
  for (const PlanContact& c : w.contacts) {
    (c.with == Body::kGround ? ground : fingers)->push_back(Contact{c.point, c.normal, c.mu});
  }
}

// Do the ground contacts, their friction scaled by k, and one of the fingers hold?
bool HoldsOnOneFinger(const std::vector<Contact>& ground, const std::vector<Contact>& fingers, double k,
                      double mass, const Vec2& com_W, double gravity) {
  std::vector<Contact> contacts = ground;
  for (Contact& g : contacts) g.mu *= k;
  for (const Contact& finger : fingers) {
    contacts.push_back(finger);
    if (CheckEquilibrium(contacts, mass, com_W, gravity).margin >= -quasistatic::kMarginTol) return true;
    contacts.pop_back();
  }
  return false;
}

}  // namespace

double GroundFrictionShare(const std::vector<Waypoint>& waypoints, const Vec2& com_B, double mass,
                           double gravity) {
  double share = 0.0;
  for (const Waypoint& w : waypoints) {
    std::vector<Contact> ground, fingers;
    SplitContacts(w, &ground, &fingers);
    if (ground.empty() || fingers.empty()) continue;
    const Vec2 com_W = ToWorld(w.object_pose, com_B);
    const auto holds = [&](double k) { return HoldsOnOneFinger(ground, fingers, k, mass, com_W, gravity); };
    if (!holds(1.0)) return 1.0;
    if (holds(share)) continue;  // needs no more than the worst so far
    double low = share, high = 1.0;  // low fails, high holds
    while (high - low > 1e-6) {
      const double mid = 0.5 * (low + high);
      (holds(mid) ? high : low) = mid;
    }
    share = high;
  }
  return share;
}

double GroundFrictionShare(const Plan& plan) {
  return GroundFrictionShare(plan.waypoints, plan.com, plan.mass, plan.gravity);
}

double GripForceNeeded(const std::vector<Waypoint>& waypoints, const Vec2& com_B, double mass, double gravity) {
  double worst = 0.0;
  for (const Waypoint& w : waypoints) {
    std::vector<Contact> ground, fingers;
    SplitContacts(w, &ground, &fingers);
    if (!ground.empty() || fingers.size() != 2) continue;
    worst = std::max(worst, MinimumNormalForce(fingers, {true, true}, mass, ToWorld(w.object_pose, com_B), gravity));
  }
  return worst;
}

}  // namespace tippick
