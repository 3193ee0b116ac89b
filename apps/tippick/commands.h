#pragma once
// Subcommands of the tippick CLI. Each registers itself on the app and, when run,
// stores its exit code; errors in input are thrown as tippick::InputError.

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "tippick/planning/defaults.h"

namespace tippick::cli {

/// Exit codes of spec/cli.md.
enum ExitCode : int {
  kExitOk = 0,
  kExitNo = 1,
  kExitUsage = 64,
  kExitDataErr = 65,
  kExitNoInput = 66,
  kExitInternal = 70,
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

/// A file-name option given as '' is a usage error (it would otherwise be ignored).
inline void RequireFileName(const std::optional<std::string>& value, const char* flag) {
  if (value && value->empty()) throw CLI::ValidationError(flag, "needs a file name, got ''");
}

/// Creates a folder (one level) unless it exists; throws InputError(kUnreadable).
void MakeFolder(const std::string& path);

}  // namespace tippick::cli
