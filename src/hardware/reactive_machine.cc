#include "tippick/hardware/reactive_machine.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tippick {

GuardSet PaperGuards() { return GuardSet{}; }

namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("reactive machine: " + what);
}

bool IsFinal(ReactiveState state) {
  return state == ReactiveState::kDone || state == ReactiveState::kTimedOut ||
         state == ReactiveState::kFailed;
}

}  // namespace

ReactiveMachine::ReactiveMachine(ReactiveTask task, const GuardSet& guards,
                                 const ReactiveOptions& options)
    : task_(task),
      guards_(guards),
      options_(options),
      state_(task == ReactiveTask::kPicking ? ReactiveState::kRegraspCcw
                                            : ReactiveState::kTouchdown) {
  Require(options.debounce_samples >= 1, "debounce_samples must be at least 1");
  Require(options.max_retries >= 0, "max_retries must not be negative");
  Require(guards.theta_m1_zero_tolerance >= 0.0, "theta_m1_zero_tolerance must not be negative");
  Require(options.regrasp_rate >= 0.0 && options.tip_rate >= 0.0 && options.lift_rate >= 0.0,
          "rates must not be negative");
  const ReactiveTimeouts& to = options.timeouts;
  Require(to.regrasp_ccw_s >= 0.0 && to.tip_s >= 0.0 && to.regrasp_cw_s >= 0.0 &&
              to.touchdown_s >= 0.0 && to.lift_hold_s >= 0.0,
          "timeouts must not be negative");
}

bool ReactiveMachine::finished() const { return IsFinal(state_); }

MotionPrimitive ReactiveMachine::MotionFor(ReactiveState state) const {
  // Placing tips the other way.
  const double sign = task_ == ReactiveTask::kPicking ? 1.0 : -1.0;
  const double r = options_.regrasp_rate, tip = options_.tip_rate, lift = options_.lift_rate;
  switch (state) {
    case ReactiveState::kRegraspCcw:
      return {MotionKind::kRegrasp, 0.0, r};
    case ReactiveState::kRegraspCw:
      return {MotionKind::kRegrasp, 0.0, -r};
    case ReactiveState::kTip:
      return {MotionKind::kTip, sign * tip, sign * tip};
    case ReactiveState::kLift:
      return {MotionKind::kLift, lift, 0.0};
    case ReactiveState::kTouchdown:
      return {MotionKind::kLift, -lift, 0.0};
    case ReactiveState::kDone:
      return {MotionKind::kHold, 0.0, 0.0};
    case ReactiveState::kTimedOut:
    case ReactiveState::kFailed:
      return {MotionKind::kCoast, 0.0, 0.0};
  }
  return {MotionKind::kCoast, 0.0, 0.0};
}

double ReactiveMachine::Timeout(ReactiveState state) const {
  const ReactiveTimeouts& to = options_.timeouts;
  switch (state) {
    case ReactiveState::kRegraspCcw:
      return to.regrasp_ccw_s;
    case ReactiveState::kTip:
      return to.tip_s;
    case ReactiveState::kRegraspCw:
      return to.regrasp_cw_s;
    case ReactiveState::kLift:
      return to.lift_hold_s;
    case ReactiveState::kTouchdown:
      return to.touchdown_s;
    default:
      return 0.0;
  }
}

// The first guard of the state's out-edges that holds on this sample (kNone if none does).
ReactiveGuard ReactiveMachine::Evaluate(const ReactiveSample& s) const {
  const GuardSet& g = guards_;
  const double load = s.tau_m1 + s.tau_m2 - options_.tau_no_load;
  const double dtheta = s.theta_m1 - g.theta_m1_zero;
  const bool at_zero = std::abs(dtheta) <= g.theta_m1_zero_tolerance;
  const bool picking = task_ == ReactiveTask::kPicking;
  switch (state_) {
    case ReactiveState::kRegraspCcw:
      if (!picking) return s.tau_m2 > g.c0_tau_m2 ? ReactiveGuard::kC0 : ReactiveGuard::kNone;
      if (s.tau_m2 > g.a_tau_m2 && at_zero) return ReactiveGuard::kA0;
      if (s.tau_m2 > g.a_tau_m2 && dtheta > g.theta_m1_zero_tolerance) return ReactiveGuard::kA1;
      return ReactiveGuard::kNone;
    case ReactiveState::kTip:
      if (picking || !regrasped_) {
        if (load < g.b0_load) return ReactiveGuard::kB0;
      }
      if (picking && load > g.b1_load && dtheta < g.b1_theta_m1_max) return ReactiveGuard::kB1;
      if (!picking && regrasped_ && at_zero) return ReactiveGuard::kFlat;
      return ReactiveGuard::kNone;
    case ReactiveState::kRegraspCw:
      if (picking) return s.tau_m2 > g.c0_tau_m2 ? ReactiveGuard::kC0 : ReactiveGuard::kNone;
      return s.tau_m2 < g.d0_tau_m2 ? ReactiveGuard::kReleased : ReactiveGuard::kNone;
    case ReactiveState::kLift:
      return s.tau_m2 < g.d0_tau_m2 ? ReactiveGuard::kD0 : ReactiveGuard::kNone;
    case ReactiveState::kTouchdown:
      return load < g.touchdown_load ? ReactiveGuard::kTouchdown : ReactiveGuard::kNone;
    default:
      return ReactiveGuard::kNone;
  }
}

