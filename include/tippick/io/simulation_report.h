#pragma once
/// Reports of a simulated benchmark suite (`tippick simulate --suite`): one row per
/// case, beside the paper's hardware results, as CSV, Markdown and SVG.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tippick/planning/plan.h"

namespace tippick {

/// A row of the paper's Table I (data/benchmarks/table1_paper.csv).
struct PaperRow {
  int id = 0;
  std::string object;    ///< as the paper names it
  std::string task;      ///< "picking" or "placing"
  std::string platform;  ///< "DD arm" or "Sawyer"
  std::string surface;
  int trials = 0;
  int successes = 0;
};

/// Reads the paper's table (columns object_id, object, mass_g, task, platform,
/// surface, trials, successes). Throws InputError (kUnreadable, kInvalidData).
std::vector<PaperRow> ReadPaperTable(const std::string& path);

/// One case of the suite in simulation.
struct SimulationRow {
  std::string name;                ///< the case's name
  Task task = Task::kPick;
  std::string surface;             ///< surface name, or "mu=..." when given as a number
  std::optional<PaperRow> paper;   ///< the paper's row for this case, when known
  std::string plan_status;         ///< "solved", or why no plan (then no trials)
  std::string planner;             ///< the planner whose plan was simulated
  int trials = 0;
  int successes = 0;
  std::map<std::string, int> failures;  ///< failure reason name -> count
};

/// Success totals of picks and places, in simulation and in the paper (its rows only).
struct SimulationTotals {
  int pick_trials = 0, pick_successes = 0, place_trials = 0, place_successes = 0;
  int paper_pick_trials = 0, paper_pick_successes = 0, paper_place_trials = 0, paper_place_successes = 0;
  int pick_cases_without_plan = 0, place_cases_without_plan = 0;  ///< not in the trial counts above
};
SimulationTotals TotalsOf(const std::vector<SimulationRow>& rows);

/// CSV: case, task, surface, paper_platform, paper_trials, paper_successes,
/// paper_rate, plan, planner, trials, successes, rate, failures ("reason:count;...").
std::string SimulationCsv(const std::vector<SimulationRow>& rows);

/// Markdown: a heading, the settings line, the totals, the table.
std::string SimulationMarkdown(const std::vector<SimulationRow>& rows, const std::string& title,
                               const std::string& settings);

/// SVG: success rate per case, the paper's bar beside the simulation's.
std::string SimulationSvg(const std::vector<SimulationRow>& rows, const std::string& title);

}  // namespace tippick
