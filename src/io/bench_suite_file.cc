#include "tippick/io/bench_suite_file.h"

#include <algorithm>
#include <set>

#include "geometry/input_file.h"
#include "io/yaml_field.h"
#include "tippick/errors.h"
#include "tippick/io/input_limits.h"
#include "tippick/io/scene_file.h"
#include "tippick/planning/ompl_planner.h"

namespace tippick {
namespace {

constexpr std::uintmax_t kMaxSuiteBytes = 4u << 20;
constexpr std::size_t kMaxCases = 100'000;

using Field = io::YamlField;

// Names become file names and database keys: letters, digits, '_' and '-'.
std::string ReadIdentifier(const Field& field) {
  const std::string name = field.Text();
  const bool ok = !name.empty() && name.size() <= 100 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!ok) field.Fail("must be 1 to 100 letters, digits, '_' or '-'");
  return name;
}

std::string Folder(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
}

std::string Resolve(const std::string& folder, const std::string& path) {
  if (!path.empty() && path[0] == '/') return path;
  return folder + "/" + path;
}

std::string Stem(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  if (dot != std::string::npos && dot > 0) base = base.substr(0, dot);
  return base;
}

double Coefficient(const Field& field) {
  const double mu = field.Number();
  if (mu < 0) field.Fail("must be >= 0");
  return mu;
}

BenchCase ReadCase(const Field& field, const std::string& folder) {
  if (!field.node().IsMap()) field.Fail("expected a mapping with object and delta");
  field.OnlyKeys({"name", "object", "delta", "surface", "mu_ground", "mu_finger", "task", "scene", "rest_edge"});
  BenchCase c;
  c.object = Resolve(folder, field.Required("object").Text());
  c.name = field.Has("name") ? ReadIdentifier(field.Child("name")) : Stem(c.object);
  c.delta = field.Required("delta").Positive("m");
  if (field.Has("surface")) c.surface = field.Child("surface").Text();
  if (field.Has("mu_ground")) c.mu_ground = Coefficient(field.Child("mu_ground"));
  if (field.Has("mu_finger")) c.mu_finger = Coefficient(field.Child("mu_finger"));
  if (field.Has("task")) {
    const std::string task = field.Child("task").Text();
    if (task != ToString(Task::kPick) && task != ToString(Task::kPlace)) field.Child("task").Fail("must be pick or place");
    c.task = task == ToString(Task::kPick) ? Task::kPick : Task::kPlace;
  }
  if (field.Has("scene")) c.scene = Resolve(folder, field.Child("scene").Text());
  if (field.Has("rest_edge")) c.rest_edge = field.Child("rest_edge").Integer();
  return c;
}

BenchSuite ParseSuite(const std::string& text, const std::string& path) {
  const YAML::Node root = io::ParseYamlText(text, path);
  const Field top(path, root, "");
  if (!root.IsMap()) top.Fail("expected a mapping with name, time, runs, planners and cases");
  top.OnlyKeys({"name", "time", "runs", "memory", "planners", "cases"});
  BenchSuite suite;
  suite.path = path;
  suite.name = ReadIdentifier(top.Required("name"));
  if (top.Has("time")) {
    suite.time = top.Child("time").Positive("s");
    if (suite.time > input_limits::kMaxPlanTime) {
      top.Child("time").Fail("must be at most " + std::to_string(static_cast<long>(input_limits::kMaxPlanTime)) +
                             " s per run, as plan --time");
    }
  }
  if (top.Has("runs")) {
    suite.runs = top.Child("runs").Integer();
    if (suite.runs < 1) top.Child("runs").Fail("must be >= 1");
  }
  if (top.Has("memory")) suite.memory = top.Child("memory").Positive("MB");

  const Field planners = top.Required("planners");
  if (!planners.node().IsSequence() || planners.node().size() == 0) planners.Fail("expected a non-empty list");
  for (std::size_t i = 0; i < planners.node().size(); ++i) {
    const Field p = planners.Item(i);
    const std::string name = p.Text();
    if (!ParsePlannerName(name)) p.Fail("unknown planner '" + name + "' (see tippick plan --list-planners)");
    if (std::find(suite.planners.begin(), suite.planners.end(), name) != suite.planners.end()) {
      p.Fail("planner '" + name + "' is listed twice");
    }
    suite.planners.push_back(name);
  }

  const Field cases = top.Required("cases");
  if (!cases.node().IsSequence() || cases.node().size() == 0) cases.Fail("expected a non-empty list");
  if (cases.node().size() > kMaxCases) cases.Fail("more than 100000 cases");
  const std::string folder = Folder(path);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < cases.node().size(); ++i) {
    BenchCase c = ReadCase(cases.Item(i), folder);
    if (!seen.insert(c.name).second) cases.Item(i).Fail("case name '" + c.name + "' is used twice");
    suite.cases.push_back(std::move(c));
  }
  return suite;
}

}  // namespace

BenchSuite ParseBenchSuiteYaml(const std::string& text, const std::string& path) {
  return io::GuardedParse(path, "suite file", [&] { return ParseSuite(text, path); });
}

BenchSuite ReadBenchSuiteFile(const std::string& path) {
  return ParseBenchSuiteYaml(ReadInputFile(path, kMaxSuiteBytes, "a suite file"), path);
}

PlanningProblem LoadBenchCase(const BenchCase& c, const SurfaceTable& surfaces) {
  const ObjectModel object = ReadObjectFile(c.object, surfaces);
  PlanningProblem problem{object, GripperSpec{c.delta}};
  problem.mu_finger = c.mu_finger.value_or(object.mu_finger.value_or(problem.mu_finger));
  if (c.mu_ground) {
    problem.mu_ground = *c.mu_ground;
  } else if (c.surface) {
    const auto it = surfaces.find(*c.surface);
    if (it == surfaces.end()) {
      std::string known;
      for (const auto& [key, value] : surfaces) known += (known.empty() ? "" : ", ") + key;
      ThrowInvalidData("surface: unknown surface '" + *c.surface + "' (known: " + known + ")");
    }
    problem.mu_ground = it->second;
  } else {
    problem.mu_ground = object.mu_ground.value_or(problem.mu_ground);
  }
  if (c.rest_edge) {
    const std::vector<RestingEdge> resting = StableRestingEdges(object.polygon, object.com);
    const bool stable = std::any_of(resting.begin(), resting.end(), [&](const RestingEdge& r) { return r.index == *c.rest_edge; });
    if (!stable) {
      ThrowInvalidData("rest_edge: edge " + std::to_string(*c.rest_edge) + " is not a stable resting edge of " +
                       c.object + " (see tippick inspect)");
    }
  }
  problem.rest_edge = c.rest_edge.value_or(object.rest_edge.value_or(-1));
  problem.task = c.task;
  ValidateProblem(problem);
  if (c.scene) {
    problem.scene = ReadSceneFile(*c.scene);
    CheckSceneStart(problem, *c.scene);
  }
  return problem;
}

std::vector<PlanningProblem> LoadBenchCases(const BenchSuite& suite, const SurfaceTable& surfaces) {
  std::vector<PlanningProblem> problems;
  problems.reserve(suite.cases.size());
  for (std::size_t k = 0; k < suite.cases.size(); ++k) {
    const BenchCase& c = suite.cases[k];
    try {
      problems.push_back(LoadBenchCase(c, surfaces));
    } catch (const InputError& e) {
      throw InputError(e.kind(), suite.path + ": cases[" + std::to_string(k) + "] (" + c.name + "): " + e.what());
    }
  }
  return problems;
}

}  // namespace tippick