// Counts the consecutive samples on which the same guard held; fires it on the Nth.
ReactiveGuard ReactiveMachine::Debounced(ReactiveGuard candidate) {
  if (candidate == ReactiveGuard::kNone || candidate != pending_) {
    pending_ = candidate;
    pending_count_ = candidate == ReactiveGuard::kNone ? 0 : 1;
  } else {
    ++pending_count_;
  }
  return pending_count_ >= options_.debounce_samples ? pending_ : ReactiveGuard::kNone;
}

ReactiveState ReactiveMachine::Next(ReactiveGuard guard) const {
  switch (guard) {
    case ReactiveGuard::kA0:
    case ReactiveGuard::kA1:
    case ReactiveGuard::kTouchdown:
      return ReactiveState::kTip;
    case ReactiveGuard::kB0:
      return task_ == ReactiveTask::kPicking ? ReactiveState::kRegraspCw
                                             : ReactiveState::kRegraspCcw;
    case ReactiveGuard::kB1:
      return ReactiveState::kLift;
    case ReactiveGuard::kC0:
      return ReactiveState::kTip;
    case ReactiveGuard::kD0:
      return ReactiveState::kRegraspCcw;
    case ReactiveGuard::kFlat:
      return ReactiveState::kRegraspCw;
    case ReactiveGuard::kReleased:
    case ReactiveGuard::kLiftHeld:
      return ReactiveState::kDone;
    case ReactiveGuard::kTimeout:
      return ReactiveState::kTimedOut;
    case ReactiveGuard::kRetries:
      return ReactiveState::kFailed;
    case ReactiveGuard::kNone:
      break;
  }
  return state_;
}

void ReactiveMachine::Enter(ReactiveState next, ReactiveGuard guard, double t) {
  transitions_.push_back({t, state_, next, guard});
  if (guard == ReactiveGuard::kD0) ++retries_;
  if (guard == ReactiveGuard::kC0 && task_ == ReactiveTask::kPlacing) regrasped_ = true;
  state_ = next;
  entered_t_ = t;
  pending_ = ReactiveGuard::kNone;
  pending_count_ = 0;
}

ReactiveStep ReactiveMachine::Step(const ReactiveSample& sample) {
  if (started_ && !(sample.t >= last_t_)) {
    throw std::invalid_argument("reactive machine: sample time " + std::to_string(sample.t) +
                                " s is before the previous one, " + std::to_string(last_t_) + " s");
  }
  if (!started_) entered_t_ = sample.t;
  started_ = true;
  last_t_ = sample.t;
  if (finished()) return {state_, ReactiveGuard::kNone, motion()};

  ReactiveGuard fired = Debounced(Evaluate(sample));
  if (fired == ReactiveGuard::kD0 && retries_ >= options_.max_retries)
    fired = ReactiveGuard::kRetries;
  if (fired == ReactiveGuard::kNone && sample.t - entered_t_ > Timeout(state_)) {
    fired = state_ == ReactiveState::kLift ? ReactiveGuard::kLiftHeld : ReactiveGuard::kTimeout;
  }
  if (fired != ReactiveGuard::kNone) Enter(Next(fired), fired, sample.t);
  return {state_, fired, motion()};
}

const char* ToString(ReactiveState state) {
  switch (state) {
    case ReactiveState::kRegraspCcw:
      return "regrasp_ccw";
    case ReactiveState::kTip:
      return "tip";
    case ReactiveState::kRegraspCw:
      return "regrasp_cw";
    case ReactiveState::kLift:
      return "lift";
    case ReactiveState::kTouchdown:
      return "touchdown";
    case ReactiveState::kDone:
      return "done";
    case ReactiveState::kTimedOut:
      return "timed_out";
    case ReactiveState::kFailed:
      return "failed";
  }
  return "?";
}

const char* ToString(ReactiveGuard guard) {
  switch (guard) {
    case ReactiveGuard::kNone:
      return "";
    case ReactiveGuard::kA0:
      return "A0";
    case ReactiveGuard::kA1:
      return "A1";
    case ReactiveGuard::kB0:
      return "B0";
    case ReactiveGuard::kB1:
      return "B1";
    case ReactiveGuard::kC0:
      return "C0";
    case ReactiveGuard::kD0:
      return "D0";
    case ReactiveGuard::kTouchdown:
      return "D0_touchdown";
    case ReactiveGuard::kFlat:
      return "flat";
    case ReactiveGuard::kReleased:
      return "released";
    case ReactiveGuard::kLiftHeld:
      return "lift_held";
    case ReactiveGuard::kTimeout:
      return "timeout";
    case ReactiveGuard::kRetries:
      return "retries";
  }
  return "?";
}

}  // namespace tippick
