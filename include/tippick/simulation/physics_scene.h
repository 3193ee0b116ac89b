#pragma once
/// A MuJoCo world built at run time: one extruded planar object, the ground and up to
/// two driven fingers, or the paper's direct-drive arm carrying two fingers and driven
/// by its motors' torques. The physics replay runs on it; tests calibrate it directly.
///
/// Frames: the plan's plane (x right, y up) is MuJoCo's x-z plane; the object's
/// out-of-plane axis is MuJoCo's y. A pose (x, y, theta) means the same as in a plan.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tippick/kinematics/dd_arm.h"
#include "tippick/planning/defaults.h"
#include "tippick/types.h"

namespace tippick {

/// How the fingers follow their targets.
enum class FingerDrive {
  kKinematic,      ///< finger bodies (heavy) whose position and velocity are set to the target every step
  kMocapWeld,      ///< a dynamic finger body tied to a kinematic mocap target by a connect constraint
  kPositionServo,  ///< slide joints with stiff position actuators (kp, kv)
  kCompliant,      ///< a light dynamic finger body on a spring-damper to its target position and
                   ///< velocity (a real arm's compliant end-effector; mount_* settings)
};

/// Whether a replay runs the guards of a reactive execution, which an open-loop arm
/// following its trajectory does not have (docs/simulation.md, "Open loop and guarded").
enum class ReplayGuards {
  kOpenLoop,  ///< the fingers follow the motion and nothing else
  kGuarded,   ///< a regrasp's landing of finger 2 waits until it presses, the lift's start
              ///< until a listed finger touches (landing_* settings)
};

/// Solver, contact and model settings. The defaults are the calibrated ones
/// (docs/simulation.md gives the measurements behind each).
struct SimulationSettings {
  double timestep = 0.0005;            ///< s
  double impratio = 10.0;              ///< friction-to-normal impedance ratio (elliptic cones)
  int iterations = 100;                ///< main solver iterations (Newton)
  double tolerance = 1e-10;            ///< main solver tolerance
  int noslip_iterations = 20;          ///< post-solve iterations that remove slip
  double noslip_tolerance = 1e-8;      ///< noslip solver tolerance
  double contact_timeconst = 0.002;    ///< solref[0] of every contact, s (>= 2 timesteps)
  double contact_dampratio = 1.0;      ///< solref[1]
  std::array<double, 5> contact_solimp{0.995, 0.9995, 0.0005, 0.5, 2.0};  ///< solimp of every contact
  FingerDrive finger_drive = FingerDrive::kCompliant;  ///< how fingers follow their targets
  double mount_stiffness = 3000.0;     ///< kCompliant: N/m, each finger to its target, in the plane
  double mount_dampratio = 1.0;        ///< kCompliant: damping ratio of that spring with finger_mass
  double spacing_stiffness = 1.0e5;    ///< kCompliant: N/m, force between the fingers per unit change of
                                       ///< their distance (the gripper's own structure; >= mount_stiffness / 2)
  double mount_rotation_stiffness = 7.5; ///< kCompliant: N m/rad, the mount against turning the gripper in the
                                       ///< plane, whatever the finger distance d (0: the two finger springs
                                       ///< alone, mount_stiffness d^2 / 2)
  double mount_mass = 0.1;             ///< kCompliant: kg, each finger body (weight compensated)
  bool fingers_turn = true;            ///< kCompliant: each finger turns with the gripper (the finger line), as a
                                       ///< finger fixed to it does, and its contacts' torque about its centre
                                       ///< turns the mount (false: fingers that only slide)
  double drive_timeconst = 0.001;      ///< solref[0] of the mocap connect constraint, s
  std::array<double, 5> drive_solimp{0.999, 0.9999, 0.001, 0.5, 2.0};  ///< its solimp
  double servo_kp = 2.0e4;             ///< position servo stiffness, N/m
  double servo_kv = 200.0;             ///< position servo damping, N s/m
  double finger_mass = 0.05;           ///< kg, each finger body of the mocap, servo and compliant drives (weight compensated)
  double kinematic_finger_mass = 10.0; ///< kg, each finger body of the kinematic drive
  double thickness = 0.04;             ///< out-of-plane extrusion of the object, m
  double finger_clearance = 0.0;       ///< replay: finger surfaces this far off the planned contact points, m
  double time_scale = 1.0;             ///< replay: plan time is stretched by this (>= 1 slower)
  double settle_time = 0.3;            ///< replay: fingers still at the first waypoint, s
  double hold_time = 1.0;              ///< replay: fingers still at the last waypoint, s
  double pivot_slip_limit = 0.003;     ///< replay: pivot travel along the ground that fails, m
  double grasp_slip_limit = 0.003;     ///< replay: object drift in the finger frame that fails, m
  double track_limit = 0.010;          ///< replay: object off its planned pose by this fails, m
  double min_final_height = 0.005;     ///< replay: lowest vertex above ground after a pick, m
  ReplayGuards guards = ReplayGuards::kOpenLoop;  ///< replay: open loop, or with the guarded waits below
  double landing_force = 0.3;          ///< replay, guarded: a regrasp's landing of finger 2 waits until it presses this hard, N
                                       ///< (the lift's start waits for a listed finger touching nothing to touch)
  double landing_turn_rate = 0.1;      ///< replay, guarded: meanwhile the finger turns on about the other at this rate, rad/s
  double landing_max_turn = 0.05;      ///< replay, guarded: by at most this much, rad (then the plan goes on; 0: no guards)
};

/// The object of a scene: polygon (body frame, CCW or CW), CoM, mass, initial pose.
struct SceneObject {
  std::vector<Vec2> polygon;
  Vec2 com = Vec2::Zero();
  double mass = 0.0;
  Vec3 pose = Vec3::Zero();
};

/// The paper's 2-DOF direct-drive arm in a scene (docs/simulation.md, "The arm"): body
/// link_a turns about the motor axis B at theta1 (motor M1), the end-effector is pinned
/// at J and turns at phi = theta2 + phi_offset (motor M2, through the parallelogram).
/// Both fingers are fixed to the end-effector; only they touch anything. The paper
/// gives no masses or inertias: the defaults are ESTIMATES for light aluminium links.
struct ArmSpec {
  DdArm arm;                      ///< kinematics, base p_WB placed in the world frame; motors.torque_limit saturates both motors
  double delta = 0.0;             ///< m: finger 2's point from finger 1's along the end-effector's x axis
  /// Each finger's centre from its point (DdArmForward's finger 1; finger 2 delta along
  /// E's x axis), frame E, m. Zero: the centres are the points (a plan's point fingers
  /// then need the radius along their contacts' outward normals, as the replay does).
  std::array<Vec2, 2> finger_offset_E{Vec2::Zero(), Vec2::Zero()};
  Vec2 q0 = Vec2::Zero();         ///< (theta1, theta2) at the start, rad
  double link_mass = 0.03;        ///< kg, link a with its bearings, a uniform rod B to J (ESTIMATE)
  double end_effector_mass = 0.05;  ///< kg, end-effector with its fingers and the parallelogram's coupler (ESTIMATE)
  Vec2 end_effector_com_E = Vec2(0.025, 0.0);  ///< its CoM from J, frame E, m (ESTIMATE: midway along 50 mm fingers)
  double end_effector_inertia = 1.5e-5;  ///< kg m^2, about its CoM in the plane (ESTIMATE: 50 g over 60 mm)
  double rotor_inertia = 5.0e-5;  ///< kg m^2, each motor's rotor, on theta1 and on phi (ESTIMATE: ~0.1 kg rotor at 28 mm)
  double damping = 1.0e-3;        ///< N m s/rad, each motor's viscous friction, on theta1 and on phi (ESTIMATE)
};

/// What a PhysicsScene holds.
struct SceneSpec {
  SceneObject object;
  bool ground = true;            ///< the plane y = 0
  double mu_ground = defaults::kGroundFriction;  ///< object-ground friction
  double mu_finger = defaults::kFingerFriction;  ///< object-finger friction
  double finger_radius = defaults::kFingerRadius;  ///< m
  std::vector<Vec2> fingers;     ///< 0 to 2 finger centres at the start, world frame (none with an arm)
  std::optional<ArmSpec> arm;    ///< the arm whose end-effector carries the two fingers, driven by motor torques
  Vec2 gravity = Vec2(0, -kStandardGravity);  ///< world frame; tilt it to model a slope
};

/// Contact forces on the object at the current state, world frame.
struct ContactReport {
  Vec2 ground_force = Vec2::Zero();                     ///< sum over ground contacts, N
  std::array<Vec2, 2> finger_force{Vec2::Zero(), Vec2::Zero()};  ///< per finger, N
  /// Per finger, the moment of its forces on the object, at their contact points, about
  /// the finger's centre (N m, CCW): what a finger fixed to the gripper passes to it.
  std::array<double, 2> finger_torque{0.0, 0.0};
  int ground_contacts = 0;                               ///< active contact points
  std::array<int, 2> finger_contacts{0, 0};
  double ground_depth = 0.0;                             ///< deepest ground penetration, m
  std::array<double, 2> finger_depth{0.0, 0.0};          ///< deepest finger penetration, m
};

/// A MuJoCo model and its state, built from a SceneSpec. Move-only; not thread-safe,
/// but separate scenes may run on separate threads.
class PhysicsScene {
 public:
  /// Builds the model (MJCF generated in memory). Throws InputError for an invalid
  /// polygon or mass, std::runtime_error when MuJoCo rejects the model.
  PhysicsScene(const SceneSpec& spec, const SimulationSettings& settings);
  ~PhysicsScene();
  PhysicsScene(PhysicsScene&&) noexcept;
  PhysicsScene& operator=(PhysicsScene&&) noexcept;

