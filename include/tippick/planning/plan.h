#pragma once
/// A plan as written to and read from a plan file (docs/spec/plan-format.md).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tippick/types.h"

namespace tippick {

/// One atomic operation of a plan.
struct PlanStep {
  std::string kind;       ///< approach, tip, regrasp, lift, touchdown, release
  std::string type;       ///< tip: "I" (couple imparts CCW moment) or "II" (CW)
  int pivot = -1;         ///< tip: object vertex on the ground
  std::string direction;  ///< tip: "ccw" or "cw"
  Vec2 pole = Vec2::Zero();  ///< tip: world point the end-effector rotates about
  std::string about;      ///< regrasp: "finger1" or "finger2", the finger that stays
  int from_edge = -1;     ///< regrasp: edge the moving finger leaves
  int to_edge = -1;       ///< regrasp: edge it lands on
};

/// A contact acting on the object at a waypoint, world frame.
struct PlanContact {
  std::string with;  ///< "ground", "finger1", "finger2"
  Vec2 point = Vec2::Zero();
  Vec2 normal = Vec2(0, 1);  ///< unit, into the object
  double mu = 0.0;
};

/// A quasistatic snapshot of the motion.
struct Waypoint {
  double t = 0.0;                       ///< s from the start
  int step = 0;                         ///< index into Plan::steps
  Vec3 object_pose = Vec3::Zero();      ///< x, y, theta: p_W = R(theta) p_B + (x, y)
  std::array<Vec2, 2> fingers{Vec2::Zero(), Vec2::Zero()};  ///< world positions
  std::vector<PlanContact> contacts;
};

/// The first of `w`'s contacts with `with` ("ground", "finger1" or "finger2"), or
/// nullptr when it lists none.
const PlanContact* FindContact(const Waypoint& w, const std::string& with);

/// Everything a plan file holds.
struct Plan {
  std::string task = "pick";      ///< "pick" or "place"
  std::string status = "solved";  ///< "solved", "infeasible", "timeout"
  std::string reason;
  std::string planner = "analytic";
  std::uint64_t seed = 0;
  double planning_time_s = 0.0;
  std::string object_name;
  std::vector<Vec2> polygon;  ///< body frame, CCW
  Vec2 com = Vec2::Zero();    ///< body frame
  double mass = 0.0;
  double delta = 0.0;          ///< finger distance, m
  double finger_radius = 0.0;  ///< m
  double mu_ground = 0.0;
  double mu_finger = 0.0;
  double gravity = kStandardGravity;
  std::vector<PlanStep> steps;
  std::vector<Waypoint> waypoints;
};

/// Turns a solved pick into the place it implies: the pick played backwards (approach
/// becomes release, lift becomes touchdown, tip directions and regrasp edges swap,
/// times and step indices run the other way), and the last waypoint lets go: only
/// the ground touches the object there.
void ReverseIntoPlace(Plan& plan);

/// Lengthens the waypoint intervals of every tip that stops on one ground vertex with
/// the CoM still rising towards the balance over it, and no finger on the object that
/// would stop it going over (docs/planner.md, "Tips that stop short of the balance").
/// Both planners give their plans these times.
///
/// A finger can only push. When the tip stops, the object goes on at the speed it had,
/// and only gravity slows it: it comes back onto the finger if its kinetic energy,
/// 1/2 I omega^2 about the vertex, is less than m g dh, dh the rise its CoM still has
/// to the balance. Each interval of the tip's last rising run is given at most the
/// angular speed omega = sqrt(m g dh / I) (half the energy that would carry it over),
/// dh taken at the interval's end and at least that of a CoM 0.1 mm off the vertex's
/// vertical. I: a uniform plate of the outline with the plan's mass, about the CoM
/// (PlateInertia), plus m R^2, R from the vertex to the CoM. A tip whose stop has a
/// finger listed on the object, there or while it stands still after in the same step
/// (the handover at the balance), pushing against its turn is left as it is; so are
/// tips that go on over the balance. Later waypoints move on by the time added; a plan
/// with no such tip keeps its times to the bit.
void SlowStopsNearBalance(Plan* plan);

/// World position of body point p_B at pose (x, y, theta).
Vec2 ToWorld(const Vec3& pose, const Vec2& p_B);

}  // namespace tippick
