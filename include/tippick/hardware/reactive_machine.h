#pragma once
/// The paper's reactive state machines (Sec. V-B; Fig. 6 picking, Fig. 8 placing): states
/// switched by guards on the sensed motor angles and torques, one sample at a time, each
/// state naming the motion the arm should make. Independent of the transport: the caller
/// turns the motion into set points and feeds back what the motors report.

#include <vector>

#include "tippick/types.h"

namespace tippick {

/// The guards' thresholds, N m and rad (docs/hardware.md, "Reactive state machine").
struct GuardSet {
  double a_tau_m2 = 0.12;      ///< A0, A1: tau_M2 above this (the second finger touches)
  double theta_m1_zero = 0.0;  ///< rad: the M1 angle the paper calls 0 (where picking starts)
  /// rad: |theta_M1 - theta_m1_zero| within this is "= 0" (A0), above it "> 0" (A1)
  double theta_m1_zero_tolerance = 0.02;
  double b0_load = 0.04;  ///< B0: tau_M1 + tau_M2 - tau_M below this (CoM above the pivot)
  double b1_load = 0.35;  ///< B1: tau_M1 + tau_M2 - tau_M above this ...
  double b1_theta_m1_max = kPi / 2;  ///< ... and theta_M1 - theta_m1_zero below this, rad
  double c0_tau_m2 = 0.085;          ///< C0: tau_M2 above this (the regrasp is done)
  /// D0: tau_M2 below this in Lift (the lift failed); placing: the finger has let go
  double d0_tau_m2 = 0.06;
  double touchdown_load = 0.57;  ///< placing's D0: tau_M1 + tau_M2 - tau_M below this
};

/// The paper's hand-found thresholds (Sec. V-B), with theta_M1 "= 0" read as within 0.02 rad.
GuardSet PaperGuards();

/// Which sequence the machine runs.
enum class ReactiveTask { kPicking, kPlacing };

/// A state of either machine; kDone, kTimedOut and kFailed are final.
enum class ReactiveState {
  kRegraspCcw,  ///< M2 alone turns CCW: the end-effector rotates about finger 1
  kTip,         ///< both motors turn together (CCW picking, CW placing)
  kRegraspCw,   ///< M2 alone turns CW
  kLift,        ///< M1 alone raises the end-effector (picking's last state)
  kTouchdown,   ///< M1 alone lowers the end-effector (placing's first state)
  kDone,        ///< picking: the lift held; placing: the finger released. Hold.
  kTimedOut,    ///< a state waited longer than its timeout for its guard. Coast.
  kFailed,      ///< picking: the lift failed more often than max_retries allows. Coast.
};

/// What made the machine change state.
enum class ReactiveGuard {
  kNone,
  kA0,         ///< tau_M2 > a_tau_m2 and theta_M1 = 0
  kA1,         ///< tau_M2 > a_tau_m2 and theta_M1 > 0 (the retry)
  kB0,         ///< load < b0_load: the CoM is above the pivot
  kB1,         ///< load > b1_load and theta_M1 < b1_theta_m1_max
  kC0,         ///< tau_M2 > c0_tau_m2
  kD0,         ///< in Lift, tau_M2 < d0_tau_m2: the lift failed
  kTouchdown,  ///< placing's D0: load < touchdown_load
  kFlat,       ///< placing: theta_M1 = 0 again, the tip is undone
  kReleased,   ///< placing: tau_M2 < d0_tau_m2, the finger no longer carries the object
  kLiftHeld,   ///< picking: Lift lasted lift_hold_s without D0
  kTimeout,    ///< the state's timeout passed
  kRetries,    ///< D0 after max_retries retries
};

/// The kinds of motion a state asks for.
enum class MotionKind { kRegrasp, kTip, kLift, kHold, kCoast };

/// The motion a state asks of the arm: M1, M2 angular rates (rad/s, CCW positive) for
/// kRegrasp, kTip and kLift; kHold keeps the last set points, kCoast lets both motors go.
struct MotionPrimitive {
  MotionKind kind = MotionKind::kHold;
  double omega_m1 = 0.0;  ///< rad/s
  double omega_m2 = 0.0;  ///< rad/s
};

/// Per-state timeouts, s: the longest a state waits for its guard.
struct ReactiveTimeouts {
  double regrasp_ccw_s = 10.0;
  double tip_s = 15.0;
  double regrasp_cw_s = 10.0;
  double touchdown_s = 10.0;
  /// Lift without D0 this long is a successful pick (kDone), not a timeout
  double lift_hold_s = 2.0;
};

/// Everything but the thresholds.
struct ReactiveOptions {
  /// tau_M: the sum of both motors' no-load torques, N m, measured before contact
  double tau_no_load = 0.0;
  /// a guard fires after holding on this many consecutive samples (30 ms at 100 Hz)
  int debounce_samples = 3;
  int max_retries = 3;  ///< picking: D0 this many times re-enters Regrasp CCW; once more is kFailed
  double regrasp_rate = 0.3;  ///< rad/s of M2 in a regrasp
  double tip_rate = 0.2;      ///< rad/s of both motors in a tip
  double lift_rate = 0.2;     ///< rad/s of M1 in a lift (touchdown: the opposite sign)
  ReactiveTimeouts timeouts;
};

/// One sensed sample.
struct ReactiveSample {
  double t = 0.0;         ///< s, monotonic, non-decreasing
  double theta_m1 = 0.0;  ///< rad
  double theta_m2 = 0.0;  ///< rad
  double tau_m1 = 0.0;    ///< N m, sensed
  double tau_m2 = 0.0;    ///< N m, sensed
};

/// What one sample did.
struct ReactiveStep {
  ReactiveState state = ReactiveState::kRegraspCcw;  ///< the state after the sample
  ReactiveGuard fired = ReactiveGuard::kNone;        ///< what changed the state; kNone if nothing
  MotionPrimitive motion;                            ///< what `state` asks of the arm
};

/// A state change, for logs and plots.
struct ReactiveTransition {
  double t = 0.0;  ///< s, the sample that fired it
  ReactiveState from = ReactiveState::kRegraspCcw;
  ReactiveState to = ReactiveState::kRegraspCcw;
  ReactiveGuard guard = ReactiveGuard::kNone;
};

/// The state machine of Fig. 6 (picking, starting in Regrasp CCW with one finger
/// touching) or of Fig. 8 (placing, starting in Touchdown with the object held).
/// Throws std::invalid_argument on options it cannot run (debounce < 1, a negative
/// timeout or rate) and on a sample earlier than the one before.
class ReactiveMachine {
 public:
  ReactiveMachine(ReactiveTask task, const GuardSet& guards, const ReactiveOptions& options = {});

