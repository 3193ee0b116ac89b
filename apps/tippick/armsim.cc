// `tippick armsim`: the simulated direct-drive arm on a pseudo-terminal.

#include "tippick/hardware/armsim.h"

#include <unistd.h>

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "cooperative_stop.h"
#include "tippick/errors.h"
#include "tippick/hardware/serial_port.h"
#include "tippick/io/arm_file.h"
#include "tippick/io/object_file.h"
#include "tippick/io/output_file.h"
#include "tippick/io/plan_file.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick::cli {
namespace {

struct ArmSimCliOptions {
  std::optional<std::string> arm_path;
  std::optional<std::string> object_path;
  std::optional<std::string> plan_path;
  std::optional<std::string> surface;
  std::optional<double> mu_ground;
  std::string fault;
  std::string seed_text = "0";
  std::optional<std::string> report_path;
  double speed = 1.0;
};

// The arm as the file gives it, or the bundled arm's model with its base on the first
// tip's pole.
DdArm LoadArm(const ArmSimCliOptions& o) {
  if (o.arm_path) return ReadArmFile(*o.arm_path);
  DdArm arm;
  arm.base = ArmBasePlacement::kFirstTipPole;
  arm.theta1.min = 0.0;
  return arm;
}

// The scene of a plan: the object at the plan's first pose (the object file's true
// object when one is given), the arm where the trajectory starts.
ArmSimOptions FromPlan(const ArmSimCliOptions& o, const DdArm& arm) {
  const Plan plan = ReadPlanForReplay(*o.plan_path, false, std::cout);
  if (plan.status != PlanStatus::kSolved) ThrowInvalidData(*o.plan_path + ": status: the plan is not solved");
  const PlanTrajectory timed = TimePlanOfFile(plan, *o.plan_path, EndEffectorLimits{}, arm);
  if (!timed.ok) ThrowInvalidData(*o.plan_path + ": the arm cannot execute the plan: " + timed.reason);
  ArmSimOptions s = ArmSimOfPlan(plan, timed, arm);
  if (o.object_path) {
    const ObjectModel object = ReadObjectFile(*o.object_path, BundledSurfaces());
    s.scene.object.polygon = object.polygon.vertices();
    s.scene.object.com = object.com;
    s.scene.object.mass = object.mass;
  }
  return s;
}

int RunArmSim(const ArmSimCliOptions& o) {
  if (!o.plan_path) ThrowInvalidData("--plan: armsim needs a plan to set the scene up (the object at its first pose)");
  if (!(o.speed > 0.0 && o.speed <= 20.0)) ThrowInvalidData("--speed must be in (0, 20], got " + std::to_string(o.speed));
  RefuseOutputOverInput({{"--report", o.report_path.value_or("")}},
                        {{"--arm", o.arm_path.value_or("")}, {"--object", o.object_path.value_or("")},
                         {"--plan", o.plan_path.value_or("")}});
  const DdArm arm = LoadArm(o);
  ArmSimOptions options = FromPlan(o, arm);
  CheckCoefficient(o.mu_ground, "--mu-ground");
  if (o.mu_ground) {
    options.scene.mu_ground = *o.mu_ground;
  } else if (o.surface) {
    options.scene.mu_ground = SurfaceFriction(BundledSurfaces(), *o.surface);
  }
  options.speed = o.speed;
  options.seed = std::stoull(o.seed_text);
  options.faults = ParseArmSimFaults(o.fault, "--fault");

  ArmSim sim(options);
  const PseudoTerminal pty = OpenPseudoTerminal();
  std::cout << "pty: " << pty.slave_path << std::endl;
  const std::atomic<int>& stop = InstallCooperativeStop();
  sim.Serve(pty.master_fd, stop);
  const std::string json = ArmSimReportJson(sim.Report());
  if (o.report_path) {
    WriteFileAtomically(*o.report_path, json);
  } else {
    std::cout << json;
  }
  return kExitOk;
}

}  // namespace

void RegisterArmSim(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ArmSimCliOptions>();
  CLI::App* c = app.add_subcommand(
      "armsim", "Simulated arm: serve the motors' serial protocol (IQUART) on a pseudo-terminal, MuJoCo behind it");
  c->add_option("--arm", o->arm_path, "arm file (YAML->check(FileName()); default: the paper's arm, data/arms/dd_arm.yaml's model)");
  c->add_option("--plan", o->plan_path, "plan file: the object starts at its first pose, the arm at its approach")
      ->required()->check(FileName());
  c->add_option("--object", o->object_path, "object file: the true object, when it differs from the plan's model")->check(FileName());
  CLI::Option* surface = c->add_option("--surface", o->surface, "ground surface name from data/surfaces.yaml");
  c->add_option("--mu-ground", o->mu_ground, "object-ground friction (default: the plan's)")->excludes(surface);
  c->add_option("--fault", o->fault, "line faults, comma-separated: drop:P, corrupt:P, delay:MS, silence-after:S");
  c->add_option("--seed", o->seed_text, "seed of the torque-estimate error and the faults (0 to 2^64 - 1)")
      ->transform(SeedValidator());
  c->add_option("--report", o->report_path, "write the report (JSON) here when stopped (default: stdout)")->check(FileName());
  c->add_option("--speed", o->speed, "simulated seconds per second (default 1; up to 20, for tests)");
  c->callback([o, &exit_code] { exit_code = RunArmSim(*o); });
}

}  // namespace tippick::cli
