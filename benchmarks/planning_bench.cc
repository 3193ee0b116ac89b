// Antipodal search and the analytic planner on regular polygons and bundled objects;
// the OMPL planners on the bundled objects.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "tippick/errors.h"
#include "tippick/io/object_file.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/planning/analytic_planner.h"
#include "tippick/planning/ompl_planner.h"

namespace tippick::bench {
namespace {

constexpr double kCircumradius = 0.04;  // m
constexpr double kMass = 0.1;           // kg
constexpr double kFingerFriction = 0.5;
constexpr double kGroundFriction = 0.9;
// The CLI's defaults for objects whose file gives no friction.
constexpr double kDefaultFingerFriction = 0.5;
constexpr double kDefaultGroundFriction = 0.6;

void BM_AntipodalSearch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Polygon polygon = RegularPolygon(n, kCircumradius);
  const double delta = OppositeEdgeDelta(n, kCircumradius);
  std::size_t pairs = 0;
  for (auto _ : state) {
    const std::vector<AntipodalPair> found = FindAntipodalPairs(polygon, delta, kFingerFriction);
    pairs = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  // Labels, not counters, here and below: the CSV reporter wants one set of counters.
  state.SetLabel("pairs=" + std::to_string(pairs));
  state.SetComplexityN(n);
}
BENCHMARK(BM_AntipodalSearch)->RangeMultiplier(2)->Range(8, 1024)->Complexity();

PlanningProblem RegularPolygonProblem(int n) {
  const Polygon polygon = RegularPolygon(n, kCircumradius);
  const ObjectModel object{"regular_" + std::to_string(n),
                           polygon,
                           kMass,
                           polygon.AreaCentroid(),
                           ComSource::kAreaCentroid,
                           std::nullopt,   // mu_finger: the problem sets friction
                           std::nullopt,   // mu_ground
                           std::string(),  // ground_surface
                           std::nullopt};  // rest_edge: the planner chooses
  PlanningProblem problem{object, GripperSpec{OppositeEdgeDelta(n, kCircumradius), 0.004}};
  problem.mu_ground = kGroundFriction;
  problem.mu_finger = kFingerFriction;
  return problem;
}

// The plan of a problem, computed once per process: the benchmark function runs
// several times (iteration estimate, repetitions) and the check belongs outside them.
const Plan& CheckedPlan(const std::string& key, const PlanningProblem& problem,
                        const AnalyticPlannerOptions& options = {}) {
  static std::map<std::string, Plan> plans;
  auto it = plans.find(key);
  if (it == plans.end()) it = plans.emplace(key, PlanAnalytic(problem, options)).first;
  return it->second;
}

// Fails the benchmark, with the planner's reason, unless the plan is solved.
bool RequireSolved(benchmark::State& state, const Plan& plan) {
  if (plan.status == PlanStatus::kSolved) return true;
  const std::string message = std::string(ToString(plan.status)) + ": " + plan.reason;
  state.SkipWithError(message.c_str());
  return false;
}

// "delta=60.5mm steps=4 waypoints=88".
std::string PlanLabel(const PlanningProblem& problem, const Plan& plan) {
  std::ostringstream out;
  out << "delta=" << problem.gripper.delta * 1e3 << "mm steps=" << plan.steps.size()
      << " waypoints=" << plan.waypoints.size();
  return out.str();
}

// With the paper's model allowed: with the fingers exactly across parallel faces, the
// 8- to 128-gons plan only in it (docs/planner.md), so their times include every
// start's squeeze-free passes failing first.
void BM_AnalyticPlan(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const PlanningProblem problem = RegularPolygonProblem(n);
  AnalyticPlannerOptions options;
  options.allow_squeeze = true;
  const Plan& checked = CheckedPlan("regular/" + std::to_string(n), problem, options);
  if (!RequireSolved(state, checked)) return;
  for (auto _ : state) {
    const Plan plan = PlanAnalytic(problem, options);
    benchmark::DoNotOptimize(plan.waypoints.data());
  }
  state.SetLabel(PlanLabel(problem, checked));
}
BENCHMARK(BM_AnalyticPlan)->RangeMultiplier(2)->Range(8, 1024)->Unit(benchmark::kMillisecond);

// A bundled object at the first finger distance (10..150 mm, 0.5 mm steps) with
// antipodal pairs at which the analytic planner solves it without relying on the
// fingers squeezing (the OMPL search never does); friction as the CLI sets it.
struct BundledCase {
  std::optional<PlanningProblem> problem;  ///< empty when none solves or the file fails
  std::string failure;                     ///< why, when problem is empty
};

BundledCase FindSolvableDelta(const std::string& path) {
  BundledCase result;
  try {
    const ObjectModel object = ReadObjectFile(path, BundledSurfaces());
    PlanningProblem problem{object, GripperSpec{0.0, 0.004}};
    problem.mu_finger = object.mu_finger.value_or(kDefaultFingerFriction);
    problem.mu_ground = object.mu_ground.value_or(kDefaultGroundFriction);
    problem.rest_edge = object.rest_edge.value_or(-1);
    int tried = 0;
    std::string last_reason = "no finger distance has antipodal pairs";
    for (int tenth_mm = 100; tenth_mm <= 1500; tenth_mm += 5) {
      problem.gripper.delta = tenth_mm * 1e-4;
      if (FindAntipodalPairs(object.polygon, problem.gripper.delta, problem.mu_finger).empty()) {
        continue;
      }
      ++tried;
      AnalyticPlanInfo info;
      const Plan plan = PlanAnalytic(problem, AnalyticPlannerOptions{}, &info);
      if (plan.status == PlanStatus::kSolved && info.squeeze_free) {
        result.problem = problem;
        return result;
      }
      last_reason = plan.reason;
    }
    result.failure = "no finger distance in 10..150 mm solves squeeze-free (" + std::to_string(tried) +
                     " with antipodal pairs tried; last: " + last_reason + ")";
  } catch (const InputError& e) {
    result.failure = e.what();
  }
  return result;
}

// The object's problem, found once per object and shared by its benchmarks; null
// (and the benchmark skipped with the reason) when no finger distance solves it.
const PlanningProblem* BundledProblem(benchmark::State& state, const std::string& path,
                                      const std::shared_ptr<std::optional<BundledCase>>& cache) {
  if (!cache->has_value()) *cache = FindSolvableDelta(path);
  const BundledCase& bundled = **cache;
  if (!bundled.problem) state.SkipWithError(bundled.failure.c_str());
  return bundled.problem ? &*bundled.problem : nullptr;
}

void BM_AnalyticPlanBundled(benchmark::State& state, const std::string& path,
                            const std::shared_ptr<std::optional<BundledCase>>& cache) {
  const PlanningProblem* found = BundledProblem(state, path, cache);
  if (!found) return;
  const PlanningProblem& problem = *found;
  for (auto _ : state) {
    const Plan plan = PlanAnalytic(problem);
    benchmark::DoNotOptimize(plan.waypoints.data());
  }
  state.SetLabel(PlanLabel(problem, CheckedPlan(path, problem)));
}

// One OMPL plan per iteration, seeds 1, 2, 3, ... (each a different search); the
// label gives the median time per plan over the seeds and how many solved.
void BM_OmplPlanBundled(benchmark::State& state, const std::string& path, const std::string& planner,
                        const std::shared_ptr<std::optional<BundledCase>>& cache) {
  const PlanningProblem* problem = BundledProblem(state, path, cache);
  if (!problem) return;
  OmplPlannerOptions options;
  options.planner = planner;
  options.time_limit = 2.0;
  std::vector<double> times;
  int solved = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    options.seed = ++seed;
    const auto start = std::chrono::steady_clock::now();
    const Plan plan = PlanOmpl(*problem, options);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    solved += plan.status == PlanStatus::kSolved;
    benchmark::DoNotOptimize(plan.waypoints.data());
  }
  // The median and the solved count go into the label: Google Benchmark 1.7's CSV
  // reporter aborts when some benchmarks have counters and others not.
  std::sort(times.begin(), times.end());
  std::ostringstream label;
  label << "median_ms=" << (times.empty() ? 0.0 : 1e3 * times[times.size() / 2]) << " solved=" << solved << "/"
        << times.size() << " delta=" << 1e3 * problem->gripper.delta << "mm limit=2s";
  state.SetLabel(label.str());
}

}  // namespace

void RegisterBundledPlanBenchmarks() {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path folder = std::filesystem::path(DataDirectory()) / "objects";
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  if (error) std::cerr << "no bundled objects: " << folder << ": " << error.message() << '\n';
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& file : files) {
    const std::string name = "BM_AnalyticPlanBundled/" + file.stem().string();
    auto cache = std::make_shared<std::optional<BundledCase>>();
    benchmark::RegisterBenchmark(name.c_str(), BM_AnalyticPlanBundled, file.string(), cache)
        ->Unit(benchmark::kMillisecond);
    for (const char* planner : {"RRT", "KPIECE1", "PDST"}) {
      const std::string ompl_name = std::string("BM_OmplPlanBundled/") + planner + "/" + file.stem().string();
      benchmark::RegisterBenchmark(ompl_name.c_str(), BM_OmplPlanBundled, file.string(), std::string(planner), cache)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(15)
          ->Repetitions(1);  // the 15 seeds are the sample; the counters carry the median
    }
  }
}

}  // namespace tippick::bench
