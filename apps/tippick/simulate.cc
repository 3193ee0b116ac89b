// `tippick simulate PLAN.json [--trials N] [--noise SPEC] [--seed S] [--threads N] [--json]`: replays
// a plan in MuJoCo, with noise, and says how often it works and why not;
// `tippick simulate --suite SUITE.yaml -o DIR`: plans every case of a suite and
// reports its trials beside the paper's Table I (docs/simulation.md).

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "tippick/errors.h"
#include "tippick/io/bench_suite_file.h"
#include "tippick/io/output_file.h"
#include "tippick/io/input_limits.h"
#include "tippick/io/plan_file.h"
#include "tippick/io/simulation_report.h"
#include "tippick/planning/analytic_planner.h"
#include "tippick/planning/ompl_planner.h"
#include "tippick/planning/printable.h"
#include "tippick/simulation/monte_carlo.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick::cli {
namespace {

// Screening trials draw their noise from a stream this far from the reported trials' seed,
// so that the plan chosen by screening is judged on trials it was not chosen by.
constexpr std::uint64_t kScreenSeedOffset = 7777777;

struct SimulateOptions {
  std::string plan;
  std::string trajectory;  // replay this trajectory of the plan instead of the plan's own motion
  std::string suite;
  std::string output;
  std::string reference;
  std::string planner = "analytic";
  std::optional<int> trials;
  int screen = 0;
  std::string noise = "paper";
  std::uint64_t seed = 1;
  double time_scale = 1.0;
  double mount_stiffness = SimulationSettings{}.mount_stiffness;                    // N/m
  double mount_rotation_stiffness = SimulationSettings{}.mount_rotation_stiffness;  // N m/rad
  std::optional<double> max_grip_force;
  bool allow_squeeze = false;
  bool unverified = false;  // replay a plan that fails the waypoint rules (ReadPlanForReplay)
  bool guarded = false;  // the reactive guards (ReplayGuards::kGuarded); default open loop
  int threads = 0;  // 0: one per core
  bool json = false;
};

std::string Percent(int successes, int trials) {
  if (trials <= 0) return "no trials";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * successes / trials);
  return buffer;
}

// A progress bar on stderr, redrawn in place on a terminal; elsewhere (a log) one
// line per tenth of the work.
void ShowProgress(const std::string& what, int done, int total) {
  if (!isatty(2)) {
    if (total >= 10 && done % (total / 10) != 0 && done != total) return;
    std::cerr << "simulate: " << done << "/" << total << " " << what << std::endl;
    return;
  }
  constexpr int kWidth = 30;
  const int filled = total > 0 ? kWidth * done / total : kWidth;
  std::cerr << "\rsimulate: [" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done << "/"
            << total << " " << what << "        " << std::flush;
}

void ClearProgress() {
  if (isatty(2)) std::cerr << "\r" << std::string(100, ' ') << "\r" << std::flush;
}

// Settings of the replay: the calibrated defaults, the plan stretched in time, the
// arm's stiffness where the user has measured it.
SimulationSettings Settings(const SimulateOptions& o) {
  SimulationSettings s;
  s.time_scale = o.time_scale;
  s.mount_stiffness = o.mount_stiffness;
  s.mount_rotation_stiffness = o.mount_rotation_stiffness;
  s.guards = o.guarded ? ReplayGuards::kGuarded : ReplayGuards::kOpenLoop;
  return s;
}

