#pragma once
/// The physical and practical ranges tippick accepts from its input files (scene, arm,
/// suite, surface files) and from the command line, each named once with its unit and
/// why (docs/spec/cli.md, "Limits"; docs/spec/object-format.md). A value outside its
/// range is refused when read, naming the file and field (or the flag), instead of
/// failing later inside a planner, a trajectory or the simulation.

#include <cstddef>

#include "tippick/planning/limits.h"
#include "tippick/simulation/monte_carlo.h"

namespace tippick::input_limits {

// --- scene files -----------------------------------------------------------------

/// m: the largest |x| or |y| of a scene vertex and of start_x. A tabletop scene spans
/// decimetres (the bundled ones 0.2 m, the arm's reach 0.05 m); 10 m is fifty times
/// that and keeps the spacing of doubles (2e-15 m at 10 m) far below the planners'
/// 1e-9 m tolerances. The OMPL state-space bounds are built from these coordinates:
/// at 1e16 m they lose every digit and OMPL throws. The same bound as a plan's
/// coordinates (limits::kCoordinate), so that every scene can be planned in.
inline constexpr double kMaxSceneCoordinate = limits::kCoordinate.hi;

/// Vertices of one scene obstacle. Planning time grows with the square of an
/// obstacle's vertex count; measured on 2 shared cores (docs/decisions.md,
/// 2026-12-22): 2 000 vertices add under 0.5 s to a plan, 10 000 took 7 to 10 s,
/// 100 000 over 100 s. 2 000 keeps one obstacle's share of a plan under a second.
inline constexpr std::size_t kMaxObstacleVertices = 2'000;

/// Obstacles in one scene, and vertices in all of them together: ten obstacles of
/// 2 000 vertices planned in 2.5 s (analytic) and 3.2 s (ompl:RRT).
inline constexpr std::size_t kMaxObstacles = 1'000;
inline constexpr std::size_t kMaxSceneVertices = 20'000;

// --- arm files -------------------------------------------------------------------

/// m: link_a, finger1_offset, a base point and reach_tolerance: a tabletop arm, within
/// the scene's coordinates.
inline constexpr double kMaxArmLength = kMaxSceneCoordinate;

/// kg: the mass of one moving part of the arm (end-effector, link a), at least 0: a
/// tabletop direct-drive arm's parts weigh grams, and 10 kg is far beyond its motors.
inline constexpr double kMaxArmPartMass = 10.0;

/// The IQUART bus addresses a module id from 0 to 63.
inline constexpr int kMaxModuleId = 63;

/// bit/s: the serial link's baud rate; the FTDI USB-UART bridges run from 300 bit/s to
/// 3 Mbit/s (the IQ controllers default to 115200).
inline constexpr double kMinBaud = 300.0;
inline constexpr double kMaxBaud = 3'000'000.0;

/// The angle controllers' gains the host sets (arm file `angle_control`). N m/rad: a
/// stiffness below 0.01 cannot hold the arm's own weight within a turn, one above 1000
/// makes the 0.5 N m torque window narrower than the 12-bit encoder's count (1.5 mrad).
inline constexpr double kMinAngleKp = 0.01;
inline constexpr double kMaxAngleKp = 1000.0;
/// N m s/rad: damping above 100 would take the whole torque limit at 5 mrad/s.
inline constexpr double kMaxAngleKd = 100.0;
/// s: the controllers' own timeout. Below 10 ms a 115200-baud line cannot keep it alive
/// (a command cycle is ~5 ms); above 10 s a host that dies leaves the arm pushing that long.
inline constexpr double kMinControllerTimeout = 0.01;
inline constexpr double kMaxControllerTimeout = 10.0;

/// rad: |min| and |max| of a joint: two turns either way. A joint beyond that winds
/// its cables; and the planners sample the whole range, so a range of 1e300 rad
/// leaves no sample near the useful angles.
inline constexpr double kMaxJointAngle = 4.0 * 3.141592653589793;

/// rad/s and rad/s^2: joint speed and acceleration limits. The minimum keeps a
/// trajectory over a joint range (at most 8 pi rad) under a day and its samples at
/// the default 100 Hz under the trajectory's sample cap; the maximum is far above any
/// motor (a direct-drive motor turns at a few hundred rad/s).
inline constexpr double kMinJointSpeed = 1e-3;
inline constexpr double kMaxJointSpeed = 1e4;
inline constexpr double kMinJointAcceleration = 1e-3;
inline constexpr double kMaxJointAcceleration = 1e6;

// --- cell files ------------------------------------------------------------------

/// m: |x|, |y|, |z| of a cell's plane origin and tool offset. A robot's workspace spans
/// a metre or two (a Sawyer reaches 1.26 m); the scene's bound keeps the same spacing
/// of doubles far below the plan's tolerances.
inline constexpr double kMaxCellCoordinate = kMaxSceneCoordinate;

/// A cell frame's axes are each of length 1, and each pair's dot product 0, within
/// this. Seven decimals typed (0.7071068) are within 1e-7; three (0.707) are 3e-4 off
/// and refused: a 3e-4 rad tilt puts the tool 0.3 mm off at 1 m from the base.
inline constexpr double kCellAxisTolerance = 1e-6;

// --- the command line ------------------------------------------------------------

/// s: `plan --time`, in (0, kMaxPlanTime]. Eleven days; beyond about 9.2e9 s the
/// planner's clock overflows and the search stops at once.
inline constexpr double kMaxPlanTime = 1e6;

/// `simulate --trials` in [1, kMaxTrials] (monte_carlo.h keeps one small result per trial).
inline constexpr int kMaxTrials = tippick::kMaxTrials;

/// m: `simulate --noise` com and finger at most this (monte_carlo.h says why).
inline constexpr double kMaxNoiseOffset = tippick::kMaxNoiseOffset;

/// `simulate --time-scale` in [1, kMaxTimeScale]: the replay steps 0.5 ms at a time,
/// so a plan of limits::kTime's 600 s at 100 times slower is 1.2e8 steps, the most
/// a replay may take (limits.h gives kTime by this bound).
inline constexpr double kMaxTimeScale = 100.0;

/// `simulate --threads` in [0, kMaxThreads] (0: one per core).
inline constexpr int kMaxThreads = 256;

/// `bench --shard I/N`: N in [1, kMaxShards].
inline constexpr long long kMaxShards = 1'000'000;

/// Hz: `trajectory --rate` in [kMinRate, kMaxRate]. 10 kHz is a fast motor controller;
/// with the trajectory's cap of 10 million samples it leaves 1000 s of motion.
inline constexpr double kMinRate = 1.0;
inline constexpr double kMaxRate = 1e4;

/// End-effector limits of `trajectory`: --max-speed (m/s), --max-accel (m/s^2),
/// --max-angular-speed (rad/s), --max-angular-accel (rad/s^2) are at least these. A
/// plan's path is well under 1 m and 10 rad, so the slowest motion they allow lasts
/// under a few hours; at 1e-300 the interval times round to zero.
inline constexpr double kMinLinearSpeed = 1e-4;
inline constexpr double kMinLinearAcceleration = 1e-4;
inline constexpr double kMinAngularSpeed = 1e-3;
inline constexpr double kMinAngularAcceleration = 1e-3;

}  // namespace tippick::input_limits
