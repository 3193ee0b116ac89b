#pragma once
/// What an execution on the arm did, sample by sample: the record `tippick execute`
/// logs as CSV and plots as the paper's Fig. 7 (io/execution_plot.h).

#include <string>
#include <vector>

#include "tippick/types.h"

namespace tippick {

/// How an execution ended; the CLI maps each to its exit code (docs/spec/cli.md).
enum class ExecutionOutcome {
  kDone,           ///< the motion ran to its end and was held (exit 0)
  kAborted,        ///< a guard stopped it: tracking or torque out of bounds (exit 1)
  kNotResponding,  ///< the motors stopped answering, or their replies were unusable (exit 69)
  kIoError,        ///< the serial device failed (exit 74)
  kInterrupted,    ///< SIGINT or SIGTERM (exit 130 or 143)
};

/// The outcome's name as the log and messages write it: "done", "aborted", ...
const char* ToString(ExecutionOutcome outcome);

/// One control tick.
struct ExecutionSample {
  double t = 0.0;           ///< s since the motion started (monotonic clock)
  std::string state;        ///< what runs: a plan step's kind ("tip", "regrasp", "lift", ...), "hold", "stop"
  int step = -1;            ///< the plan step's index; -1 in "hold" and "stop"
  Vec2 q_set = Vec2::Zero();          ///< set points sent to M1, M2 (after the safety clamp), rad
  Vec2 q_measured = Vec2::Zero();     ///< angles read back, rad
  Vec2 omega_measured = Vec2::Zero(); ///< speeds read back, rad/s
  Vec2 tau_measured = Vec2::Zero();   ///< torque estimates read back, N m
  Vec2 tau_predicted = Vec2::Zero();  ///< the plan's predicted torques at this time, N m
  bool clamped = false;               ///< the safety layer changed a set point
};

/// A whole run.
struct ExecutionRecord {
  std::vector<ExecutionSample> samples;
  double torque_limit = 0.5;  ///< N m, the arm's
  ExecutionOutcome outcome = ExecutionOutcome::kDone;
  std::string reason;         ///< one line; why it stopped when not done
};

}  // namespace tippick
