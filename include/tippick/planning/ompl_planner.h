#pragma once
/// Sampling-based search over the hybrid state space with OMPL's control planners
/// (docs/planner.md, "OMPL hybrid search"). No OMPL type appears here.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tippick/planning/defaults.h"
#include "tippick/planning/plan.h"
#include "tippick/planning/problem.h"

namespace tippick {

/// Settings of the hybrid model the OMPL search moves in (docs/planner.md, "The OMPL
/// hybrid search").
struct HybridModelOptions {
  double max_tip = 0.35;          ///< rad, the largest tip of one operation (~20 degrees)
  double max_rotation = defaults::kMaxRotation;  ///< per recorded waypoint, rad
  double max_travel = defaults::kMaxTravel;      ///< per recorded waypoint, m
  /// Lowest vertex height after the lift, m, also with the object turned in the hold
  /// (LiftRise, as the analytic planner's).
  double lift_height = defaults::kLiftHeight;
  /// The finger under the object at the lift: its normal within this fraction of
  /// its friction cone's half-angle from the vertical (1: anywhere in the cone, as
  /// the analytic planner's second pass; tips also stop at half of it).
  double lift_cone_fraction = 1.0;
  /// While tipping, the finger the object does not need stands this far off its face,
  /// m, in the recorded plan (as AnalyticPlannerOptions::tip_clearance; 0 keeps both
  /// on the object). The ground and one finger still certify every tip increment;
  /// the increments also keep where the idle finger would stand within max_travel,
  /// so the tips' increments, and with them the searches, depend on it.
  double tip_clearance = defaults::kTipClearance;
  /// A regrasp's swing keeps the moving finger at least this far from every corner
  /// (vertex) of the object it passes, m; corners this near where the swing leaves or
  /// lands are exempt. A swing that grazes a corner catches it with any error of the
  /// arm (docs/planner.md). 0: no such limit.
  double swing_clearance = 0.001;
};

/// Settings of an OMPL search.
struct OmplPlannerOptions {
  std::string planner = "RRT";  ///< one of OmplPlannerNames(), without the "ompl:" prefix
  double time_limit = 10.0;     ///< s; the search stops at its first solution or here
  std::uint64_t seed = 1;       ///< every random choice of the search derives from it
  bool simplify = true;         ///< drop operations the plan does not need (deterministic)
  HybridModelOptions model;
};

/// What the search did, for reports and benchmarks.
struct OmplPlanInfo {
  double search_time_s = 0.0;  ///< time inside the OMPL planner
  int operations = 0;          ///< atomic operations of the plan, after simplification
  int operations_found = 0;    ///< before simplification
  int regrasps = 0;
  double min_margin = 0.0;     ///< smallest certifying equilibrium margin over the plan, m
};

/// The OMPL control planners tippick offers: RRT, KPIECE1, EST, PDST, SST.
const std::vector<std::string>& OmplPlannerNames();

/// A planner as the command line, suite files and plan files name it: "analytic", or
/// "ompl:NAME" with NAME one of OmplPlannerNames().
struct PlannerName {
  std::string ompl;  ///< the OMPL planner ("RRT", ...); empty: the analytic planner
  bool analytic() const { return ompl.empty(); }
  /// "analytic" or "ompl:NAME".
  std::string ToString() const;
};

/// The planner `text` names; nothing when it names no planner tippick offers.
std::optional<PlannerName> ParsePlannerName(const std::string& text);

/// Searches for a pick (or a place: the pick reversed) and returns it as a dense,
/// verified Plan with planner "ompl:NAME"; status "timeout" when nothing was found in
/// time, "infeasible" when no start is possible. The same problem, options and seed
/// give the same plan, byte for byte apart from planning_time_s, also when called
/// repeatedly in one process. Throws InputError for an invalid problem or an
/// unknown planner name.
Plan PlanOmpl(const PlanningProblem& problem, const OmplPlannerOptions& options = {},
              OmplPlanInfo* info = nullptr);

/// Seeds OMPL's process-wide generator (ompl::RNG::setSeed). Effective only before
/// OMPL creates its first random generator; later calls do nothing. PlanOmpl does not
/// need it (it seeds every generator it uses), but code that adds its own OMPL
/// objects should call it first thing.
void SeedOmplOnce(std::uint64_t seed);

/// OMPL's console messages: with `informative`, OMPL's default (info and up);
/// without, warnings and errors only (what the command line uses).
void SetOmplConsole(bool informative);

}  // namespace tippick
