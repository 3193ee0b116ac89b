// ompl::tools::Benchmark over tippick's planners. The analytic planner runs as an
// ompl::base::Planner too, so it lands in the same tables; its solution path in OMPL
// terms is only the start state (the procedure does not move through the hybrid
// state space's operations), so judge it by the extra properties, which are computed
// from the Plan for every planner alike.

#include "tippick/planning/benchmark.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include <ompl/tools/benchmark/Benchmark.h>

#include "ompl_hybrid.h"
#include "planning/number_text.h"
#include "tippick/errors.h"
#include "tippick/mechanics/equilibrium.h"
#include "tippick/planning/analytic_planner.h"
#include "tippick/planning/collision.h"
#include "tippick/planning/verify.h"

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace tippick {
namespace {

// The planners of one case get seeds this far apart (a prime), so that no two draw the
// same stream.
constexpr std::uint64_t kPlannerSeedStride = 7919;

class AnalyticPlanner : public ob::Planner {
 public:
  AnalyticPlanner(const oc::SpaceInformationPtr& si, const PlanningProblem& problem)
      : ob::Planner(si, "analytic"), problem_(problem) {}

  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& /*ptc: it runs to its end*/) override {
    checkValidity();
    plan_ = PlanAnalytic(problem_);
    if (plan_.status != PlanStatus::kSolved) return ob::PlannerStatus::ABORT;
    auto path = std::make_shared<oc::PathControl>(si_);
    path->append(pdef_->getStartState(0));
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  void clear() override {
    ob::Planner::clear();
    plan_ = Plan{};
  }
  const Plan& plan() const { return plan_; }

 private:
  const PlanningProblem& problem_;
  Plan plan_;
};

// The smallest equilibrium margin over a plan's waypoints, each with the contacts it
// lists (what `tippick verify` checks as rule 4).
double MinimumMargin(const Plan& plan) {
  double lowest = INFINITY;
  for (const Waypoint& w : plan.waypoints) {
    std::vector<Contact> contacts;
    for (const PlanContact& c : w.contacts) contacts.push_back(Contact{c.point, c.normal, c.mu});
    const double margin =
        CheckEquilibrium(contacts, plan.mass, ToWorld(w.object_pose, plan.com), plan.gravity).margin;
    lowest = std::min(lowest, margin);
  }
  return lowest;
}

std::string Text(double v) { return NumberText(v, 9); }

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

std::vector<BenchPlannerResult> RunBenchmark(const std::string& experiment, const PlanningProblem& problem,
                                             const std::vector<std::string>& planners, const BenchSettings& settings,
                                             std::ostream& log, const BenchProgress& progress) {
  if (!(settings.time > 0) || settings.runs < 1 || !(settings.memory > 0)) {
    ThrowInvalidData("benchmark: time and memory must be > 0 and runs >= 1");
  }
  omplx::HybridSetup setup(problem, hybrid::ModelOptions{}, settings.seed);
  oc::SimpleSetup& ss = setup.simple_setup();
  ompl::tools::Benchmark bench(ss, experiment);

  std::map<const ob::Planner*, std::string> names;  // ours: "analytic", "ompl:RRT"
  for (std::size_t i = 0; i < planners.size(); ++i) {
    const std::string& name = planners[i];
    const std::optional<PlannerName> planner = ParsePlannerName(name);
    if (!planner) ThrowInvalidData("benchmark: unknown planner '" + name + "'");
    ob::PlannerPtr p;
    if (planner->analytic()) {
      p = std::make_shared<AnalyticPlanner>(ss.getSpaceInformation(), problem);
    } else {
      p = setup.MakePlanner(planner->ompl, settings.seed + kPlannerSeedStride * (i + 1));
    }
    names[p.get()] = name;
    bench.addPlanner(p);
  }

  std::map<std::string, BenchPlannerResult> results;
  std::map<std::string, std::vector<double>> times;
  std::map<std::string, int> run_index;
  bench.setPreRunEvent([&](const ob::PlannerPtr& p) {
    const std::string& name = names[p.get()];
    if (progress) progress(name, run_index[name], settings.runs);
    ++run_index[name];
  });
  bench.setPostRunEvent([&](const ob::PlannerPtr& p, ompl::tools::Benchmark::RunProperties& run) {
    const std::string& name = names[p.get()];
    BenchPlannerResult& r = results[name];
    r.planner = name;
    ++r.runs;
    const auto time = run.find("time REAL");
    if (time != run.end()) times[name].push_back(std::stod(time->second));

    Plan plan;
    bool have_plan = false;
    if (const auto* analytic = dynamic_cast<const AnalyticPlanner*>(p.get())) {
      plan = analytic->plan();
      have_plan = plan.status == PlanStatus::kSolved;
      if (have_plan) {
        have_plan = VerifyPlan(plan).valid && CollisionWorld(problem.scene).FirstCollision(plan, problem.gripper_body).empty();
      }
    } else if (p->getProblemDefinition()->hasExactSolution()) {
      plan = setup.BlankPlan(name, settings.seed);
      const auto* path = p->getProblemDefinition()->getSolutionPath()->as<oc::PathControl>();
      // ToPlan verifies and checks collisions; a path it refuses (an internal error of
      // the model) is what the log's "verified" column counts, so it is recorded, not thrown.
      try {
        setup.ToPlan(*path, true, &plan, nullptr);
        have_plan = true;
      } catch (const InternalError&) {
        have_plan = false;
      }
    }
    const bool solved = p->getProblemDefinition()->hasExactSolution();
    r.solved += solved;
    r.verified += have_plan;
    run["verified BOOLEAN"] = have_plan ? "1" : "0";
    if (have_plan) {
      int regrasps = 0;
      for (const PlanStep& s : plan.steps) regrasps += s.kind == StepKind::kRegrasp;
      run["steps INTEGER"] = std::to_string(plan.steps.size());
      run["regrasps INTEGER"] = std::to_string(regrasps);
      run["waypoints INTEGER"] = std::to_string(plan.waypoints.size());
      run["min_margin REAL"] = Text(MinimumMargin(plan));
    }
  });

  ompl::tools::Benchmark::Request request(settings.time, settings.memory, static_cast<unsigned int>(settings.runs),
                                          0.05, /*displayProgress=*/false, /*saveConsoleOutput=*/false,
                                          /*simplify=*/false);
  bench.benchmark(request);
  if (!bench.saveResultsToStream(log)) ThrowUnreadable(experiment + ": cannot write the benchmark log");

  std::vector<BenchPlannerResult> out;
  for (const std::string& name : planners) {
    BenchPlannerResult r = results[name];
    r.planner = name;
    r.median_time = Median(times[name]);
    out.push_back(r);
  }
  return out;
}

}  // namespace tippick
