#pragma once
/// Time parameterisation of a plan's waypoints for playback: in end-effector
/// coordinates, or in the joint angles of the direct-drive arm (kinematics/dd_arm.h).

#include <Eigen/Core>
#include <array>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "tippick/kinematics/dd_arm.h"
#include "tippick/planning/plan.h"

namespace tippick {

/// A C1 motion through knots: between two knots each coordinate is the cubic
/// Hermite piece fixed by the knots' positions and velocities. Times in s.
class Trajectory {
 public:
  /// A single knot at the origin of a 0-dimensional space.
  Trajectory();
  /// Throws std::invalid_argument unless sizes agree, there is a knot, times start at
  /// 0 and strictly increase, and every value is finite.
  Trajectory(std::vector<double> times, std::vector<Eigen::VectorXd> positions,
             std::vector<Eigen::VectorXd> velocities);

  int dimension() const { return static_cast<int>(positions_.front().size()); }
  double duration() const { return times_.back(); }
  const std::vector<double>& knot_times() const { return times_; }
  const std::vector<Eigen::VectorXd>& knot_positions() const { return positions_; }
  const std::vector<Eigen::VectorXd>& knot_velocities() const { return velocities_; }

  /// State at time t, clamped to [0, duration]; at a knot, Acceleration is the
  /// following piece's (the last piece's at the end).
  Eigen::VectorXd Position(double t) const;
  Eigen::VectorXd Velocity(double t) const;
  Eigen::VectorXd Acceleration(double t) const;

  /// Exact maxima of |velocity| and |acceleration| of each coordinate over the motion.
  Eigen::VectorXd PeakSpeed() const;
  Eigen::VectorXd PeakAcceleration() const;

 private:
  // Index of the piece holding t (already clamped); -1 when there is a single knot.
  int Piece(double t) const;

