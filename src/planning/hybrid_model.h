#pragma once
/// The hybrid quasistatic model the OMPL search moves in (docs/planner.md, "OMPL
/// hybrid search"): a state is the object's pose given by its ground pivot, finger 1
/// by its arc length on the boundary and finger 2 by its grasp mode; the motions are
/// the atomic operations (approach, tip about the pivot, regrasp about either
/// finger, lift), each executed quasistatically and certified at every increment.
/// No OMPL type appears here, so the model is tested on its own. Private to
/// src/planning.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/recorder.h"
#include "tippick/planning/ompl_planner.h"
#include "tippick/planning/plan.h"
#include "tippick/planning/problem.h"

namespace tippick::hybrid {

/// Finger 2 takes one of at most this many boundary points delta from finger 1.
inline constexpr int kMaxModes = 8;
/// Grasp value before the approach: no finger touches the object.
inline constexpr int kNoGrasp = kMaxModes;
/// Grasp value of the result of an impossible motion; never valid.
inline constexpr int kBroken = kMaxModes + 1;

/// A point of the hybrid state space.
struct State {
  double theta = 0.0;    ///< object rotation, rad
  double x = 0.0;        ///< world x of the pivot vertex, m
  double u = 0.0;        ///< finger 1's arc length along the boundary from vertex 0, m, in [0, perimeter)
  int grasp = kNoGrasp;  ///< finger 2 = solution `grasp` of |C(u') - C(u)| = delta in boundary order after u
  int pivot = 0;         ///< the vertex on the ground (y = 0); pivot + n once lifted (pose raised by LiftRise)
};

/// The atomic operations. Parameters a, b lie in [-1, 1].
enum class Action {
  kApproach,      ///< fingers onto the resting object: u from a, grasp mode from b
  kTip,           ///< rotate object and fingers about the ground pivot by a * max_tip (a > 0: CCW)
  kRegraspAbout1, ///< finger 2 swings about finger 1 to the next boundary point, direction sign(a)
  kRegraspAbout2, ///< finger 1 swings about finger 2 likewise
  kLift,          ///< translate up until the object clears the ground by lift_height (LiftRise)
};
inline constexpr int kActionCount = 5;
const char* ToString(Action action);

struct Control {
  Action action = Action::kTip;
  double a = 0.0;
  double b = 0.0;
};

/// Settings of the model (public as OmplPlannerOptions::model).
using ModelOptions = HybridModelOptions;

/// Dense, certified record of operations, in the plan file's terms: the shared
/// recorder (steps, waypoints, the idle finger's standoff) and what the search reports.
struct Trace : quasistatic::Recorder {
  int regrasps = 0;
  double min_margin = INFINITY;  ///< smallest equilibrium margin (m) of the certifying contact sets
};

/// The model of one planning problem. Thread-compatible: const methods may run concurrently.
class Model {
 public:
  /// Throws InputError(kInvalidData) for an invalid problem (as PlanAnalytic does).
  Model(const PlanningProblem& problem, const ModelOptions& options = {});
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  const PlanningProblem& problem() const;
  const ModelOptions& options() const;
  int vertex_count() const;
  double perimeter() const;

  /// Start states: the object resting on each start edge of the analytic planner
  /// (quasistatic::StartEdges: the problem's rest edge, or the object's own bottom and
  /// then the others, most stable first, at most 8, none overlapping an obstacle), with
  /// the CoM at the scene's start_x and no grasp. Throws InputError when the object as
  /// placed on its first start edge overlaps an obstacle.
  std::vector<State> StartStates() const;

  /// The analytic planner's grasps on the given (resting, ungrasped) starts: each
  /// antipodal pair at the gripper's delta (FindAntipodalPairs), both finger
  /// assignments, where the grasped state is valid. Extra start states that spare
  /// the search from hitting these narrow grasps by chance.
  std::vector<State> GraspedStartStates(const std::vector<State>& starts) const;

  /// For a grasped resting state: true when it is valid, and then records the
  /// approach to it (the plan's first step and waypoint) into `trace`.
  bool RecordApproach(const State& s, Trace* trace) const;

  /// Object pose (x, y, theta) of a state.
  Vec3 Pose(const State& s) const;
  bool IsLifted(const State& s) const { return s.pivot >= vertex_count(); }

  /// Every condition a state must meet: no vertex below the ground, the pivot on it;
  /// fingers on the boundary away from corners and at least their radius above the
  /// ground; equilibrium (resting: ground alone; tipping: ground + one finger with
  /// friction; lifted: the finger under the object with friction and the other
  /// frictionless); no collision with the scene's obstacles.
  bool IsValid(const State& s) const;

  /// For a grasped state on the ground: the lift's equilibrium criterion (IsValid's,
  /// lifted) holds with the under finger's normal within `cone_fraction` of its
  /// friction cone's half-angle from the vertical. Only the mechanics: the lift
  /// operation also checks its way up for collisions.
  bool LiftHolds(const State& s, double cone_fraction) const;

  /// 0 for a lifted state; otherwise a rough distance to a lift: the smallest angle
  /// (rad) of a finger normal from the vertical, 1 + pi with no grasp.
  double GoalDistance(const State& s) const;

  /// Executes one operation from a valid state. Returns the state it ends in, or a
  /// state with grasp = kBroken when the operation is impossible or would pass through
  /// an invalid state. A tip is the exception: it ends early at a guard (where the
  /// pivot switches, where the next increment would be invalid, or where a lift
  /// becomes possible) and is kBroken only when its first increment is invalid. With `trace`, appends its steps and dense waypoints (the
  /// approach records the plan's first waypoint).
  State Apply(const State& s, const Control& c, Trace* trace = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tippick::hybrid