int RunOnePlan(const SimulateOptions& o, const NoiseModel& noise, int trials) {
  const Plan plan = ReadPlanForReplay(o.plan, o.unverified, o.json ? std::cerr : std::cout);
  if (plan.status != PlanStatus::kSolved) {
    ThrowInvalidData(o.plan + ": the plan's status is '" + ToString(plan.status) + "'; only a solved plan can be simulated");
  }
  TrialBatch batch{plan, trials, noise, o.seed, Settings(o), std::nullopt};
  if (!o.trajectory.empty()) batch.trajectory = ReadTrajectoryCsv(o.trajectory);
  const bool bar = !o.json && trials > 1;
  TrialsReport report;
  try {
    report = RunTrialBatches({batch}, o.threads, [&](int done, int total, std::size_t) {
      if (bar) ShowProgress("trials", done, total);
    }).front();
  } catch (const InputError& e) {
    // The library does not know the file; the user needs it in the message.
    throw InputError(e.kind(), (o.trajectory.empty() ? o.plan : o.trajectory) + ": " + e.what());
  }
  if (bar) ClearProgress();
  if (o.json) {
    std::cout << TrialsJson(report) << '\n';
  } else {
    std::cout << ToString(plan.task) << " of " << PrintableText(plan.object_name) << " in simulation"
              << (o.trajectory.empty() ? "" : " along " + o.trajectory) << ": " << report.successes << "/"
              << report.trials << " trials succeeded (" << Percent(report.successes, report.trials) << "; "
              << ReplayGuardsName(report.guards) << "; noise " << NoiseSpec(noise) << ", seed " << o.seed << ")\n";
    std::map<std::string, int> reasons;
    for (const TrialFailure& f : report.failures) ++reasons[FailureReasonName(f.reason)];
    for (const auto& [reason, count] : reasons) std::cout << "  " << count << " x " << reason << '\n';
    if (!report.failures.empty()) {
      const TrialFailure& f = report.failures.front();
      char t[32];
      std::snprintf(t, sizeof t, "%.3f", f.t);
      std::cout << "  first failure: trial " << f.trial << " at t = " << t << " s: " << f.message << '\n';
    }
  }
  return report.successes == report.trials ? kExitOk : kExitNo;
}

// The paper's row of each suite case, by position: the Table I suite lists the
// table's rows in order; the task must agree.
std::vector<std::optional<PaperRow>> PaperRows(const BenchSuite& suite, const std::string& path) {
  std::vector<std::optional<PaperRow>> out(suite.cases.size());
  if (path.empty()) return out;
  const std::vector<PaperRow> rows = ReadPaperTable(path);
  if (rows.size() != suite.cases.size()) {
    ThrowInvalidData(path + ": " + std::to_string(rows.size()) + " rows, but the suite has " +
                     std::to_string(suite.cases.size()) + " cases (one row per case, in order)");
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const bool pick = suite.cases[k].task == Task::kPick;
    if ((rows[k].task == "picking") != pick) {
      ThrowInvalidData(path + ": row " + std::to_string(k + 1) + " is " + rows[k].task + ", case " +
                       suite.cases[k].name + " is a " + ToString(suite.cases[k].task));
    }
    out[k] = rows[k];
  }
  return out;
}

Plan PlanCase(const PlanningProblem& problem, const std::string& planner, std::uint64_t seed, bool allow_squeeze) {
  const std::optional<PlannerName> name = ParsePlannerName(planner);  // checked when read
  if (!name || name->analytic()) {
    AnalyticPlannerOptions options;
    options.allow_squeeze = allow_squeeze;
    return PlanAnalytic(problem, options);
  }
  OmplPlannerOptions options;
  options.planner = name->ompl;
  options.seed = seed;
  return PlanOmpl(problem, options);
}

// The plan a case is judged by: the one planner's, or with screening the plan of the
// suite's planners that does best in a noise-free replay plus `screen` noisy trials
// (their own seed, apart from the trials that are reported; ties go to the earlier
// planner, a perfect score ends the screening).
struct Candidate {
  Plan plan;
  std::string planner;
};
Candidate ChoosePlan(const PlanningProblem& problem, const std::vector<std::string>& planners, int screen,
                     const NoiseModel& noise, std::uint64_t seed, const SimulationSettings& settings, int threads,
                     bool allow_squeeze) {
  std::optional<Candidate> best, first;
  int best_score = -1;
  for (const std::string& planner : planners) {
    Candidate c{PlanCase(problem, planner, seed, allow_squeeze), planner};
    if (!first) first = c;
    if (c.plan.status != PlanStatus::kSolved) continue;
    if (planners.size() == 1) return c;
    // The noise-free replay and the screening trials run side by side.
    std::vector<TrialBatch> batches{TrialBatch{c.plan, 1, NoiseModel{}, seed, settings, std::nullopt}};
    if (screen > 0) {
      batches.push_back(TrialBatch{c.plan, screen, noise, seed + kScreenSeedOffset, settings, std::nullopt});
    }
    int score = 0;
    for (const TrialsReport& r : RunTrialBatches(batches, threads)) score += r.successes;
    if (score > best_score) {
      best_score = score;
      best = c;
    }
    if (score == 1 + screen) break;
  }
  return best ? *best : *first;
}

