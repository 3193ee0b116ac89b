#pragma once
/// OMPL benchmarks of the planners on one planning problem (ompl::tools::Benchmark),
/// written as a log that ompl_benchmark_statistics loads (docs/benchmarking.md).

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "tippick/planning/problem.h"

namespace tippick {

struct BenchSettings {
  double time = 1.0;        ///< s per run
  int runs = 10;            ///< per planner
  double memory = 4096.0;   ///< MB per run
  std::uint64_t seed = 1;   ///< seeds the case's samplers and planners
};

/// Per planner: how its runs went.
struct BenchPlannerResult {
  std::string planner;  ///< "analytic" or "ompl:NAME"
  int runs = 0;
  int solved = 0;
  int verified = 0;
  double median_time = 0.0;  ///< s, over all runs
};

/// Called before each run: planner, run index (0-based), runs per planner.
using BenchProgress = std::function<void(const std::string& planner, int run, int runs)>;

/// Benchmarks `planners` ("analytic", "ompl:NAME") on `problem` and writes the OMPL
/// benchmark log to `log` (the caller writes it to its file), experiment name
/// `experiment`. Each run's extra
/// properties: verified (BOOLEAN: the plan passed VerifyPlan and the collision check),
/// steps, regrasps and waypoints (INTEGER) and min_margin (REAL, m: the smallest
/// equilibrium margin over the plan's waypoints with their listed contacts).
/// Throws InputError for an invalid problem or planner.
std::vector<BenchPlannerResult> RunBenchmark(const std::string& experiment, const PlanningProblem& problem,
                                             const std::vector<std::string>& planners, const BenchSettings& settings,
                                             std::ostream& log, const BenchProgress& progress = {});

}  // namespace tippick
