// `tippick trajectory`: time a solved plan for playback, optionally on the arm.

#include "tippick/trajectory/trajectory.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "tippick/errors.h"
#include "tippick/io/arm_file.h"
#include "tippick/io/cell_file.h"
#include "tippick/io/output_file.h"
#include "tippick/io/input_limits.h"
#include "tippick/io/plan_file.h"
#include "tippick/planning/printable.h"
#include "tippick/trajectory/joint_torque.h"
#include "tippick/trajectory/robot_frame.h"

namespace tippick::cli {
namespace {

struct TrajectoryOptions {
  std::string plan_path;
  std::optional<std::string> arm_path;
  std::optional<std::string> cell_path;  // tool poses in a robot's base frame (docs/cell-format.md)
  std::string output;
  bool unverified = false;  // time a plan that fails the waypoint rules (ReadPlanForReplay)
  double rate_hz = 100.0;
  EndEffectorLimits limits;
};

// A limit given on the command line (none given: infinity, no limit): at least
// `least` (input_limits.h), so the motion's times stay representable.
void CheckLimit(double value, double least, const char* flag, const char* unit) {
  if (!(value >= least)) {
    char text[128];
    std::snprintf(text, sizeof text, " must be >= %g %s (> 0), got %g", least, unit, value);
    ThrowInvalidData(flag + std::string(text));
  }
}

int RunTrajectory(const TrajectoryOptions& o) {
  namespace lim = input_limits;
  if (!(o.rate_hz >= lim::kMinRate && o.rate_hz <= lim::kMaxRate)) {
    char text[128];
    std::snprintf(text, sizeof text, "--rate must be from %g to %g Hz, got %g", lim::kMinRate, lim::kMaxRate, o.rate_hz);
    ThrowInvalidData(text);
  }
  CheckLimit(o.limits.max_linear_speed, lim::kMinLinearSpeed, "--max-speed", "m/s");
  CheckLimit(o.limits.max_linear_acceleration, lim::kMinLinearAcceleration, "--max-accel", "m/s^2");
  CheckLimit(o.limits.max_angular_speed, lim::kMinAngularSpeed, "--max-angular-speed", "rad/s");
  CheckLimit(o.limits.max_angular_acceleration, lim::kMinAngularAcceleration, "--max-angular-accel", "rad/s^2");
  RefuseOutputOverInput({{"-o", o.output}}, {{"PLAN", o.plan_path}, {"--arm", o.arm_path.value_or("")},
                                              {"--cell", o.cell_path.value_or("")}});
  const Plan plan = ReadPlanForReplay(o.plan_path, o.unverified, std::cout);
  std::optional<DdArm> arm;
  if (o.arm_path) arm = ReadArmFile(*o.arm_path);
  std::optional<RobotCell> cell;
  if (o.cell_path) cell = ReadCellFile(*o.cell_path);

  const PlanTrajectory timed = TimePlanOfFile(plan, o.plan_path, o.limits, arm);
  if (!timed.ok) {
    std::cout << o.plan_path << ": no trajectory: " << PrintableText(timed.reason) << '\n';
    return kExitNo;
  }
  if (timed.joint_space) {
    if (const std::optional<TorqueExcess> excess = FindTorqueExcess(plan, timed.arm, timed.waypoint_torques)) {
      std::cout << o.plan_path << ": no trajectory: the arm's motors cannot hold the plan: "
                << PrintableText(excess->reason)
                << "; the load is static (the object's weight through the fingers, and the arm's own), "
                   "so a slower timing cannot lower it\n";
      return kExitNo;
    }
  }
  WriteFileAtomically(o.output, [&](std::ostream& out) {
    if (cell) {
      WriteRobotFrameCsv(timed, *cell, o.rate_hz, out);
    } else {
      WriteTrajectoryCsv(timed, o.rate_hz, out);
    }
  });

  const std::size_t samples = SampleTimes(timed.trajectory.duration(), o.rate_hz).size();
  std::cout << o.plan_path << ": " << samples << " samples over "
            << Fixed(timed.trajectory.duration(), 3) << " s at " << Fixed(o.rate_hz, 1) << " Hz, ";
  if (timed.joint_space) {
    const Eigen::VectorXd speed = timed.trajectory.PeakSpeed();
    const Vec2 torque = PeakTorques(timed.waypoint_torques);
    std::cout << "joint space of " << timed.arm.name << " (base at ["
              << Fixed(timed.arm.p_WB.x(), 4) << ", " << Fixed(timed.arm.p_WB.y(), 4)
              << "] m; peak joint speeds " << Fixed(speed[0], 3) << ", " << Fixed(speed[1], 3)
              << " rad/s; peak joint torques " << Fixed(torque[0], 3) << ", " << Fixed(torque[1], 3)
              << " N m, limit " << Fixed(timed.arm.motors.torque_limit, 3) << ")";
  } else if (cell) {
    std::cout << "tool poses in the base frame of cell " << PrintableText(cell->name);
  } else {
    std::cout << "end-effector space";
  }
  const StretchReport& st = timed.stretch;
  if (st.stretched == 0) {
    std::cout << "; the plan's times, none stretched";
  } else {
    std::cout << "; " << st.stretched << " of " << st.intervals << " intervals stretched for the "
              << (timed.joint_space ? "arm's joint" : "end-effector") << " limits (+" << Fixed(st.added_time, 3)
              << " s, the most x" << Fixed(st.largest_factor, 2) << ")";
    if (st.common_scale > 0) std::cout << ", then every interval x" << Fixed(st.common_scale, 3);
  }
  std::cout << "; written to " << o.output << '\n';
  return kExitOk;
}

}  // namespace

PlanTrajectory TimePlanOfFile(const Plan& plan, const std::string& path, const EndEffectorLimits& limits,
                              const std::optional<DdArm>& arm) {
  try {
    return TimePlan(plan, limits, arm);
  } catch (const InputError& e) {
    throw InputError(e.kind(), path + ": " + e.what());
  }
}

void RegisterTrajectory(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<TrajectoryOptions>();
  CLI::App* c = app.add_subcommand(
      "trajectory", "Time a solved plan: end-effector path and, with an arm, joint angles (CSV)");
  c->add_option("PLAN", o->plan_path, "plan file (JSON)")->required()->check(FileName());
  CLI::Option* arm =
      c->add_option("--arm", o->arm_path, "arm file (YAML), e.g. data/arms/dd_arm.yaml")->check(FileName());
  c->add_option("--cell", o->cell_path,
                "cell file (YAML), e.g. data/cells/sawyer_table.yaml: write the tool's poses in the robot's "
                "base frame instead (docs/cell-format.md)")
      ->excludes(arm)
      ->check(FileName());
  c->add_option("-o,--output", o->output, "trajectory file to write (CSV)")->required()->check(FileName());
  c->add_flag("--unverified", o->unverified,
              "time a plan that tippick verify rejects by its waypoint rules (1-5, start, end), and say so; "
              "without it such a plan is refused (exit 65)");
  c->add_option("--rate", o->rate_hz, "sample rate, Hz (default 100)");
  // Without an arm the limits are the end-effector's; with one they are the arm file's.
  c->add_option("--max-speed", o->limits.max_linear_speed,
                "finger 1 x and y speed limit, m/s (default none: the plan's times)")
      ->excludes(arm);
  c->add_option("--max-accel", o->limits.max_linear_acceleration,
                "finger 1 x and y acceleration limit, m/s^2 (default none)")
      ->excludes(arm);
  c->add_option("--max-angular-speed", o->limits.max_angular_speed,
                "phi speed limit, rad/s (default none)")
      ->excludes(arm);
  c->add_option("--max-angular-accel", o->limits.max_angular_acceleration,
                "phi acceleration limit, rad/s^2 (default none)")
      ->excludes(arm);
  c->callback([o, &exit_code] { exit_code = RunTrajectory(*o); });
}

}  // namespace tippick::cli
