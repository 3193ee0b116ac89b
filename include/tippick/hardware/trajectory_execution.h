#pragma once
/// Open-loop execution of a timed plan on the direct-drive arm: the joint trajectory
/// (the one timing law, trajectory/trajectory.h) streamed as angle set points, the
/// angles and torque estimates read back and compared with the plan's, and a safe
/// stop when they leave their bounds.

#include <atomic>
#include <functional>
#include <string>

#include "tippick/hardware/execution.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick {

/// What one command to both motors returned.
struct ServoReading {
  Vec2 q_sent = Vec2::Zero();  ///< the set points as sent, after the safety layer's clamp, rad
  Vec2 q = Vec2::Zero();       ///< measured angles, rad
  Vec2 omega = Vec2::Zero();   ///< measured speeds, rad/s
  Vec2 tau = Vec2::Zero();     ///< torque estimates, N m
  bool clamped = false;        ///< the safety layer changed a set point
};

/// The two motors as the execution sees them: the safety layer (hardware/arm_driver.h)
/// on the wire, or a model in tests. Command and Read throw DeviceError on a line
/// fault; Stop (coast every motor) never throws.
class JointServo {
 public:
  virtual ~JointServo() = default;
  virtual ServoReading Command(const Vec2& q_set) = 0;
  virtual ServoReading Read() = 0;
  virtual void Stop() noexcept = 0;
};

/// Bounds and rates of a trajectory-mode execution.
struct TrajectoryExecutionOptions {
  double rate_hz = 100.0;          ///< set points per second
  double hold_s = 2.0;             ///< the last set point is held this long after the motion, s
  double speed = 1.0;              ///< trajectory seconds per second of the clock (> 1 only against armsim --speed)
  double start_tolerance = 0.05;   ///< rad: the arm must start this close to the trajectory's first angles
  double tracking_limit = 0.15;    ///< rad: |trajectory angle - measured angle| that aborts
  double torque_slack = 0.2;       ///< N m: |measured - predicted| above torque_error |predicted| + this ...
  double torque_slack_time = 0.25; ///< s: ... for this long aborts
  double torque_error = 0.2;       ///< relative error of the torque estimate (the arm file's)
  double torque_limit = 0.5;       ///< N m (the arm file's)
};

/// The kind of the plan step the motion is in at time t ("tip", "regrasp", ...), as
/// the log's state column writes it.
std::string StepStateAt(const PlanTrajectory& timed, double t);

/// The run a servo that follows `timed` exactly would log, at options.rate_hz (the
/// trajectory's samples, no hold): what `execute --dry-run` writes.
ExecutionRecord PredictedExecution(const PlanTrajectory& timed, const TrajectoryExecutionOptions& options);

/// Sleeps until a monotonic time (s) and reads it; tests give a simulated clock.
struct ExecutionClock {
  std::function<double()> now;            ///< s, monotonic
  std::function<void(double)> sleep_until;
};
/// std::chrono::steady_clock.
ExecutionClock SteadyExecutionClock();

/// Streams `timed` (joint space, with the torque columns of TrajectoryColumns) to `servo`
/// tick by tick, then holds; ends early on a guard, a device error or when `stop` becomes
/// non-zero (the signal number). The servo is stopped (coast) whenever the run ends
/// other than done; the caller stops it after a done run, when it lets go.
ExecutionRecord ExecuteTrajectory(JointServo& servo, const PlanTrajectory& timed,
                                  const TrajectoryExecutionOptions& options, const std::atomic<int>& stop,
                                  const ExecutionClock& clock);

}  // namespace tippick