int RunSuite(const SimulateOptions& o, const NoiseModel& noise, int trials) {
  if (o.output.empty()) throw CLI::RequiredError("-o (the report folder, with --suite)");
  const BenchSuite suite = ReadBenchSuiteFile(o.suite);
  // All cases' trials run in one pool: refuse too many now, not after planning them all.
  if (static_cast<long long>(trials) * static_cast<long long>(suite.cases.size()) > input_limits::kMaxTrials) {
    throw CLI::ValidationError("--trials", std::to_string(trials) + " trials x " + std::to_string(suite.cases.size()) +
                                               " cases is more than " + std::to_string(input_limits::kMaxTrials));
  }
  std::string reference = o.reference;
  if (reference.empty()) {
    const std::filesystem::path beside = std::filesystem::path(o.suite).parent_path() / (suite.name + "_paper.csv");
    if (std::filesystem::exists(beside)) reference = beside.string();
  }
  const std::string base = o.output + "/" + suite.name + "_simulation";
  const std::vector<std::optional<PaperRow>> paper = PaperRows(suite, reference);
  // Every case's files are checked before anything is written or run.
  const std::vector<PlanningProblem> problems = LoadBenchCases(suite, BundledSurfaces());
  std::vector<NamedPath> inputs = SuiteInputs(o.suite, suite, problems);
  inputs.push_back({"--paper", reference});
  RefuseOutputOverInput({{"-o", base + ".csv"}, {"-o", base + ".md"}, {"-o", base + ".svg"}}, inputs);
  MakeFolder(o.output);
  // Candidates: --planner alone, or with --screen every planner of the suite.
  const std::vector<std::string> planners = o.screen > 0 ? suite.planners : std::vector<std::string>{o.planner};
  SeedOmplOnce(o.seed);
  SetOmplConsole(false);
  // Plan every case in order (the OMPL planners share one seeded random stream), then
  // run the reported trials of all cases on one pool of threads, so that a case with
  // few trials leaves no core idle.
  std::vector<SimulationRow> rows;
  std::vector<TrialBatch> batches;
  std::vector<std::size_t> batch_row;  // the row of each batch
  const int cases = static_cast<int>(suite.cases.size());
  for (std::size_t k = 0; k < suite.cases.size(); ++k) {
    const BenchCase& c = suite.cases[k];
    SimulationRow row;
    row.name = c.name;
    row.task = c.task;
    row.surface = c.surface.value_or(c.mu_ground ? "mu=" + std::to_string(*c.mu_ground) : "object's");
    row.paper = paper[k];
    PlanningProblem problem = problems[k];
    if (o.max_grip_force) problem.gripper.max_grip_force = *o.max_grip_force;
    const Candidate chosen =
        ChoosePlan(problem, planners, o.screen, noise, o.seed + kCaseSeedStride * k, Settings(o), o.threads, o.allow_squeeze);
    const Plan& plan = chosen.plan;
    row.planner = chosen.planner;
    row.plan_status = plan.status == PlanStatus::kSolved ? "solved" : std::string(ToString(plan.status)) + ": " + plan.reason;
    if (plan.status == PlanStatus::kSolved) {
      batches.push_back(TrialBatch{plan, trials, noise, o.seed + kCaseSeedStride * k, Settings(o), std::nullopt});
      batch_row.push_back(k);
    }
    rows.push_back(row);
    ShowProgress("planned " + c.name, static_cast<int>(k) + 1, cases);
  }
  if (!batches.empty()) {
    std::vector<TrialsReport> reports;
    try {
      reports = RunTrialBatches(batches, o.threads, [&](int done, int total, std::size_t b) {
        ShowProgress(rows[batch_row[b]].name, done, total);
      });
    } catch (const InputError& e) {
      // A case's plan and the flags the replay refuses (a mount too stiff for its fingers):
      // the library knows neither file.
      ClearProgress();
      throw InputError(e.kind(), o.suite + ": " + e.what());
    }
    for (std::size_t b = 0; b < batches.size(); ++b) {
      SimulationRow& row = rows[batch_row[b]];
      row.trials = reports[b].trials;
      row.successes = reports[b].successes;
      for (const TrialFailure& f : reports[b].failures) ++row.failures[FailureReasonName(f.reason)];
    }
  }
  ClearProgress();
  std::string planner_text = o.planner;
  if (o.screen > 0) {
    planner_text = "the best of";
    for (const std::string& p : planners) planner_text += " " + p;
    planner_text += " by a noise-free replay and " + std::to_string(o.screen) + " noisy screening trials (seeds apart)";
  }
  if (o.allow_squeeze) planner_text += " (analytic: the paper's model where no squeeze-free plan exists)";
  if (o.max_grip_force) {
    char bound[64];
    std::snprintf(bound, sizeof bound, " (lifts needing at most %g N between the fingers)", *o.max_grip_force);
    planner_text += bound;
  }
  const std::string replay = o.guarded ? "guarded (regrasp landings wait for finger 2 to press, the lift's start "
                                         "for a listed finger to touch)"
                                       : "open loop (the fingers follow the plan's motion, no guards)";
  const std::string settings = "Planner " + planner_text + "; replay " + replay + "; " + std::to_string(trials) +
                               " trials per case; noise " + NoiseSpec(noise) +
                               (o.guarded ? " (torque error: in the force guard of regrasp landings)" : "") +
                               "; seed " + std::to_string(o.seed) + "; paper: " +
                               (reference.empty() ? "none" : reference) + ".";
  const std::string mode = ReplayGuardsName(Settings(o).guards);
  WriteFilesAtomically({{base + ".csv", SimulationCsv(rows)},
                        {base + ".md", SimulationMarkdown(rows, suite.name + " in simulation, " + mode, settings)},
                        {base + ".svg", SimulationSvg(rows, suite.name + ": success rate, paper vs simulation (" + mode + ")")}});
  const SimulationTotals t = TotalsOf(rows);
  std::cout << suite.name << " in simulation (" << ReplayGuardsName(Settings(o).guards) << "): picking " << t.pick_successes << "/" << t.pick_trials << " ("
            << Percent(t.pick_successes, t.pick_trials) << "), placing " << t.place_successes << "/" << t.place_trials
            << " (" << Percent(t.place_successes, t.place_trials) << ")";
  if (t.pick_cases_without_plan + t.place_cases_without_plan > 0) {
    std::cout << "; no plan for " << t.pick_cases_without_plan << " picking and " << t.place_cases_without_plan
              << " placing cases";
  }
  if (!reference.empty()) {
    std::cout << "; paper: picking " << Percent(t.paper_pick_successes, t.paper_pick_trials) << ", placing "
              << Percent(t.paper_place_successes, t.paper_place_trials);
  }
  std::cout << " -> " << base << ".{csv,md,svg}\n";
  return kExitOk;
}

