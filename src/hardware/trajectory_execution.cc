#include "tippick/hardware/trajectory_execution.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "tippick/hardware/clock.h"
#include "tippick/hardware/device_error.h"

namespace tippick {
namespace {

std::string Rad(double v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << v << " rad";
  return s.str();
}

std::string Nm(double v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << v << " N m";
  return s.str();
}

// The trajectory's view at motion time t: set points, predicted torques, the step.
struct Target {
  Vec2 q = Vec2::Zero();
  Vec2 tau = Vec2::Zero();
  int step = -1;
  std::string state;
};

Target TargetAt(const PlanTrajectory& timed, double t) {
  Target target;
  target.q = timed.trajectory.Position(t);
  target.tau = TorqueAt(timed, t);
  target.step = StepAt(timed, t);
  target.state = StepStateAt(timed, t);
  return target;
}

class Run {
 public:
  Run(JointServo& servo, const PlanTrajectory& timed, const TrajectoryExecutionOptions& o,
      const std::atomic<int>& stop, const ExecutionClock& clock)
      : servo_(servo), timed_(timed), o_(o), stop_(stop), clock_(clock) {
    record_.torque_limit = o.torque_limit;
  }

  ExecutionRecord Go() {
    try {
      if (!CheckStart()) return Finish();
      const double t0 = clock_.now();
      const double duration = timed_.trajectory.duration() / o_.speed;
      const double period = 1.0 / o_.rate_hz;
      for (long k = 0;; ++k) {
        const double t = std::min(static_cast<double>(k) * period, duration + o_.hold_s);
        clock_.sleep_until(t0 + t);
        if (Stopped()) return Finish();
        const bool holding = t > duration;
        Target target = TargetAt(timed_, std::min(t, duration) * o_.speed);
        if (holding) target.state = "hold", target.step = -1;
        if (!Tick(t, target)) return Finish();
        if (t >= duration + o_.hold_s) break;
      }
    } catch (const DeviceError& e) {
      record_.outcome = e.kind() == DeviceErrorKind::kNotResponding ? ExecutionOutcome::kNotResponding
                                                                     : ExecutionOutcome::kIoError;
      record_.reason = e.what();
      return Finish();
    }
    return std::move(record_);
  }

 private:
  bool Stopped() {
    if (stop_.load() == 0) return false;
    record_.outcome = ExecutionOutcome::kInterrupted;
    record_.reason = "interrupted by signal " + std::to_string(stop_.load());
    return true;
  }

  // The arm must stand where the trajectory starts: streaming from elsewhere would
  // jump to the first set point.
  bool CheckStart() {
    const ServoReading r = servo_.Read();
    const Vec2 q0 = timed_.trajectory.Position(0.0);
    const Vec2 off = r.q - q0;
    if (off.cwiseAbs().maxCoeff() <= o_.start_tolerance) return true;
    record_.outcome = ExecutionOutcome::kAborted;
    record_.reason = "the arm stands at (" + Rad(r.q.x()) + ", " + Rad(r.q.y()) + "), the plan starts at (" +
                     Rad(q0.x()) + ", " + Rad(q0.y()) + "): move it to the plan's first pose first";
    return false;
  }

  // One command and the guards on its reading; false when the run must end.
  bool Tick(double t, const Target& target) {
    const ServoReading r = servo_.Command(target.q);
    ExecutionSample s;
    s.t = t;
    s.state = target.state;
    s.step = target.step;
    s.q_set = r.q_sent;
    s.q_measured = r.q;
    s.omega_measured = r.omega;
    s.tau_measured = r.tau;
    s.tau_predicted = target.tau;
    s.clamped = r.clamped;
    record_.samples.push_back(s);
    for (int m = 0; m < 2; ++m) {
      const double miss = std::abs(target.q[m] - r.q[m]);
      if (miss > o_.tracking_limit) {
        return Abort("M" + std::to_string(m + 1) + " is " + Rad(miss) + " off its trajectory at t = " +
                     std::to_string(t).substr(0, 6) + " s (limit " + Rad(o_.tracking_limit) + ")");
      }
    }
    return TorqueHolds(t, target, r);
  }

  bool TorqueHolds(double t, const Target& target, const ServoReading& r) {
    for (int m = 0; m < 2; ++m) {
      const double bound = o_.torque_error * std::abs(target.tau[m]) + o_.torque_slack;
      const double off = std::abs(r.tau[m] - target.tau[m]);
      if (off <= bound) {
        off_since_[m] = -1.0;
        continue;
      }
      if (off_since_[m] < 0.0) off_since_[m] = t;
      if (t - off_since_[m] >= o_.torque_slack_time) {
        return Abort("M" + std::to_string(m + 1) + " senses " + Nm(r.tau[m]) + " where the plan predicts " +
                     Nm(target.tau[m]) + " (more than " + Nm(bound) + " apart for " +
                     std::to_string(o_.torque_slack_time).substr(0, 4) + " s)");
      }
    }
    return true;
  }

  bool Abort(const std::string& reason) {
    record_.outcome = ExecutionOutcome::kAborted;
    record_.reason = reason;
    return false;
  }

  ExecutionRecord Finish() {
    servo_.Stop();
    if (!record_.samples.empty()) {
      ExecutionSample last = record_.samples.back();
      last.state = "stop";
      last.step = -1;
      record_.samples.push_back(last);
    }
    return std::move(record_);
  }

  JointServo& servo_;
  const PlanTrajectory& timed_;
  const TrajectoryExecutionOptions& o_;
  const std::atomic<int>& stop_;
  const ExecutionClock& clock_;
  ExecutionRecord record_;
  double off_since_[2] = {-1.0, -1.0};
};

}  // namespace

std::string StepStateAt(const PlanTrajectory& timed, double t) {
  const int step = StepAt(timed, t);
  if (step < 0 || step >= static_cast<int>(timed.step_kinds.size())) return "move";
  return ToString(timed.step_kinds[static_cast<std::size_t>(step)]);
}

ExecutionRecord PredictedExecution(const PlanTrajectory& timed, const TrajectoryExecutionOptions& options) {
  ExecutionRecord record;
  record.torque_limit = options.torque_limit;
  for (double t : SampleTimes(timed.trajectory.duration(), options.rate_hz)) {
    const Target target = TargetAt(timed, t);
    ExecutionSample s;
    s.t = t;
    s.state = target.state;
    s.step = target.step;
    s.q_set = s.q_measured = target.q;
    s.omega_measured = timed.trajectory.Velocity(t);
    s.tau_predicted = s.tau_measured = target.tau;
    record.samples.push_back(s);
  }
  return record;
}

ExecutionClock SteadyExecutionClock() {
  // SteadyClock's seconds are std::chrono::steady_clock's since its epoch.
  using Steady = std::chrono::steady_clock;
  ExecutionClock clock;
  clock.now = SteadyClock();
  clock.sleep_until = [](double t) {
    std::this_thread::sleep_until(Steady::time_point(std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(t))));
  };
  return clock;
}

ExecutionRecord ExecuteTrajectory(JointServo& servo, const PlanTrajectory& timed,
                                  const TrajectoryExecutionOptions& options, const std::atomic<int>& stop,
                                  const ExecutionClock& clock) {
  return Run(servo, timed, options, stop, clock).Go();
}

}  // namespace tippick
