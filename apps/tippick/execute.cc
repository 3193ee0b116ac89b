// `tippick execute`: run a plan on the direct-drive arm over its serial line.

#include <cmath>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "commands.h"
#include "cooperative_stop.h"
#include "tippick/errors.h"
#include "tippick/hardware/arm_driver.h"
#include "tippick/hardware/serial_port.h"
#include "tippick/hardware/trajectory_execution.h"
#include "tippick/io/arm_file.h"
#include "tippick/io/execution_plot.h"
#include "tippick/io/output_file.h"
#include "tippick/io/plan_file.h"
#include "tippick/planning/printable.h"
#include "tippick/trajectory/joint_torque.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick::cli {
namespace {

struct ExecuteOptions {
  std::string plan_path;
  std::string port;
  std::string arm_path;
  std::string mode;
  std::optional<std::string> log_path;
  std::optional<std::string> wire_log_path;
  std::optional<std::string> plot_path;
  bool dry_run = false;
  TrajectoryExecutionOptions run;
};

// The driver as the execution sees it.
class DriverServo : public JointServo {
 public:
  explicit DriverServo(ArmDriver& driver) : driver_(driver) {}
  ServoReading Command(const Vec2& q_set) override { return Convert(driver_.Command(q_set)); }
  ServoReading Read() override { return Convert(driver_.state()); }
  void Stop() noexcept override { driver_.CoastAll(); }

 private:
  static ServoReading Convert(const ArmState& s) {
    ServoReading r;
    r.q_sent = s.q_sent;
    r.q = s.q;
    r.omega = s.w;
    r.tau = s.torque;
    r.clamped = s.clamped;
    return r;
  }
  ArmDriver& driver_;
};

int ExitCodeOf(ExecutionOutcome outcome, int signal) {
  switch (outcome) {
    case ExecutionOutcome::kDone: return kExitOk;
    case ExecutionOutcome::kAborted: return kExitNo;
    case ExecutionOutcome::kNotResponding: return kExitUnavailable;
    case ExecutionOutcome::kIoError: return kExitIoErr;
    case ExecutionOutcome::kInterrupted: return 128 + signal;
  }
  return kExitInternal;
}

void WriteOutputs(const ExecuteOptions& o, const ExecutionRecord& record, const std::string& wire) {
  if (o.log_path) WriteFileAtomically(*o.log_path, ExecutionLogCsv(record));
  if (o.wire_log_path) WriteFileAtomically(*o.wire_log_path, wire);
  if (o.plot_path) WriteFileAtomically(*o.plot_path, ExecutionPlotSvg(record, o.plan_path + " (trajectory mode)"));
}

int RunExecute(ExecuteOptions o) {
  if (!(o.run.rate_hz >= 1.0 && o.run.rate_hz <= 1000.0)) {
    ThrowInvalidData("--rate must be from 1 to 1000 set points per second, got " + std::to_string(o.run.rate_hz));
  }
  if (!(o.run.hold_s >= 0.0 && o.run.hold_s <= 600.0)) {
    ThrowInvalidData("--hold must be from 0 to 600 s, got " + std::to_string(o.run.hold_s));
  }
  if (!(o.run.speed > 0.0 && o.run.speed <= 20.0)) {
    ThrowInvalidData("--speed must be in (0, 20], got " + std::to_string(o.run.speed));
  }
  if (o.mode != "trajectory") {
    throw CLI::ValidationError("--mode", "'" + o.mode + "': this version executes in trajectory mode only");
  }
  RefuseOutputOverInput({{"--log", o.log_path.value_or("")}, {"--wire-log", o.wire_log_path.value_or("")},
                         {"--plot", o.plot_path.value_or("")}},
                        {{"PLAN", o.plan_path}, {"--arm", o.arm_path}, {"--port", o.port}});
  const Plan plan = ReadPlanForReplay(o.plan_path, false, std::cout);
  const DdArm arm = ReadArmFile(o.arm_path);
  if (plan.status != PlanStatus::kSolved) ThrowInvalidData(o.plan_path + ": status: the plan is not solved");
  const PlanTrajectory timed = TimePlanOfFile(plan, o.plan_path, EndEffectorLimits{}, arm);
  if (!timed.ok) {
    std::cout << o.plan_path << ": not executable on " << arm.name << ": " << PrintableText(timed.reason) << '\n';
    return kExitNo;
  }
  if (const std::optional<TorqueExcess> over = FindTorqueExcess(plan, timed.arm, timed.waypoint_torques)) {
    std::cout << o.plan_path << ": not executable on " << arm.name << ": " << over->reason << '\n';
    return kExitNo;
  }
  o.run.torque_limit = arm.motors.torque_limit;
  o.run.torque_error = arm.motors.torque_error;
  if (o.dry_run) {
    const ExecutionRecord record = PredictedExecution(timed, o.run);
    WriteOutputs(o, record, "");
    std::cout << o.plan_path << ": dry run: " << record.samples.size() << " set points over "
              << Fixed(timed.trajectory.duration(), 3) << " s at " << Fixed(o.run.rate_hz, 1)
              << " Hz; nothing was sent\n";
    return kExitOk;
  }

  std::ostringstream wire;
  SerialPort port = SerialPort::Open(o.port, arm.motors.baud);
  ArmDriver driver(port, DriverLimitsFor(arm), ArmModules{arm.motors.m1_module, arm.motors.m2_module}, SteadyClock(), &wire);
  const std::atomic<int>& stop = InstallCooperativeStop();
  ExecutionRecord record;
  try {
    driver.Start();
    DriverServo servo(driver);
    record = ExecuteTrajectory(servo, timed, o.run, stop, SteadyExecutionClock());
  } catch (const DeviceError& e) {
    record.outcome = e.kind() == DeviceErrorKind::kNotResponding ? ExecutionOutcome::kNotResponding
                                                                  : ExecutionOutcome::kIoError;
    record.reason = e.what();
  }
  driver.CoastAll();
  WriteOutputs(o, record, wire.str());
  const int code = ExitCodeOf(record.outcome, stop.load());
  if (record.outcome == ExecutionOutcome::kDone) {
    std::cout << o.plan_path << ": done: " << record.samples.size() << " set points over "
              << Fixed(record.samples.empty() ? 0.0 : record.samples.back().t, 3) << " s; motors coasted\n";
  } else if (record.outcome == ExecutionOutcome::kInterrupted) {
    std::cerr << "tippick: interrupted (" << (stop.load() == SIGTERM ? "SIGTERM" : "SIGINT") << "); motors coasted\n";
  } else {
    std::cerr << "tippick: error: " << o.port << ": " << ToString(record.outcome) << ": "
              << PrintableText(record.reason) << "; motors coasted\n";
  }
  return code;
}

}  // namespace