  /// Takes one sample; returns the state after it and, on a change, the guard that fired.
  ReactiveStep Step(const ReactiveSample& sample);

  ReactiveState state() const { return state_; }
  bool finished() const;
  MotionPrimitive motion() const { return MotionFor(state_); }
  int retries() const { return retries_; }
  const std::vector<ReactiveTransition>& transitions() const { return transitions_; }

  /// The motion `state` asks for in this machine's task.
  MotionPrimitive MotionFor(ReactiveState state) const;

 private:
  ReactiveGuard Evaluate(const ReactiveSample& s) const;
  ReactiveGuard Debounced(ReactiveGuard candidate);
  void Enter(ReactiveState next, ReactiveGuard guard, double t);
  ReactiveState Next(ReactiveGuard guard) const;
  double Timeout(ReactiveState state) const;

  ReactiveTask task_;
  GuardSet guards_;
  ReactiveOptions options_;
  ReactiveState state_;
  bool started_ = false;
  double last_t_ = 0.0;
  double entered_t_ = 0.0;
  ReactiveGuard pending_ = ReactiveGuard::kNone;
  int pending_count_ = 0;
  int retries_ = 0;
  bool regrasped_ = false;  ///< placing: the regrasp after the first tip is done
  std::vector<ReactiveTransition> transitions_;
};

/// The names as logs write them: "regrasp_ccw", "tip", ...; "A0", "B1", "touchdown", ...
const char* ToString(ReactiveState state);
const char* ToString(ReactiveGuard guard);

}  // namespace tippick