  std::vector<double> times_;
  std::vector<Eigen::VectorXd> positions_;
  std::vector<Eigen::VectorXd> velocities_;
};

/// Speed and acceleration limits per coordinate, each > 0 (TimePath: also finite;
/// TimeAtPlanTimes: infinity is no limit).
struct CoordinateLimits {
  Eigen::VectorXd max_speed;
  Eigen::VectorXd max_acceleration;
};

/// A timed path and when it passes each of the points it was made from.
struct TimedPath {
  Trajectory trajectory;
  std::vector<double> point_times;  ///< s, one per input point
};

/// Times the path through `points` so that no coordinate exceeds its limits. The
/// motion starts and ends at rest and passes every point exactly; between two points
/// each coordinate is monotone (a Fritsch-Carlson cubic), so it stays inside the box
/// the two points span and never overshoots. Consecutive equal points share a time.
/// Segment durations start at the speed limit and are stretched where a piece breaks a
/// limit, then all are scaled together, which makes the limits hold exactly.
/// Throws std::invalid_argument on empty input, mixed sizes or bad limits.
TimedPath TimePath(const std::vector<Eigen::VectorXd>& points, const CoordinateLimits& limits);

/// What TimeAtPlanTimes did to the given times.
struct StretchReport {
  int intervals = 0;            ///< pieces of the motion (waypoint intervals, repeats merged)
  int stretched = 0;            ///< of them, made longer to keep the limits
  double added_time = 0.0;      ///< s, the motion's duration minus the plan's
  double largest_factor = 1.0;  ///< the most an interval was stretched, x its planned duration
  double common_scale = 0.0;    ///< > 0: the per-interval stretch did not settle and every
                                ///< interval was then scaled by this as well
};

/// Times the path through `points` at the given `times` (the time law; non-decreasing):
/// the C1 cubic through every point at its time, each coordinate monotone between two
/// points, its knot velocities at most the smaller of the two neighbouring slopes (so no
/// point is reached faster than its interval's mean speed), at rest at both ends. Only an
/// interval on which some coordinate breaks its speed or acceleration limit is stretched,
/// by how much it breaks it, until none does; `report` says which and by how much.
/// Points at the same time and place are one knot. Throws std::invalid_argument on
/// empty or mismatched input or decreasing times.
TimedPath TimeAtPlanTimes(const std::vector<Eigen::VectorXd>& points, const std::vector<double>& times,
                          const CoordinateLimits& limits, StretchReport* report = nullptr);

/// Limits of finger 1's x, y and of phi when no arm is given. By default none: without
/// an arm the end-effector follows the plan's own times.
struct EndEffectorLimits {
  double max_linear_speed = kNoLimit;          ///< m/s, x and y each
  double max_linear_acceleration = kNoLimit;   ///< m/s^2, x and y each
  double max_angular_speed = kNoLimit;         ///< rad/s, phi
  double max_angular_acceleration = kNoLimit;  ///< rad/s^2, phi
  static constexpr double kNoLimit = std::numeric_limits<double>::infinity();
};

/// End-effector pose at each waypoint: finger 1 and the angle of finger1 -> finger2,
/// unwrapped so that phi is continuous along the plan. Throws InputError (no file
/// name; the caller adds it) when the fingers are not gripper.delta apart.
std::vector<EndEffectorPose> EndEffectorPath(const Plan& plan);

/// A plan timed for playback, or why it cannot be.
struct PlanTrajectory {
  bool ok = false;
  std::string reason;        ///< one line when not ok
  int failed_waypoint = -1;  ///< first waypoint the arm cannot take, when that is the reason
  bool joint_space = false;  ///< coordinates (theta1, theta2); else (x, y, phi) of finger 1
  DdArm arm;                 ///< with its base placed, when joint_space
  double delta = 0.0;        ///< finger distance, m
  Trajectory trajectory;
  std::vector<double> waypoint_times;  ///< s, when the motion passes each plan waypoint
  std::vector<double> plan_times;      ///< s, the plan's own time of each waypoint (from its first)
  StretchReport stretch;               ///< the intervals the limits made longer
  std::vector<int> waypoint_steps;     ///< each waypoint's index into the plan's steps
  std::vector<StepKind> step_kinds;    ///< the kind of each plan step
  std::vector<Vec2> waypoint_torques;  ///< N m, (M1, M2) at each waypoint, when joint_space
                                       ///< (PlanJointTorques, trajectory/joint_torque.h: static)
};

/// The plan's time at motion time t: piecewise linear between the waypoints' motion
/// times and their plan times (t itself where nothing was stretched).
double PlanTimeAt(const PlanTrajectory& timed, double t);

/// Joint torques (M1, M2) at motion time t, N m: the waypoints' static torques, piecewise
/// linear in time between them (so in plan time too), hence never beyond the waypoints'
/// own; zero without an arm.
Vec2 TorqueAt(const PlanTrajectory& timed, double t);

/// Index of the plan step the motion is in at time t: the step of the waypoint that ends
/// the interval holding t (the waypoint's own at a waypoint's time).
int StepAt(const PlanTrajectory& timed, double t);

/// Times a solved plan: in joint space under the arm's joint limits when `arm` is
/// given (its base placed first), else in (x, y, phi) under `limits`. The plan's own
/// waypoint times are the time law (TimeAtPlanTimes): only intervals that would break
/// a limit are stretched, and `stretch` says so. In joint space it also gives each
/// waypoint's static joint torques; it does not check them against the torque limit
/// (FindTorqueExcess does). Outcomes (plan not solved, waypoint out of reach or beyond a
/// joint limit, a waypoint no finger forces hold) are values; a malformed plan throws
/// InputError.
PlanTrajectory TimePlan(const Plan& plan, const EndEffectorLimits& limits,
                        const std::optional<DdArm>& arm);

/// 0, 1/rate, 2/rate, ... below the duration, then the duration itself. Throws
/// InputError when that would be more than 10 million samples.
std::vector<double> SampleTimes(double duration, double rate_hz);

/// CSV column names, units in the names: time_s, x_m, y_m, phi_rad, finger1_x_m,
/// finger1_y_m, finger2_x_m, finger2_y_m, then theta1_rad, theta2_rad, theta1_rad_s,
/// theta2_rad_s, tau1_nm, tau2_nm in joint space, or x_m_s, y_m_s, phi_rad_s without an
/// arm; then plan_time_s (PlanTimeAt); in joint space last step_index and step_kind
/// (StepAt: the step's index and its plan file word, "tip").
std::vector<std::string> TrajectoryColumns(const PlanTrajectory& timed);

/// One sample at time t: the numbers of TrajectoryColumns' columns in their order, every
/// column but step_kind (the word of step_index's kind, which WriteTrajectoryCsv adds).
std::vector<double> TrajectoryRow(const PlanTrajectory& timed, double t);

/// The CSV document: header, one row per SampleTimes entry; time_s and plan_time_s as
/// %.6f, step_index as a whole number, step_kind as a word, every other value as %.9f
/// (no exponents, no "-0").
std::string TrajectoryCsv(const PlanTrajectory& timed, double rate_hz);

/// Streams TrajectoryCsv to `out` row by row (a long trajectory is never held whole);
/// stops at the first row after `out` fails. The file is io's (WriteFileAtomically).
void WriteTrajectoryCsv(const PlanTrajectory& timed, double rate_hz, std::ostream& out);

/// A trajectory as read back from its CSV: what the fingers do, sample by sample.
struct TrajectorySamples {
  std::vector<double> time;                    ///< s, time_s: strictly increasing from 0
  std::vector<double> plan_time;               ///< s, plan_time_s: non-decreasing
  std::vector<std::array<Vec2, 2>> fingers;    ///< finger1 and finger2 columns, m
};

/// The samples of TrajectoryCsv text (`name` for messages); other columns (joint angles,
/// torques, steps) are read past, so a joint-space file reads as well. Throws
/// InputError(kInvalidData) naming the line for a missing column, a bad number, a row
/// of the wrong length or times that do not increase.
TrajectorySamples ParseTrajectoryCsv(const std::string& text, const std::string& name);

/// ParseTrajectoryCsv of a file; InputError(kUnreadable) when it cannot be read.
TrajectorySamples ReadTrajectoryCsv(const std::string& path);

}  // namespace tippick
