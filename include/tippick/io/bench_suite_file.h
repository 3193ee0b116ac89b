#pragma once
/// Benchmark suite files (YAML, docs/benchmarking.md): planners x cases for
/// `tippick bench`.

#include <optional>
#include <string>
#include <vector>

#include "tippick/io/object_file.h"
#include "tippick/planning/problem.h"

namespace tippick {

/// One case: an object, a finger distance, friction, a task and maybe a scene.
/// Paths are resolved against the suite file's folder.
struct BenchCase {
  std::string name;         ///< unique in the suite, [A-Za-z0-9_-]+; default the object file's stem
  std::string object;       ///< object file
  double delta = 0.0;       ///< m
  std::optional<std::string> surface;  ///< ground surface name
  std::optional<double> mu_ground;     ///< overrides surface
  std::optional<double> mu_finger;     ///< default the object file's
  Task task = Task::kPick;
  std::optional<std::string> scene;    ///< scene file
  std::optional<int> rest_edge;
};

struct BenchSuite {
  std::string path;            ///< the suite file, as given (messages name it)
  std::string name;            ///< [A-Za-z0-9_-]+
  double time = 1.0;           ///< s per run, > 0
  int runs = 10;               ///< per planner and case, >= 1
  double memory = 4096.0;      ///< MB per run
  std::vector<std::string> planners;  ///< "analytic" or "ompl:NAME"
  std::vector<BenchCase> cases;
};

/// Reads and validates a suite file. Throws InputError (kUnreadable for a missing
/// file, kInvalidData naming the field for anything else, e.g. an unknown planner).
BenchSuite ReadBenchSuiteFile(const std::string& path);

/// Parses a suite document as ReadBenchSuiteFile does; `path` names it in messages and
/// its folder is where the cases' relative paths resolve.
BenchSuite ParseBenchSuiteYaml(const std::string& text, const std::string& path);

/// The planning problem of a case: reads its object (and scene) file and resolves
/// the friction as `tippick plan` does (mu_ground, else the surface, else the
/// object file's; mu_finger, else the object file's); a rest_edge must be a stable
/// resting edge of the object. Throws InputError.
PlanningProblem LoadBenchCase(const BenchCase& c, const SurfaceTable& surfaces);

/// Every case's problem, in order: all their files are read and checked before any
/// case runs, so that a bad last case is found at once, not after the others ran. An
/// error keeps its kind (a missing object file: kUnreadable) and names the suite file,
/// the case and its place: "SUITE: cases[K] (NAME): ...".
std::vector<PlanningProblem> LoadBenchCases(const BenchSuite& suite, const SurfaceTable& surfaces);

}  // namespace tippick