int RunSimulate(const SimulateOptions& o) {
  if (o.plan.empty() == o.suite.empty()) throw CLI::ValidationError("PLAN", "give either a plan file or --suite SUITE");
  if (o.trials && (*o.trials < 1 || *o.trials > input_limits::kMaxTrials)) {
    throw CLI::ValidationError("--trials", "must be from 1 to " + std::to_string(input_limits::kMaxTrials));
  }
  if (o.screen < 0 || o.screen > input_limits::kMaxTrials) {
    throw CLI::ValidationError("--screen", "must be from 0 to " + std::to_string(input_limits::kMaxTrials));
  }
  if (o.screen > 0 && o.suite.empty()) throw CLI::ValidationError("--screen", "needs --suite");
  if (o.threads < 0 || o.threads > input_limits::kMaxThreads) {
    throw CLI::ValidationError("--threads", "must be from 0 to " + std::to_string(input_limits::kMaxThreads) +
                                                " (0: one per core)");
  }
  if (!(o.time_scale >= 1.0 && o.time_scale <= input_limits::kMaxTimeScale)) {
    throw CLI::ValidationError("--time-scale", "must be in [1, " + std::to_string(static_cast<int>(input_limits::kMaxTimeScale)) + "]");
  }
  // Plausible arms. The scene itself refuses a mount too stiff for the simulation's
  // timestep at the plan's finger distance (exit 65; docs/simulation.md).
  if (!(o.mount_stiffness >= 100.0 && o.mount_stiffness <= 1.0e5))
    throw CLI::ValidationError("--mount-stiffness", "must be in [100, 100000] N/m");
  if (!(o.mount_rotation_stiffness >= 0.0 && o.mount_rotation_stiffness <= 100.0))
    throw CLI::ValidationError("--mount-rotation-stiffness", "must be in [0, 100] N m/rad (0: the finger springs alone)");
  if (o.max_grip_force && o.suite.empty()) throw CLI::ValidationError("--max-grip-force", "needs --suite");
  if (o.allow_squeeze && o.suite.empty()) throw CLI::ValidationError("--allow-squeeze", "needs --suite");
  if (!o.trajectory.empty() && o.plan.empty())
    throw CLI::ValidationError("--trajectory", "needs the plan it was made from (PLAN), not --suite");
  if (o.max_grip_force && !(*o.max_grip_force > 0.0)) throw CLI::ValidationError("--max-grip-force", "must be > 0 N");
  if (!ParsePlannerName(o.planner)) {
    throw CLI::ValidationError("--planner", "unknown planner '" + o.planner + "' (see tippick plan --list-planners)");
  }
  const NoiseModel noise = ParseNoiseSpec(o.noise);
  // Without noise every trial is the same: one is enough unless asked for more.
  const int trials = o.trials.value_or(noise.IsNone() ? 1 : 10);
  return o.suite.empty() ? RunOnePlan(o, noise, trials) : RunSuite(o, noise, trials);
}

}  // namespace

