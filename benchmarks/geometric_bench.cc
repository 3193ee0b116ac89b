// The road not taken, measured: OMPL's geometric RRT on the same hybrid state
// space, with a motion validator that accepts a motion only when it is one atomic
// operation of the hybrid model (a tip, a regrasp, a lift or the approach that ends
// exactly in the next state). docs/planner.md argues that such a planner cannot
// work: two states it samples or interpolates are almost never one operation apart.
// This benchmark counts how often it solves the beverage container, and how many of
// its uniformly sampled states are valid at all.

#include <benchmark/benchmark.h>

#include <cmath>
#include <sstream>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>

#include "planning/ompl_hybrid.h"
#include "tippick/io/object_file.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace tippick::bench {
namespace {

using hybrid::Action;
using hybrid::Control;
using hybrid::State;

bool Same(const State& a, const State& b) {
  return a.grasp == b.grasp && a.pivot == b.pivot && std::abs(a.theta - b.theta) < 1e-9 &&
         std::abs(a.x - b.x) < 1e-9 && std::abs(a.u - b.u) < 1e-9;
}

// s1 -> s2 is valid when one operation of the model takes s1 exactly to s2.
class OneOperation : public ob::MotionValidator {
 public:
  OneOperation(const ob::SpaceInformationPtr& si, const omplx::HybridSetup& setup)
      : ob::MotionValidator(si), setup_(setup) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const hybrid::Model& model = setup_.model();
    const State a = setup_.ToModel(s1), b = setup_.ToModel(s2);
    std::vector<Control> candidates;
    candidates.push_back({Action::kTip, (b.theta - a.theta) / hybrid::ModelOptions{}.max_tip, 0.0});
    for (double dir : {-1.0, 1.0}) {
      candidates.push_back({Action::kRegraspAbout1, dir, 0.0});
      candidates.push_back({Action::kRegraspAbout2, dir, 0.0});
    }
    candidates.push_back({Action::kLift, 0.0, 0.0});
    const int modes = hybrid::kMaxModes;
    candidates.push_back({Action::kApproach, 2 * b.u / model.perimeter() - 1, 2 * (b.grasp + 0.5) / modes - 1});
    for (const Control& c : candidates) {
      if (std::abs(c.a) > 1.0) continue;
      const State r = model.Apply(a, c);
      if (r.grasp != hybrid::kBroken && model.IsValid(r) && Same(r, b)) return true;
    }
    return false;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
      si_->copyState(last.first, s1);
      last.second = 0.0;
    }
    return ok;
  }

 private:
  const omplx::HybridSetup& setup_;
};

class Lifted : public ob::GoalRegion {
 public:
  Lifted(const ob::SpaceInformationPtr& si, const omplx::HybridSetup& setup) : ob::GoalRegion(si), setup_(setup) {
    setThreshold(1e-6);
  }
  double distanceGoal(const ob::State* s) const override {
    const State m = setup_.ToModel(s);
    return setup_.model().IsLifted(m) && setup_.model().IsValid(m) ? 0.0 : 1.0;
  }

 private:
  const omplx::HybridSetup& setup_;
};

void BM_GeometricRRT(benchmark::State& state) {
  PlanningProblem problem{ReadObjectFile(DataDirectory() + "/objects/beverage_container.yaml", BundledSurfaces()),
                          GripperSpec{0.059, 0.004}};
  problem.mu_ground = 0.9;
  problem.mu_finger = 0.5;
  int solved = 0, runs = 0;
  long valid = 0, sampled = 0;
  for (auto _ : state) {
    omplx::HybridSetup hybrid(problem, hybrid::ModelOptions{}, static_cast<std::uint64_t>(runs + 1));
    const ob::StateSpacePtr space = hybrid.simple_setup().getStateSpace();
    og::SimpleSetup ss(space);
    const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
    ss.setStateValidityChecker(
        [&](const ob::State* s) { return si->satisfiesBounds(s) && hybrid.model().IsValid(hybrid.ToModel(s)); });
    si->setMotionValidator(std::make_shared<OneOperation>(si, hybrid));
    for (const State& s : hybrid.model().StartStates()) {
      ob::ScopedState<> start(space);
      hybrid.FromModel(s, start.get());
      ss.addStartState(start);
    }
    ss.setGoal(std::make_shared<Lifted>(si, hybrid));
    ss.setPlanner(std::make_shared<og::RRT>(si));
    ss.setup();
    // How many uniform samples a geometric planner draws are valid states at all.
    ob::StateSamplerPtr sampler = si->allocStateSampler();
    ob::State* s = si->allocState();
    for (int k = 0; k < 20000; ++k) {
      sampler->sampleUniform(s);
      valid += si->isValid(s);
      ++sampled;
    }
    si->freeState(s);
    solved += ss.solve(2.0) == ob::PlannerStatus::EXACT_SOLUTION;
    ++runs;
  }
  std::ostringstream label;
  label << "solved=" << solved << "/" << runs << " limit=2s valid_samples=" << valid << "/" << sampled;
  state.SetLabel(label.str());
}
BENCHMARK(BM_GeometricRRT)->Iterations(5)->Repetitions(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tippick::bench
