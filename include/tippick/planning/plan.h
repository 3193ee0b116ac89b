#pragma once
/// A plan as written to and read from a plan file (docs/spec/plan-format.md).

#include <array>
#include <ostream>
#include <cstdint>
#include <string>
#include <vector>

#include "tippick/types.h"

namespace tippick {

/// What a plan does: pick the object off the ground, or place it (a pick reversed).
enum class Task { kPick, kPlace };

/// The outcome of planning: a plan, no plan exists, or none was found in time.
enum class PlanStatus { kSolved, kInfeasible, kTimeout };

/// The kind of one atomic operation.
enum class StepKind { kApproach, kTip, kRegrasp, kLift, kTouchdown, kRelease };

/// A tip's type (Sec. IV-B of the paper): the finger couple imparts a CCW moment (I)
/// while the CoM is right of the pivot, a CW one (II) once it is left.
enum class TipType { kI, kII };

/// The way a tip turns the object: counter-clockwise or clockwise.
enum class TurnDirection { kCcw, kCw };

/// A body that touches the object: the ground or one of the two fingers.
enum class Body { kGround, kFinger1, kFinger2 };

/// The plan file's word for each value ("pick", "solved", "tip", "I", "ccw", "finger1", ...).
const char* ToString(Task task);
const char* ToString(PlanStatus status);
const char* ToString(StepKind kind);
const char* ToString(TipType type);
const char* ToString(TurnDirection direction);
const char* ToString(Body body);

/// Streams the plan file's word (for messages and test output).
template <typename Enum, typename = decltype(ToString(Enum{}))>
std::ostream& operator<<(std::ostream& os, Enum value) {
  return os << ToString(value);
}

/// The other tip type, turn direction (a mirror or a reversal swaps them).
inline TipType Other(TipType t) { return t == TipType::kI ? TipType::kII : TipType::kI; }
inline TurnDirection Other(TurnDirection d) {
  return d == TurnDirection::kCcw ? TurnDirection::kCw : TurnDirection::kCcw;
}

/// Finger 1 or 2 (index 0 or 1) as a contact body.
inline Body FingerBody(int index) { return index == 0 ? Body::kFinger1 : Body::kFinger2; }
inline bool IsFinger(Body body) { return body != Body::kGround; }

/// One atomic operation of a plan. The fields after `kind` mean something only for the
/// kinds named.
struct PlanStep {
  StepKind kind = StepKind::kApproach;
  TipType type = TipType::kI;                    ///< tip
  int pivot = -1;                                ///< tip: object vertex on the ground
  TurnDirection direction = TurnDirection::kCcw; ///< tip
  Vec2 pole = Vec2::Zero();                      ///< tip: world point the end-effector rotates about
  Body about = Body::kFinger1;                   ///< regrasp: the finger that stays
  int from_edge = -1;                            ///< regrasp: edge the moving finger leaves
  int to_edge = -1;                              ///< regrasp: edge it lands on
};

/// A step of `kind` with no other fields set.
[[nodiscard]] inline PlanStep MakeStep(StepKind kind) {
  PlanStep step;
  step.kind = kind;
  return step;
}

/// A contact acting on the object at a waypoint, world frame.
struct PlanContact {
  Body with = Body::kGround;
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

/// The first of `w`'s contacts with `with`, or nullptr when it lists none.
const PlanContact* FindContact(const Waypoint& w, Body with);

/// Everything a plan file holds.
struct Plan {
  Task task = Task::kPick;
  PlanStatus status = PlanStatus::kSolved;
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

/// "waypoint K (step S, KIND)", how messages name waypoint K of `plan` (its step index
/// must be valid).
std::string WaypointLabel(const Plan& plan, int waypoint);

/// World position of body point p_B at pose (x, y, theta).
Vec2 ToWorld(const Vec3& pose, const Vec2& p_B);

}  // namespace tippick
