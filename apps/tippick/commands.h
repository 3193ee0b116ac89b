#pragma once
// Subcommands of the tippick CLI. Each registers itself on the app and, when run,
// stores its exit code; errors in input are thrown as tippick::InputError.

#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "tippick/io/object_file.h"
#include "tippick/planning/defaults.h"
#include "tippick/planning/plan.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick {
struct BenchSuite;
struct PlanningProblem;
}

namespace tippick::cli {

/// Exit codes of spec/cli.md.
enum ExitCode : int {
  kExitOk = 0,
  kExitNo = 1,
  kExitUsage = 64,
  kExitDataErr = 65,
  kExitNoInput = 66,
  kExitUnavailable = 69,  ///< a device does not respond (execute)
  kExitInternal = 70,
  kExitIoErr = 74,  ///< writing stdout failed
  // A SIGINT or SIGTERM ends the process with 128 + the signal: 130, 143 (main.cc).
};

/// Finger and ground friction when neither the command line nor the object file gives one.
inline constexpr double kDefaultFingerFriction = tippick::defaults::kFingerFriction;
inline constexpr double kDefaultGroundFriction = tippick::defaults::kGroundFriction;

/// The seeds of a suite's cases are this far apart (a prime), so that a case's runs
/// do not depend on which other cases run or on the sharding.
inline constexpr std::uint64_t kCaseSeedStride = 104729;

/// `tippick inspect OBJECT [--delta D] [--mu-finger M] [--json]`.
void RegisterInspect(CLI::App& app, int& exit_code);

/// `tippick plan OBJECT --delta D [options] -o PLAN.json`.
void RegisterPlan(CLI::App& app, int& exit_code);

/// `tippick verify PLAN.json [--json]`.
void RegisterVerify(CLI::App& app, int& exit_code);

/// `tippick trajectory PLAN.json [--arm ARM.yaml] -o OUT.csv [--rate HZ]`.
void RegisterTrajectory(CLI::App& app, int& exit_code);

/// `tippick render PLAN.json -o OUT.svg [--animate] [--frames N]`.
void RegisterRender(CLI::App& app, int& exit_code);

/// `tippick bench SUITE.yaml -o DIR [--shard I/N] [--seed S]`.
void RegisterBench(CLI::App& app, int& exit_code);

/// `tippick simulate PLAN.json [--trials N] [--noise SPEC] [--seed S] [--json]`, or
/// `tippick simulate --suite SUITE.yaml -o DIR`.
void RegisterSimulate(CLI::App& app, int& exit_code);

/// `tippick execute PLAN --port DEV --arm ARM --mode trajectory [--log F] [--plot F] [--dry-run]`.
void RegisterExecute(CLI::App& app, int& exit_code);

/// `tippick armsim --plan PLAN [--arm ARM] [--fault SPEC] [--report F]`: the simulated arm on a pty.
void RegisterArmSim(CLI::App& app, int& exit_code);

/// A file named on the command line: (what names it, e.g. "-o" or "PLAN", its path).
using NamedPath = std::pair<std::string, std::string>;

/// Refuses, as a usage error (exit 64), an output that is the same file as an input
/// or as another output (tippick::SameFile); empty paths are not given. Called before
/// any work, so that an input is never overwritten.
void RefuseOutputOverInput(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

/// The files a suite reads: the suite file itself, each case's object and scene file,
/// and the mesh file each case's object names (`problems`: LoadBenchCases of the suite).
std::vector<NamedPath> SuiteInputs(const std::string& suite_path, const BenchSuite& suite,
                                   const std::vector<PlanningProblem>& problems);

/// Reads a plan file for replaying it (simulate, trajectory): a plan VerifyPlan
/// rejects is refused (InputError kInvalidData, exit 65, the violation in the
/// message). With `unverified`, a plan that fails only the waypoint rules (1-5,
/// start, end) is returned all the same, and a line on `note` says so; one out of
/// range or whose steps do not fit (rules "plan", "steps") is refused still. A plan
/// that is not solved is returned unchecked: the caller says it has no motion.
Plan ReadPlanForReplay(const std::string& path, bool unverified, std::ostream& note);

/// A friction coefficient given by `flag` (when given): finite and >= 0, else
/// InputError (exit 65) naming the flag.
void CheckCoefficient(const std::optional<double>& mu, const char* flag);

/// The ground friction of `--surface NAME` (data/surfaces.yaml); an unknown name is
/// InputError (exit 65) naming the flag.
double SurfaceFriction(const SurfaceTable& surfaces, const std::string& name);

/// TimePlan of a plan read from `path`: a malformed plan's InputError gets the file's
/// name in front (the library does not know the file; the user needs it).
PlanTrajectory TimePlanOfFile(const Plan& plan, const std::string& path, const EndEffectorLimits& limits,
                              const std::optional<DdArm>& arm);

/// `--seed S`: an integer from 0 to 2^64 - 1. CLI11 would wrap "-1" into an unsigned
/// type, read "010" as octal and saturate past 2^64 - 1: this passes decimal digits only,
/// leading zeros dropped (give it with ->transform, which may change the text).
CLI::Validator SeedValidator();

/// Checks a file or folder name given on the command line: '' is a usage error (the
/// command would otherwise ignore the option, or report a file with no name). Give
/// it with ->check on every option that names a file.
CLI::Validator FileName();

/// `value` with `digits` decimals (printf %.Nf), as the summaries print figures.
inline std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

/// Creates a folder (one level) unless it exists; throws InputError(kUnreadable).
void MakeFolder(const std::string& path);

}  // namespace tippick::cli
