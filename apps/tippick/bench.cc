// `tippick bench SUITE.yaml -o DIR [--shard I/N] [--seed S]`: one OMPL benchmark log
// per case of the suite (docs/benchmarking.md).

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>

#include "commands.h"
#include "tippick/errors.h"
#include "tippick/io/bench_suite_file.h"
#include "tippick/io/output_file.h"
#include "tippick/io/input_limits.h"
#include "tippick/planning/benchmark.h"
#include "tippick/planning/ompl_planner.h"

namespace tippick::cli {
namespace {

struct BenchOptions {
  std::string suite;
  std::string output;
  std::string shard = "1/1";
  std::uint64_t seed = 1;
};

// "I/N" with 1 <= I <= N <= kMaxShards, both whole decimal numbers.
std::pair<int, int> ParseShard(const std::string& text) {
  const auto number = [](const std::string& digits, long long& value) {
    if (digits.empty() || digits.size() > 7 || digits.find_first_not_of("0123456789") != std::string::npos) return false;
    value = std::stoll(digits);
    return true;
  };
  const std::size_t slash = text.find('/');
  long long i = 0, n = 0;
  const bool ok = slash != std::string::npos && number(text.substr(0, slash), i) &&
                  number(text.substr(slash + 1), n) && n >= 1 && n <= input_limits::kMaxShards && i >= 1 && i <= n;
  if (!ok) {
    throw CLI::ValidationError("--shard", "expected I/N with 1 <= I <= N <= " + std::to_string(input_limits::kMaxShards) +
                                              ", got '" + text + "'");
  }
  return {static_cast<int>(i), static_cast<int>(n)};
}

std::string LogPath(const std::string& folder, const BenchCase& c) { return folder + "/" + c.name + ".log"; }

int RunBench(const BenchOptions& o) {
  const auto [shard, shards] = ParseShard(o.shard);
  const BenchSuite suite = ReadBenchSuiteFile(o.suite);
  // Every case's files are checked before anything is written or run.
  const std::vector<PlanningProblem> problems = LoadBenchCases(suite, BundledSurfaces());
  std::vector<NamedPath> logs;
  for (const BenchCase& c : suite.cases) logs.push_back({"-o", LogPath(o.output, c)});
  RefuseOutputOverInput(logs, SuiteInputs(o.suite, suite, problems));
  MakeFolder(o.output);
  SeedOmplOnce(o.seed);
  SetOmplConsole(false);
  BenchSettings settings{suite.time, suite.runs, suite.memory, o.seed};

  std::size_t mine = 0;
  for (std::size_t k = 0; k < suite.cases.size(); ++k) mine += static_cast<int>(k % shards) == shard - 1;
  std::size_t done = 0;
  const bool tty = isatty(2);
  for (std::size_t k = 0; k < suite.cases.size(); ++k) {
    if (static_cast<int>(k % shards) != shard - 1) continue;
    const BenchCase& c = suite.cases[k];
    const PlanningProblem& problem = problems[k];
    const std::string log = LogPath(o.output, c);
    ++done;
    // On a terminal only: elsewhere the line, never ended, would take an error's start.
    const BenchProgress progress = [&](const std::string& planner, int run, int runs) {
      if (!tty) return;
      std::cerr << "\rbench: case " << done << "/" << mine << " " << c.name << ": " << planner << " run "
                << run + 1 << "/" << runs << "        " << std::flush;
    };
    settings.seed = o.seed + kCaseSeedStride * k;
    std::ostringstream text;
    const std::vector<BenchPlannerResult> results =
        RunBenchmark(suite.name + "/" + c.name, problem, suite.planners, settings, text, progress);
    WriteFileAtomically(log, text.str());
    if (tty) std::cerr << "\r" << std::string(78, ' ') << "\r";
    std::cout << c.name << ":";
    for (const BenchPlannerResult& r : results) {
      char line[160];
      std::snprintf(line, sizeof line, " %s %d/%d solved, %d verified, median %.3g s;", r.planner.c_str(), r.solved,
                    r.runs, r.verified, r.median_time);
      std::cout << line;
    }
    std::cout << " -> " << log << std::endl;
  }
  return kExitOk;
}

}  // namespace

void MakeFolder(const std::string& path) {
  if (mkdir(path.c_str(), 0777) != 0 && errno != EEXIST) {
    ThrowUnreadable(path + ": cannot create the folder: " + std::strerror(errno));
  }
  struct stat info;
  if (stat(path.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) ThrowUnreadable(path + ": not a folder");
}

void RegisterBench(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* c = app.add_subcommand("bench", "Benchmark planners on a suite of cases (OMPL benchmark logs)");
  c->add_option("SUITE", o->suite, "suite file (YAML, docs/benchmarking.md)")->required()->check(FileName());
  c->add_option("-o,--output", o->output, "folder for the logs, one CASE.log per case")->required()->check(FileName());
  c->add_option("--shard", o->shard, "run only cases k with k % N == I - 1 (I/N, default 1/1)");
  c->add_option("--seed", o->seed, "base random seed (default 1)")->transform(SeedValidator());
  c->callback([o, &exit_code] { exit_code = RunBench(*o); });
}

}  // namespace tippick::cli