void RegisterExecute(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ExecuteOptions>();
  CLI::App* c = app.add_subcommand("execute", "Run a plan on the direct-drive arm over its serial line (IQUART)");
  c->add_option("PLAN", o->plan_path, "plan file (JSON), planned with --arm")->required()->check(FileName());
  c->add_option("--port", o->port, "serial device of the motors, e.g. /dev/ttyUSB0 or armsim's pty")->required()->check(FileName());
  c->add_option("--arm", o->arm_path, "arm file (YAML)")->required()->check(FileName());
  c->add_option("--mode", o->mode, "trajectory: stream the timed plan as angle set points")->required();
  c->add_option("--log", o->log_path, "write the run, one row per control tick (CSV)")->check(FileName());
  c->add_option("--wire-log", o->wire_log_path, "write every frame sent and received with its monotonic time (CSV)")->check(FileName());
  c->add_option("--plot", o->plot_path, "write angles and torques over time, states shaded (SVG)")->check(FileName());
  c->add_flag("--dry-run", o->dry_run, "check and time the plan, write the predicted log and plot, send nothing");
  c->add_option("--rate", o->run.rate_hz, "set points per second (default 100)");
  c->add_option("--hold", o->run.hold_s, "hold the last set point this long before coasting, s (default 2)");
  c->add_option("--speed", o->run.speed, "play the trajectory this much faster (default 1; only against armsim --speed)");
  c->callback([o, &exit_code] { exit_code = RunExecute(*o); });
}

}  // namespace tippick::cli
