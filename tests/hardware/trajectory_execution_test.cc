#include "tippick/hardware/trajectory_execution.h"

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "hardware/bundled_arm_plan.h"
#include "tippick/hardware/device_error.h"

namespace tippick {
namespace {

// Two joints that follow their set points as first-order lags, q' = (q_sp - q) / T, in
// the simulated time of `now`; a joint may stall (stop moving) from a motion time on.
// The torque reading is the plan's prediction at the motion time (a motor exerting just
// what the plan needs), plus `torque_offset` on one motor inside windows of motion time.
class FirstOrderServo : public JointServo {
 public:
  static constexpr double kTimeConstant = 0.02;  // s

  FirstOrderServo(const PlanTrajectory& timed, const double& now, const Vec2& q_start)
      : timed_(timed), now_(now), q_(q_start), q_sp_(q_start), last_(now) {}

  ServoReading Command(const Vec2& q_set) override {
    Advance();
    if (first_command_ < 0.0) first_command_ = now_;
    ++commands;
    if (commands == throw_at_command)
      throw DeviceError(throw_kind, "fake-servo", "no reply from module 0");
    q_sp_ = q_set;
    ServoReading r = Reading();
    r.q_sent = q_set;
    return r;
  }

  ServoReading Read() override {
    Advance();
    ++reads;
    return Reading();
  }

  void Stop() noexcept override { ++stops; }

  double MotionTime() const { return first_command_ < 0.0 ? 0.0 : now_ - first_command_; }

  int commands = 0, reads = 0, stops = 0;
  int throw_at_command = -1;
  DeviceErrorKind throw_kind = DeviceErrorKind::kNotResponding;
  double stall_from[2] = {INFINITY, INFINITY};  // motion time from which a joint stays put
  int torque_motor = 0;
  double torque_offset = 0.0;  // N m, added to the reading of torque_motor ...
  std::vector<std::pair<double, double>> torque_off;  // ... for motion times in [first, second)

 private:
  void Advance() {
    const double dt = now_ - last_;
    last_ = now_;
    const double t = MotionTime();
    for (int m = 0; m < 2; ++m) {
      if (first_command_ >= 0.0 && t >= stall_from[m]) continue;
      q_[m] = q_sp_[m] + (q_[m] - q_sp_[m]) * std::exp(-dt / kTimeConstant);
    }
  }

  ServoReading Reading() const {
    ServoReading r;
    r.q = q_;
    r.q_sent = q_sp_;
    const double t = MotionTime();
    r.tau = TorqueAt(timed_, std::min(t, timed_.trajectory.duration()));
    for (const auto& [from, until] : torque_off)
      if (t >= from && t < until) r.tau[torque_motor] += torque_offset;
    return r;
  }

