#pragma once
/// Physics replay of a plan in MuJoCo: does the pick (or place) really work when the
/// contacts are rigid-body contacts with Coulomb friction instead of the planner's
/// quasistatic model? The caller samples any noise; SimulatePlan applies it.

#include <cstdint>
#include <string>
#include <vector>

#include "tippick/planning/plan.h"
#include "tippick/simulation/physics_scene.h"
#include "tippick/trajectory/trajectory.h"
#include "tippick/types.h"

namespace tippick {

/// Why a replay failed.
enum class FailureReason {
  kNone,            ///< it succeeded
  kSlidAtPivot,     ///< a ground contact the plan keeps still slid along the ground
  kDroppedInRegrasp,  ///< the object left its planned pose while a finger was regrasping
  kSlippedOutOfGrasp,  ///< the object moved in the fingers' frame while held, or fell out
  kKnockedOver,     ///< the object left its planned pose while tipping or placing
  kFingersMissed,   ///< the object left its planned pose and no finger had touched it
};

/// Stable lower-case name of a reason ("slid_at_pivot", ...; "none" for kNone).
const char* FailureReasonName(FailureReason reason);

/// Physical deviations from the plan's model, applied by SimulatePlan. Defaults: none.
struct PhysicalPerturbation {
  Vec2 com_offset = Vec2::Zero();     ///< added to the plan's CoM, body frame, m
  double mass_scale = 1.0;            ///< object mass = plan mass x this
  double mu_ground_scale = 1.0;       ///< ground friction = plan's x this
  double mu_finger_scale = 1.0;       ///< finger friction = plan's x this
  Vec2 finger_offset = Vec2::Zero();  ///< both fingers placed this far off, world frame, m, for the whole run
  double force_sensing_scale = 1.0;   ///< the guarded landing senses finger 2's force as the true force x this
};

/// Outcome of one replay. Times are simulation times from the start of the replay
/// (the settle phase first, then the plan stretched by time_scale, then the hold).
struct SimulationResult {
  bool success = false;
  FailureReason reason = FailureReason::kNone;
  std::string message;             ///< what happened, one line (empty on success)
  double failure_time = -1.0;      ///< s, when the failure was detected; -1 on success
  int failure_step = -1;           ///< plan step index at the failure; -1 on success
  double sim_time = 0.0;           ///< s simulated in total
  long long sim_steps = 0;         ///< MuJoCo steps taken
  double max_pivot_slip = 0.0;     ///< m, largest slide of a planned ground contact
  double max_grasp_slip = 0.0;     ///< m, largest drift in the fingers' frame while held
  double max_tracking_error = 0.0; ///< m, largest distance of a hull vertex from its planned place
  double final_height = 0.0;       ///< m, lowest object vertex above the ground at the end
  Vec3 final_pose = Vec3::Zero();  ///< object pose at the end
  std::uint64_t state_hash = 0;    ///< hash of the final simulation state (determinism)
};

/// One sample of a replay, taken every 2 ms of simulation time (or every step when
/// the timestep is longer).
struct SimulationSample {
  double t = 0.0;                   ///< simulation time, s
  int step = 0;                     ///< plan step being executed
  Vec3 pose = Vec3::Zero();         ///< object pose
  Vec3 planned_pose = Vec3::Zero(); ///< where the plan has it at this time
  std::array<Vec2, 2> fingers{Vec2::Zero(), Vec2::Zero()};  ///< finger centres
  ContactReport contacts;           ///< forces on the object
};

/// "open loop" or "guarded": how reports name a replay's ReplayGuards.
const char* ReplayGuardsName(ReplayGuards guards);

/// Replays a solved plan: the object starts at the first waypoint's pose, the fingers
/// follow the waypoints' finger positions (each finger centre displaced by the finger
/// radius along its contact's outward normal, so that the finger's surface touches the
/// plan's contact point; blended between contacts), linearly interpolated in time at
/// the waypoints' `t` x settings.time_scale, after settings.settle_time and before
/// settings.hold_time of standing still (a place first backs the fingers 10 mm off
/// along their last contacts' normals). Stops at the first failure; `trace`, when
/// given, receives the samples. Throws
/// InputError(kInvalidData) for a plan that is not solved or has no waypoints.
SimulationResult SimulatePlan(const Plan& plan, const SimulationSettings& settings = {},
                              const PhysicalPerturbation& perturbation = {},
                              std::vector<SimulationSample>* trace = nullptr);

/// Replays a trajectory of `plan` (tippick trajectory's CSV, ReadTrajectoryCsv): the
/// fingers follow its samples, linearly between them at time_s x settings.time_scale,
/// each moved from the plan's point finger to its centre as SimulatePlan moves it (at the
/// sample's plan_time_s); the plan gives the object, friction, gravity and what is
/// checked, at plan_time_s. A trajectory of the plan at its own times replays as
/// SimulatePlan does. Throws InputError(kInvalidData) as SimulatePlan, and for a
/// trajectory without samples or whose plan times run past the plan's.
SimulationResult SimulateTrajectory(const Plan& plan, const TrajectorySamples& trajectory,
                                    const SimulationSettings& settings = {},
                                    const PhysicalPerturbation& perturbation = {},
                                    std::vector<SimulationSample>* trace = nullptr);

/// Where the guarded approach puts the fingers under a placement error
/// (PhysicalPerturbation::finger_offset): finger 1 lands `offset` away along its face,
/// and finger 2, which the rigid gripper holds delta away, turns about finger 1 until
/// it touches the object (the paper's first regrasp runs until its contact guard A0),
/// so the error makes neither an interference nor a gap. Where no placement touches
/// without cutting into the object (a straddle on a taper, towards its wide end), the
/// approach stops where the fingers still fit: the offset is shortened to that.
struct GuardedPlacement {
  Vec2 offset = Vec2::Zero();  ///< both fingers' displacement, m
  double turn = 0.0;           ///< finger 2's turn about finger 1, rad (CCW +), for the whole replay
};
/// The placement; {offset, 0} without an offset, for a place (it starts held, with no
/// approach), or when the first waypoint does not touch with both fingers.
GuardedPlacement GuardedApproach(const Plan& plan, const Vec2& offset);

/// Height above the ground (y = 0) of the lowest of `vertices` (body frame) with the
/// object at `pose` (x, y, theta), m.
double LowestVertexHeight(const std::vector<Vec2>& vertices, const Vec3& pose);

/// Whether the scene's object has been picked as a solved pick ends
/// (docs/spec/plan-format.md): no ground contact, its lowest vertex (of `polygon`, body
/// frame) at least `min_height` above the ground (the replay's
/// SimulationSettings::min_final_height, 5 mm), and a finger touching it.
bool PickLifted(const PhysicsScene& scene, const std::vector<Vec2>& polygon, double min_height);

/// The scene SimulatePlan builds for a plan at waypoint 0 (for inspection and tests).
SceneSpec SceneOfPlan(const Plan& plan, const PhysicalPerturbation& perturbation = {},
                      double finger_clearance = 0.0);

}  // namespace tippick