  /// Where finger i (0 or 1) is driven to from now on, world frame, and its velocity
  /// there (used by the kinematic drive). Throws std::logic_error in a scene with an arm.
  void SetFingerTarget(int i, const Vec2& p_W, const Vec2& v_W = Vec2::Zero());
  /// A constant world force applied at body point p_B of the object from now on.
  void SetObjectForce(const Vec2& p_B, const Vec2& f_W);
  /// A constant world force f_W (N) applied at finger i's centre from now on (on the
  /// end-effector in a scene with an arm). Throws std::invalid_argument unless finite.
  void SetFingerForce(int i, const Vec2& f_W);

  /// The arm (SceneSpec::arm). The calls below throw std::logic_error without one.
  bool has_arm() const;
  /// Torques the motors M1, M2 are asked for from now on, N m (each saturates at the
  /// torque limit); M2's acts on phi, so the joints get (tau1 + tau2, tau2) on (theta1, psi).
  /// Throws std::invalid_argument unless finite.
  void SetMotorTorques(const Vec2& tau);
  /// (theta1, theta2 = phi - phi_offset), rad, continuous (no wrap) from q0.
  Vec2 MotorAngles() const;
  /// Their rates, rad/s.
  Vec2 MotorVelocities() const;
  /// What the motors applied in the last step, after saturation, N m.
  Vec2 AppliedMotorTorques() const;
  /// One timestep.
  void Step();
  /// Steps until time() has advanced by at least `seconds`.
  void Advance(double seconds);

  double time() const;
  /// Object pose (x, y, theta).
  Vec3 ObjectPose() const;
  /// Object velocity (vx, vy, omega).
  Vec3 ObjectVelocity() const;
  /// Centre of finger i, world frame (with an arm: its point plus finger_offset_E).
  Vec2 FingerPosition(int i) const;
  int finger_count() const;
  ContactReport Contacts() const;
  /// Hash of the whole simulation state (time, positions, velocities), for determinism.
  std::uint64_t StateHash() const;
  /// The generated MJCF text.
  const std::string& mjcf() const;
  /// Number of convex pieces the object was split into.
  int piece_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tippick