  const PlanTrajectory& timed_;
  const double& now_;
  Vec2 q_, q_sp_;
  double last_;
  double first_command_ = -1.0;
};

// Simulated time: sleeping only moves it on; `stop_at` raises `signal` on the stop flag
// once the clock passes it.
struct SimulatedClock {
  double now = 5.0;  // s: any origin
  std::atomic<int> stop{0};
  double stop_at = INFINITY;
  int signal = 15;
  ExecutionClock Clock() {
    ExecutionClock c;
    c.now = [this] { return now; };
    c.sleep_until = [this](double t) {
      now = std::max(now, t);
      if (now >= stop_at) stop.store(signal);
    };
    return c;
  }
};

Vec2 StartOf(const PlanTrajectory& timed) { return timed.trajectory.Position(0.0); }

// The samples before the "stop" sample a run that did not finish appends.
std::vector<ExecutionSample> Ticks(const ExecutionRecord& r) {
  REQUIRE(!r.samples.empty());
  CHECK(r.samples.back().state == "stop");
  CHECK(r.samples.back().step == -1);
  return std::vector<ExecutionSample>(r.samples.begin(), r.samples.end() - 1);
}

TEST_CASE("trajectory execution: a servo that tracks runs the plan to its end and holds",
          "[execution]") {
  const testing::ArmPlan& p = testing::BundledArmPlan();
  const PlanTrajectory& timed = p.timed;
  SimulatedClock clock;
  FirstOrderServo servo(timed, clock.now, StartOf(timed));
  TrajectoryExecutionOptions o;  // 100 Hz, 2 s hold
  const ExecutionRecord r = ExecuteTrajectory(servo, timed, o, clock.stop, clock.Clock());
  CHECK(r.outcome == ExecutionOutcome::kDone);
  CHECK(r.reason.empty());
  CHECK(servo.stops == 0);  // a done run leaves the arm holding; the caller lets go
  CHECK(r.torque_limit == o.torque_limit);

  const double duration = timed.trajectory.duration();
  const double end = duration + o.hold_s;
  // Ticks at 0, 0.01, ... below duration + hold, then at duration + hold itself.
  const std::size_t expected = static_cast<std::size_t>(std::ceil(end * o.rate_hz - 1e-6)) + 1;
  REQUIRE(r.samples.size() == expected);
  CHECK(static_cast<int>(r.samples.size()) == servo.commands);
  CHECK(r.samples.back().t == Approx(end));
  CHECK(clock.now == Approx(5.0 + end));
  for (std::size_t k = 0; k + 1 < r.samples.size(); ++k)
    CHECK(r.samples[k].t == Approx(k / o.rate_hz).margin(1e-9));

  // The set points are the trajectory's angles, then its last ones held; the state is the
  // step of the waypoint that ends the interval holding t.
  const std::vector<double>& wt = timed.waypoint_times;
  std::vector<std::string> states;
  for (const ExecutionSample& s : r.samples) {
    INFO("t = " << s.t);
    CHECK((s.q_set - timed.trajectory.Position(std::min(s.t, duration))).norm() < 1e-12);
    CHECK((s.tau_predicted - TorqueAt(timed, std::min(s.t, duration))).norm() < 1e-12);
    if (states.empty() || states.back() != s.state) states.push_back(s.state);
    if (s.t > duration + 1e-9) {
      CHECK(s.state == "hold");
      CHECK(s.step == -1);
      continue;
    }
    const std::size_t i =
        s.t <= 0.0
            ? 0
            : static_cast<std::size_t>(std::lower_bound(wt.begin(), wt.end(), s.t) - wt.begin());
    REQUIRE(i < p.plan.waypoints.size());
    CHECK(s.step == p.plan.waypoints[i].step);
    CHECK(s.state == ToString(p.plan.steps[static_cast<std::size_t>(s.step)].kind));
  }
  // approach, tip, tip, lift: the two tips are one run of "tip".
  CHECK(states == std::vector<std::string>{"approach", "tip", "lift", "hold"});
  // The lag has settled over the hold.
  CHECK((r.samples.back().q_measured - timed.trajectory.Position(duration)).norm() < 1e-6);
}

TEST_CASE("trajectory execution: at speed 2 the motion takes half as long, the hold as long",
          "[execution]") {
  const PlanTrajectory& timed = testing::BundledArmPlan().timed;
  SimulatedClock clock;
  FirstOrderServo servo(timed, clock.now, StartOf(timed));
  TrajectoryExecutionOptions o;
  o.speed = 2.0;
  o.rate_hz = 50.0;
  o.hold_s = 0.5;
  const ExecutionRecord r = ExecuteTrajectory(servo, timed, o, clock.stop, clock.Clock());
  CHECK(r.outcome == ExecutionOutcome::kDone);
  const double duration = timed.trajectory.duration();
  const double end = duration / 2 + o.hold_s;
  CHECK(r.samples.size() == static_cast<std::size_t>(std::ceil(end * o.rate_hz - 1e-6)) + 1);
  for (const ExecutionSample& s : r.samples)
    CHECK((s.q_set - timed.trajectory.Position(std::min(2 * s.t, duration))).norm() < 1e-12);
}

TEST_CASE(
    "trajectory execution: a joint that stalls aborts the run, naming its motor and the limit",
    "[execution]") {
  const PlanTrajectory& timed = testing::BundledArmPlan().timed;
  const double duration = timed.trajectory.duration();
  // The motor that moves most after a third of the motion stalls there.
  const double t_stall = duration / 3;
  Vec2 travel = Vec2::Zero();
  for (double t = t_stall; t <= duration; t += 0.001)
    travel = travel.cwiseMax(
        (timed.trajectory.Position(t) - timed.trajectory.Position(t_stall)).cwiseAbs());
  const int m = travel[1] > travel[0] ? 1 : 0;
  INFO("travel after the stall: M1 " << travel[0] << " rad, M2 " << travel[1] << " rad");
  REQUIRE(travel[m] > 0.3);

  SimulatedClock clock;
  FirstOrderServo servo(timed, clock.now, StartOf(timed));
  servo.stall_from[m] = t_stall;
  TrajectoryExecutionOptions o;
  const ExecutionRecord r = ExecuteTrajectory(servo, timed, o, clock.stop, clock.Clock());
  CHECK(r.outcome == ExecutionOutcome::kAborted);
  CHECK(servo.stops == 1);
  const std::string motor = "M" + std::to_string(m + 1);
  CHECK(r.reason.rfind(motor + " is ", 0) == 0);
  CHECK(r.reason.find("off its trajectory") != std::string::npos);
  CHECK(r.reason.find("(limit 0.150 rad)") != std::string::npos);

  // The run ends at the first tick the stalled joint is more than the limit off its set
  // point, and not before.
  const std::vector<ExecutionSample> ticks = Ticks(r);
  const double q_stuck = ticks.back().q_measured[m];
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const ExecutionSample& s = ticks[k];
    const double miss = std::abs(timed.trajectory.Position(s.t)[m] - s.q_measured[m]);
    if (k + 1 < ticks.size()) {
      CHECK(miss <= o.tracking_limit);
    } else {
      CHECK(miss > o.tracking_limit);
    }
    if (s.t >= t_stall + 0.01) CHECK(s.q_measured[m] == q_stuck);
  }
  CHECK(ticks.back().t > t_stall);
  CHECK(ticks.back().t < duration);
}

// A run of the bundled plan whose torque reading on `motor` is `offset` off the
// prediction inside the windows of motion time; how often the servo was stopped.
struct TorqueRun {
  ExecutionRecord record;
  int stops = 0;
  int off_ticks = 0;  // ticks whose reading is more than 0.5 N m off
};
TorqueRun RunWithTorqueOff(int motor, double offset,
                           const std::vector<std::pair<double, double>>& windows) {
  const PlanTrajectory& timed = testing::BundledArmPlan().timed;
  SimulatedClock clock;
  FirstOrderServo servo(timed, clock.now, StartOf(timed));
  servo.torque_motor = motor;
  servo.torque_offset = offset;
  servo.torque_off = windows;
  TorqueRun run;
  run.record =
      ExecuteTrajectory(servo, timed, TrajectoryExecutionOptions{}, clock.stop, clock.Clock());
  run.stops = servo.stops;
  for (const ExecutionSample& s : run.record.samples)
    run.off_ticks += std::abs(s.tau_measured[motor] - s.tau_predicted[motor]) > 0.5;
  return run;
}

TEST_CASE(
    "trajectory execution: a torque reading off the prediction aborts after torque_slack_time, not "
    "sooner",
    "[execution]") {
  const TrajectoryExecutionOptions o;  // 0.2 |predicted| + 0.2 N m for 0.25 s
  // 1 N m off is beyond any bound of a plan inside the 0.5 N m limit (0.2 * 0.5 + 0.2).
  const double offset = 1.0, from = 1.005;

  const TorqueRun off = RunWithTorqueOff(1, offset, {{from, from + 0.5}});
  const ExecutionRecord& r = off.record;
  CHECK(r.outcome == ExecutionOutcome::kAborted);
  CHECK(off.stops == 1);
  CHECK(r.reason.rfind("M2 senses ", 0) == 0);
  CHECK(r.reason.find("where the plan predicts") != std::string::npos);
  const std::vector<ExecutionSample> ticks = Ticks(r);
  double first_off = -1.0;
  for (const ExecutionSample& s : ticks) {
    if (first_off < 0.0 && std::abs(s.tau_measured[1] - s.tau_predicted[1]) > 0.5) first_off = s.t;
  }
  REQUIRE(first_off > 0.0);
  CHECK(first_off == Approx(1.01));
  // The tick at which it had been off for 0.25 s (one tick later when rounding makes it 0.2499...).
  CHECK(ticks.back().t - first_off >= o.torque_slack_time - 1e-9);
  CHECK(ticks.back().t - first_off <= o.torque_slack_time + 1.0 / o.rate_hz + 1e-9);

  // Off for 0.2 s (ticks 1.01 to 1.20): the run goes on to its end.
  const TorqueRun brief = RunWithTorqueOff(1, offset, {{from, from + 0.2}});
  CHECK(brief.record.outcome == ExecutionOutcome::kDone);
  CHECK(brief.stops == 0);
  CHECK(brief.off_ticks == 20);
  // Two such spells of 0.2 s with one agreeing tick between them do not add up.
  const TorqueRun twice =
      RunWithTorqueOff(0, -offset, {{from, from + 0.2}, {from + 0.21, from + 0.41}});
  CHECK(twice.record.outcome == ExecutionOutcome::kDone);
  CHECK(twice.off_ticks == 40);
}

TEST_CASE("trajectory execution: an arm away from the first pose is refused before any command",
          "[execution]") {
  const PlanTrajectory& timed = testing::BundledArmPlan().timed;
  TrajectoryExecutionOptions o;  // 0.05 rad
  SimulatedClock clock;
  FirstOrderServo away(timed, clock.now, StartOf(timed) + Vec2(0.0, 0.06));
  const ExecutionRecord r = ExecuteTrajectory(away, timed, o, clock.stop, clock.Clock());
  CHECK(r.outcome == ExecutionOutcome::kAborted);
  CHECK(away.commands == 0);
  CHECK(away.reads == 1);
  CHECK(away.stops == 1);
  CHECK(r.samples.empty());
  CHECK(r.reason.find("the plan starts at") != std::string::npos);
  CHECK(r.reason.find("move it to the plan's first pose first") != std::string::npos);

  // 0.04 rad off on M1 is inside the tolerance: the run starts and the lag takes it up.
  SimulatedClock clock2;
  FirstOrderServo near(timed, clock2.now, StartOf(timed) + Vec2(-0.04, 0.0));
  const ExecutionRecord ok = ExecuteTrajectory(near, timed, o, clock2.stop, clock2.Clock());
  CHECK(ok.outcome == ExecutionOutcome::kDone);
  CHECK(near.commands > 0);
}

TEST_CASE("trajectory execution: a stop flag ends the run interrupted and coasts the arm",
          "[execution]") {
  const PlanTrajectory& timed = testing::BundledArmPlan().timed;
  SimulatedClock clock;
  clock.stop_at = clock.now + 1.0;  // once the first second has passed
  clock.signal = 2;
  FirstOrderServo servo(timed, clock.now, StartOf(timed));
  const ExecutionRecord r =
      ExecuteTrajectory(servo, timed, TrajectoryExecutionOptions{}, clock.stop, clock.Clock());
  CHECK(r.outcome == ExecutionOutcome::kInterrupted);
  CHECK(r.reason == "interrupted by signal 2");
  CHECK(servo.stops == 1);
  const std::vector<ExecutionSample> ticks = Ticks(r);
  // The set points of 0 to 0.99 s went out; the one of 1.00 s did not.
  CHECK(ticks.size() == 100);
  CHECK(servo.commands == 100);
  CHECK(ticks.back().t == Approx(0.99));
  // The stop sample repeats the last tick's readings.
  CHECK(r.samples.back().q_measured == ticks.back().q_measured);
}

TEST_CASE("trajectory execution: a servo that stops answering ends the run not responding, coasted",
          "[execution]") {
  const PlanTrajectory& timed = testing::BundledArmPlan().timed;
  SimulatedClock clock;
  FirstOrderServo servo(timed, clock.now, StartOf(timed));
  servo.throw_at_command = 51;
  const ExecutionRecord r =
      ExecuteTrajectory(servo, timed, TrajectoryExecutionOptions{}, clock.stop, clock.Clock());
  CHECK(r.outcome == ExecutionOutcome::kNotResponding);
  CHECK(r.reason == "fake-servo: no reply from module 0");
  CHECK(servo.stops == 1);
  CHECK(Ticks(r).size() == 50);

  SimulatedClock clock2;
  FirstOrderServo broken(timed, clock2.now, StartOf(timed));
  broken.throw_at_command = 1;
  broken.throw_kind = DeviceErrorKind::kIo;
  const ExecutionRecord io =
      ExecuteTrajectory(broken, timed, TrajectoryExecutionOptions{}, clock2.stop, clock2.Clock());
  CHECK(io.outcome == ExecutionOutcome::kIoError);
  CHECK(broken.stops == 1);
  CHECK(io.samples.empty());
}

}  // namespace
}  // namespace tippick