void RegisterSimulate(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* c = app.add_subcommand("simulate", "Replay a plan in a physics engine (MuJoCo): success and why not");
  c->add_option("PLAN", o->plan, "plan file (JSON)")->check(FileName());
  c->add_option("--trajectory", o->trajectory,
                "replay this trajectory of PLAN (tippick trajectory's CSV): the fingers follow its samples, the plan "
                "gives the object and what is checked")
      ->check(FileName());
  c->add_flag("--unverified", o->unverified,
              "replay a plan that tippick verify rejects by its waypoint rules (1-5, start, end), and say so; "
              "without it such a plan is refused (exit 65)");
  c->add_flag("--guarded", o->guarded,
              "run the reactive guards: a regrasp's landing waits until finger 2 presses, the lift's start until a "
              "listed finger touches (default: open loop, as an arm playing its trajectory)");
  c->add_option("--suite", o->suite, "plan and simulate every case of a suite file instead (YAML)")->check(FileName());
  c->add_option("-o,--output", o->output, "with --suite: folder for SUITE_simulation.{csv,md,svg}")->check(FileName());
  c->add_option("--paper", o->reference,
                "with --suite: the paper's results, one row per case (default SUITE_paper.csv beside the suite)")->check(FileName());
  c->add_option("--planner", o->planner, "with --suite: planner of the cases (default analytic)");
  c->add_option("--screen", o->screen,
                "with --suite: plan with every planner of the suite and keep the plan that does best in a "
                "noise-free replay and this many noisy screening trials (default 0: --planner only)");
  c->add_option("--max-grip-force", o->max_grip_force,
                "with --suite: plan lifts that need at most this total normal force between the fingers, N");
  c->add_flag("--allow-squeeze", o->allow_squeeze,
              "with --suite: the analytic planner falls back to the paper's model, which may rely on the "
              "fingers squeezing, where no squeeze-free plan exists");
  c->add_option("--trials", o->trials, "Monte-Carlo trials (default 10; 1 with --noise none)");
  c->add_option("--noise", o->noise,
                "none, paper (default), or NAME=VALUE,... of com, mass, mu_ground, mu_finger, finger, torque "
                "(docs/simulation.md)");
  c->add_option("--seed", o->seed, "random seed of the noise (default 1)")->transform(SeedValidator());
  c->add_option("--time-scale", o->time_scale, "play the plan this many times slower (default 1)");
  c->add_option("--mount-stiffness", o->mount_stiffness,
                "the arm's stiffness at each finger, in the plane, N/m (default 3000; an estimate: set your arm's)");
  c->add_option("--mount-rotation-stiffness", o->mount_rotation_stiffness,
                "the arm's stiffness against turning the gripper, N m/rad (default 7.5; 0: the finger springs "
                "alone)");
  c->add_option("--threads", o->threads,
                "trials run on this many threads (default 0: one per core; 1: one after another); "
                "the results do not depend on it");
  c->add_flag("--json", o->json, "print {trials, successes, failures} as JSON");
  c->callback([o, &exit_code] { exit_code = RunSimulate(*o); });
}

}  // namespace tippick::cli
