// OMPL control planners over the hybrid state space (docs/planner.md, "OMPL hybrid
// search"). Why ompl::control: a motion between two hybrid states is an atomic
// operation (tip, regrasp, lift) that only a propagator can execute; a geometric
// planner's straight-line interpolation between two sampled states is almost never
// such an operation.
//
// State space (compound): theta, x, u as 1-D real vector spaces, grasp mode and pivot
// as DiscreteStateSpace components. Control space (compound): the operation as a
// DiscreteControlSpace value and two parameters in [-1, 1]. One propagation step runs
// one operation.
//
// Determinism (DESIGN.md's OMPL traps): OMPL seeds every new RNG from one process-wide
// sequence, and RNG::setSeed works only before the first RNG exists, so a second plan
// in the same process would differ. Here every generator the search draws from - the
// state sampler, the control sampler and the planner's own - gets a local seed
// derived from the plan's seed, and nearest-neighbour queries use OMPL's sqrt-approximate
// structure, which draws no random numbers (GNAT picks its pivots with yet another
// RNG, not seedable from outside).

#include "ompl_hybrid.h"
#include "planning/finish.h"
#include "planning/number_text.h"
#include "planning/timing.h"

#include <algorithm>
#include <optional>
#include <chrono>
#include <cmath>
#include <atomic>
#include <cstdio>

#include <CGAL/Random.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DiscreteStateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/ControlSampler.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/pdst/PDST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/DiscreteControlSpace.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/datastructures/NearestNeighborsSqrtApprox.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "tippick/errors.h"
#include "tippick/planning/collision.h"
#include "tippick/planning/verify.h"

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace tippick::omplx {
namespace {

using hybrid::Action;
using hybrid::Control;
using hybrid::Model;
using hybrid::State;

std::uint_fast32_t Fold(std::uint64_t seed, std::uint64_t stream) {
  // SplitMix64 finaliser: well-spread local seeds for the sampler streams.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<std::uint_fast32_t>((z ^ (z >> 31)) & 0xFFFFFFFFu);
}

double Real(const ob::State* s, int component) {
  return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(component)->values[0];
}
double& Real(ob::State* s, int component) {
  return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(component)->values[0];
}
int Discrete(const ob::State* s, int component) {
  return s->as<ob::CompoundState>()->as<ob::DiscreteStateSpace::StateType>(component)->value;
}
int& Discrete(ob::State* s, int component) {
  return s->as<ob::CompoundState>()->as<ob::DiscreteStateSpace::StateType>(component)->value;
}

State ModelState(const ob::State* s) {
  State m;
  m.theta = Real(s, kTheta);
  m.x = Real(s, kX);
  m.u = Real(s, kU);
  m.grasp = Discrete(s, kGrasp);
  m.pivot = Discrete(s, kPivot);
  return m;
}

void WriteState(const State& m, ob::State* s) {
  Real(s, kTheta) = m.theta;
  Real(s, kX) = m.x;
  Real(s, kU) = m.u;
  Discrete(s, kGrasp) = m.grasp;
  Discrete(s, kPivot) = m.pivot;
}

Control ModelControl(const oc::Control* c) {
  const auto* cc = c->as<oc::CompoundControl>();
  Control m;
  m.action = static_cast<Action>(cc->as<oc::DiscreteControlSpace::ControlType>(0)->value);
  const double* p = cc->as<oc::RealVectorControlSpace::ControlType>(1)->values;
  m.a = p[0];
  m.b = p[1];
  return m;
}

/// The compound space with its weighted distance written out (the generic one calls
/// five virtual sub-distances and dominated the search's time).
class HybridStateSpace : public ob::CompoundStateSpace {
 public:
  HybridStateSpace(double x_weight, double u_weight) : x_weight_(x_weight), u_weight_(u_weight) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    return std::abs(Real(a, kTheta) - Real(b, kTheta)) + x_weight_ * std::abs(Real(a, kX) - Real(b, kX)) +
           u_weight_ * std::abs(Real(a, kU) - Real(b, kU)) +
           kGraspWeight * std::abs(Discrete(a, kGrasp) - Discrete(b, kGrasp)) +
           kPivotWeight * std::abs(Discrete(a, kPivot) - Discrete(b, kPivot));
  }
  static constexpr double kGraspWeight = 0.5;
  static constexpr double kPivotWeight = 0.01;

 private:
  double x_weight_, u_weight_;
};

/// Uniform samples of the whole space, from a seeded generator.
class HybridSampler : public ob::StateSampler {
 public:
  HybridSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* s) override {
    const auto* c = space_->as<ob::CompoundStateSpace>();
    for (int k : {kTheta, kX, kU}) {
      const ob::RealVectorBounds& b = c->getSubspace(k)->as<ob::RealVectorStateSpace>()->getBounds();
      Real(s, k) = rng_.uniformReal(b.low[0], b.high[0]);
    }
    for (int k : {kGrasp, kPivot}) {
      const auto* d = c->getSubspace(k)->as<ob::DiscreteStateSpace>();
      Discrete(s, k) = rng_.uniformInt(d->getLowerBound(), d->getUpperBound());
    }
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    space_->copyState(s, near);
    for (int k : {kTheta, kX, kU}) Real(s, k) += rng_.uniformReal(-distance, distance);
    space_->enforceBounds(s);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double stddev) override {
    space_->copyState(s, mean);
    for (int k : {kTheta, kX, kU}) Real(s, k) += rng_.gaussian(0.0, stddev);
    space_->enforceBounds(s);
  }
};

/// Uniform operations and parameters, from a seeded generator.
class OperationSampler : public oc::ControlSampler {
 public:
  OperationSampler(const oc::ControlSpace* space, std::uint_fast32_t seed) : oc::ControlSampler(space) {
    rng_.setLocalSeed(seed);
  }
  void sample(oc::Control* control) override {
    auto* cc = control->as<oc::CompoundControl>();
    cc->as<oc::DiscreteControlSpace::ControlType>(0)->value = rng_.uniformInt(0, hybrid::kActionCount - 1);
    double* p = cc->as<oc::RealVectorControlSpace::ControlType>(1)->values;
    p[0] = rng_.uniformReal(-1.0, 1.0);
    p[1] = rng_.uniformReal(-1.0, 1.0);
  }
};

class Propagator : public oc::StatePropagator {
 public:
  Propagator(const oc::SpaceInformationPtr& si, const Model& model) : oc::StatePropagator(si), model_(model) {}
  void propagate(const ob::State* state, const oc::Control* control, double /*duration*/,
                 ob::State* result) const override {
    WriteState(model_.Apply(ModelState(state), ModelControl(control)), result);
  }
  bool canPropagateBackward() const override { return false; }

 private:
  const Model& model_;
};

class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const Model& model) : ob::StateValidityChecker(si), model_(model) {}
  bool isValid(const ob::State* s) const override {
    return si_->satisfiesBounds(s) && model_.IsValid(ModelState(s));
  }

 private:
  const Model& model_;
};

/// Lifted states are the goal; elsewhere the distance guides approximate solutions.
/// Remembers that a planner has reached it (SST, an optimising planner, would
/// otherwise go on until the time limit). For RRT's and SST's goal bias it offers
/// lifted states that hold, found once by seeded rejection sampling.
class LiftedGoal : public ob::GoalSampleableRegion {
 public:
  LiftedGoal(const ob::SpaceInformationPtr& si, const Model& model, const State& start, std::uint_fast32_t seed)
      : ob::GoalSampleableRegion(si), model_(model) {
    setThreshold(1e-6);  // GoalRegion tests distance < threshold; non-lifted states are >= 0.1 away
    rng_.setLocalSeed(seed);
    const Polygon& poly = model.problem().object.polygon;
    for (int attempt = 0; attempt < kAttempts && static_cast<int>(goals_.size()) < kGoals; ++attempt) {
      State g;
      g.theta = start.theta + rng_.uniformReal(-kPi, kPi);
      g.u = rng_.uniformReal(0.0, model.perimeter());
      g.grasp = rng_.uniformInt(0, 1);
      // The lowest vertex at this rotation is the pivot it was lifted from.
      int lowest = 0;
      double lowest_y = INFINITY;
      for (int i = 0; i < poly.size(); ++i) {
        const double y = Rotate(g.theta, poly.vertex(i)).y();
        if (y < lowest_y) {
          lowest_y = y;
          lowest = i;
        }
      }
      g.pivot = lowest + poly.size();
      g.x = start.x;
      if (model.IsValid(g)) goals_.push_back(g);
    }
  }
  double distanceGoal(const ob::State* s) const override {
    const State m = ModelState(s);
    if (model_.IsLifted(m) && model_.IsValid(m)) {
      reached_ = true;
      return 0.0;
    }
    return 0.1 + model_.GoalDistance(m);
  }
  void sampleGoal(ob::State* s) const override {
    WriteState(goals_[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(goals_.size()) - 1))], s);
  }
  unsigned int maxSampleCount() const override { return static_cast<unsigned int>(goals_.size()); }
  bool reached() const { return reached_; }
  void Reset() { reached_ = false; }

 private:
  static constexpr int kAttempts = 400;
  static constexpr int kGoals = 32;
  const Model& model_;
  std::vector<State> goals_;
  mutable ompl::RNG rng_;
  mutable std::atomic<bool> reached_{false};
};

/// For KPIECE1, EST and PDST: object rotation, finger 1's place (as an angle) and
/// the grasp mode.
class HybridProjection : public ob::ProjectionEvaluator {
 public:
  HybridProjection(const ob::StateSpace* space, double perimeter) : ob::ProjectionEvaluator(space), perimeter_(perimeter) {}
  unsigned int getDimension() const override { return 3; }
  void defaultCellSizes() override { cellSizes_ = {0.2, 0.5, 1.0}; }
  void project(const ob::State* s, Eigen::Ref<Eigen::VectorXd> out) const override {
    out[0] = Real(s, kTheta);
    out[1] = 2 * kPi * Real(s, kU) / perimeter_;
    out[2] = Discrete(s, kGrasp);
  }

 private:
  double perimeter_;
};

/// An OMPL control planner with its own seeded generator, stopping as soon as it
/// reaches the goal (so the result does not depend on the time limit).
template <class P>
class FirstSolution : public P {
 public:
  FirstSolution(const oc::SpaceInformationPtr& si, std::uint_fast32_t seed) : P(si) { this->rng_.setLocalSeed(seed); }
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    auto* goal = dynamic_cast<LiftedGoal*>(this->pdef_->getGoal().get());
    if (goal == nullptr) return P::solve(ptc);
    goal->Reset();
    const ob::PlannerTerminationCondition reached([goal] { return goal->reached(); });
    return P::solve(ob::plannerOrTerminationCondition(ptc, reached));
  }
};

std::string Num(double v) { return NumberText(v, 4); }

}  // namespace

HybridSetup::HybridSetup(const PlanningProblem& problem, const hybrid::ModelOptions& model_options,
                         std::uint64_t seed)
    : model_(std::make_unique<Model>(problem, model_options)), seed_(seed) {
  CGAL::get_default_random() = CGAL::Random(static_cast<unsigned int>(Fold(seed, 99)));
  const Model& model = *model_;
  const std::vector<State> starts = model.StartStates();
  const int n = model.vertex_count();
  const double diameter = problem.object.polygon.Diameter();
  const double reach = model.perimeter() + diameter;  // a full roll and then some

  const double x_weight = 2.0 / diameter, u_weight = 2 * kPi / model.perimeter();
  auto space = std::make_shared<HybridStateSpace>(x_weight, u_weight);
  auto add_real = [&](const char* name, double low, double high, double weight) {
    auto r = std::make_shared<ob::RealVectorStateSpace>(1);
    r->setBounds(low, high);
    r->setName(name);
    space->addSubspace(r, weight);
  };
  add_real("theta", -3 * kPi, 3 * kPi, 1.0);
  add_real("x", problem.scene.start_x - reach, problem.scene.start_x + reach, x_weight);
  add_real("u", 0.0, model.perimeter(), u_weight);
  auto grasp = std::make_shared<ob::DiscreteStateSpace>(0, hybrid::kBroken);
  grasp->setName("grasp");
  space->addSubspace(grasp, HybridStateSpace::kGraspWeight);
  auto pivot = std::make_shared<ob::DiscreteStateSpace>(0, 2 * n - 1);
  pivot->setName("pivot");
  space->addSubspace(pivot, HybridStateSpace::kPivotWeight);
  space->lock();
  auto sampler_streams = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([seed, sampler_streams](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<HybridSampler>(s, Fold(seed, 1000 + (*sampler_streams)++));
  });
  space->registerDefaultProjection(std::make_shared<HybridProjection>(space.get(), model.perimeter()));

  auto controls = std::make_shared<oc::CompoundControlSpace>(space);
  controls->addSubspace(std::make_shared<oc::DiscreteControlSpace>(space, 0, hybrid::kActionCount - 1));
  auto params = std::make_shared<oc::RealVectorControlSpace>(space, 2);
  ob::RealVectorBounds unit(2);
  unit.setLow(-1.0);
  unit.setHigh(1.0);
  params->setBounds(unit);
  controls->addSubspace(params);
  controls->lock();
  auto control_streams = std::make_shared<std::uint64_t>(0);
  controls->setControlSamplerAllocator([seed, control_streams](const oc::ControlSpace* c) -> oc::ControlSamplerPtr {
    return std::make_shared<OperationSampler>(c, Fold(seed, 2000 + (*control_streams)++));
  });

  setup_ = std::make_unique<oc::SimpleSetup>(controls);
  const oc::SpaceInformationPtr& si = setup_->getSpaceInformation();
  si->setPropagationStepSize(1.0);
  si->setMinMaxControlDuration(1, 4);
  setup_->setStateValidityChecker(std::make_shared<Validity>(si, model));
  setup_->setStatePropagator(std::make_shared<Propagator>(si, model));
  setup_->setGoal(std::make_shared<LiftedGoal>(si, model, starts.empty() ? State{} : starts.front(), Fold(seed, 4000)));
  // Plan length in operations (SST asks for an objective; the others ignore it).
  setup_->getProblemDefinition()->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  std::vector<State> all_starts = starts;
  const std::vector<State> grasped = model.GraspedStartStates(starts);
  grasped_starts_ = static_cast<int>(grasped.size());
  all_starts.insert(all_starts.end(), grasped.begin(), grasped.end());
  for (const State& s : all_starts) {
    ob::ScopedState<> start(space);
    WriteState(s, start.get());
    setup_->getProblemDefinition()->addStartState(start);
  }
  starts_ = static_cast<int>(starts.size());
}

HybridSetup::~HybridSetup() = default;

int HybridSetup::start_count() const { return starts_; }

hybrid::State HybridSetup::ToModel(const ob::State* s) const { return ModelState(s); }
void HybridSetup::FromModel(const hybrid::State& m, ob::State* s) const { WriteState(m, s); }

ob::PlannerPtr HybridSetup::MakePlanner(const std::string& name, std::uint64_t seed) {
  const oc::SpaceInformationPtr& si = setup_->getSpaceInformation();
  const std::uint_fast32_t local = Fold(seed, 3000);
  if (name == "RRT") {
    auto p = std::make_shared<FirstSolution<oc::RRT>>(si, local);
    p->setNearestNeighbors<ompl::NearestNeighborsSqrtApprox>();
    return p;
  }
  if (name == "SST") {
    auto p = std::make_shared<FirstSolution<oc::SST>>(si, local);
    p->setProblemDefinition(setup_->getProblemDefinition());  // SST's setup needs it
    p->setNearestNeighbors<ompl::NearestNeighborsSqrtApprox>();
    // OMPL's default pruning radius (0.1) prunes the few states that lead to a lift:
    // with it, SST found no beverage-container pick in 3 s; with 0.02 it does.
    p->setPruningRadius(0.02);
    return p;
  }
  if (name == "KPIECE1") return std::make_shared<FirstSolution<oc::KPIECE1>>(si, local);
  if (name == "EST") return std::make_shared<FirstSolution<oc::EST>>(si, local);
  if (name == "PDST") return std::make_shared<FirstSolution<oc::PDST>>(si, local);
  ThrowInvalidData("unknown planner 'ompl:" + name + "' (see tippick plan --list-planners)");
}

Plan HybridSetup::BlankPlan(const std::string& planner, std::uint64_t seed) const {
  return PlanSkeleton(model_->problem(), planner, seed);
}

namespace {

// The operations of a solution path replayed through the model from the path's start.
//
// PDST takes two states within float epsilon of each other for one
// (findDurationAndAncestor), so its path may join motions at states a few nm apart
// that the operations from the start do not reproduce; a regrasp then lands from one
// and fails from the other by rounding, or a later operation of the segment does (the
// search made them all from the path's state). Where the path's own state at a
// segment's start differs from the replayed one but is within kJoin of it, the replay
// goes on from the path's state (the result is checked like any other, and verified).
class PathReplay {
 public:
  struct Op {
    Control control;
    std::optional<State> anchor;  ///< the path's own state where its segment starts
  };

  PathReplay(const Model& model, const oc::PathControl& path, double step) : model_(model) {
    for (std::size_t i = 0; i < path.getControlCount(); ++i) {
      const long steps = std::lround(path.getControlDuration(i) / step);
      for (long k = 0; k < steps; ++k) {
        ops.push_back(Op{ModelControl(path.getControl(i)), std::nullopt});
        if (k == 0) ops.back().anchor = ModelState(path.getState(i));
      }
    }
    start_ = ModelState(path.getState(0));
  }

  std::vector<Op> ops;

  // Replays `list` from the start; true when every state is valid. `end`, when given,
  // gets the last state; `trace`, when given, the recording.
  bool ReplayTo(const std::vector<Op>& list, hybrid::Trace* trace, State* end) const {
    State s = start_;
    // A grasped start (an antipodal grasp offered to the search) begins with its approach.
    if (start_.grasp != hybrid::kNoGrasp && !model_.RecordApproach(start_, trace)) return false;
    for (const Op& op : list) {
      // Tried without the trace first, so that a failed attempt records nothing.
      const bool rejoin = op.anchor && !Same(s, *op.anchor) && Near(s, *op.anchor);
      const State next = model_.Apply(rejoin ? *op.anchor : s, op.control);
      if (!model_.IsValid(next)) return false;
      if (trace) model_.Apply(rejoin ? *op.anchor : s, op.control, trace);
      s = next;
    }
    if (end) *end = s;
    return true;
  }

  // Replays `list` to a lifted state.
  bool Replays(const std::vector<Op>& list, hybrid::Trace* trace = nullptr) const {
    State end;
    return ReplayTo(list, trace, &end) && model_.IsLifted(end);
  }

  // Greedy, deterministic: drops runs of operations the rest of the plan does not
  // need, longer runs first (a tip and the tip back are only dropped together), until
  // no run can go.
  void Simplify() {
    constexpr std::size_t kLongestRun = 6;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t run = std::min(kLongestRun, ops.size()); run >= 1; --run) {
        for (std::size_t i = 0; i + run <= ops.size();) {
          std::vector<Op> shorter = ops;
          shorter.erase(shorter.begin() + static_cast<long>(i), shorter.begin() + static_cast<long>(i + run));
          if (Replays(shorter)) {
            ops = std::move(shorter);
            changed = true;
          } else {
            ++i;
          }
        }
      }
    }
  }

  // A lift near the edge of the finger's friction cone holds only with the last bit of
  // friction, and the search takes the first lift it meets (in the replay such lifts
  // slip out: docs/simulation.md). Where the path lifts outside half the cone, it tips
  // on first, up to three tips in either direction (the last tip's first), to where a
  // lift within half the cone holds, as the analytic planner's first pass does: a tip
  // ends where such a lift first becomes possible.
  void DeepenLift() {
    const double half_cone = 0.5 * model_.options().lift_cone_fraction;
    State before_lift;
    const std::vector<Op> head(ops.begin(), ops.empty() ? ops.end() : ops.end() - 1);
    if (ops.empty() || ops.back().control.action != Action::kLift || !ReplayTo(head, nullptr, &before_lift) ||
        model_.LiftHolds(before_lift, half_cone)) {
      return;
    }
    double last_tip = 1.0;
    for (const Op& op : head) {
      if (op.control.action == Action::kTip) last_tip = op.control.a > 0 ? 1.0 : -1.0;
    }
    for (int tips = 1; tips <= 3; ++tips) {
      for (const double dir : {last_tip, -last_tip}) {
        std::vector<Op> deeper = head;
        deeper.insert(deeper.end(), static_cast<std::size_t>(tips), Op{Control{Action::kTip, dir, 0.0}, std::nullopt});
        State end;
        if (!ReplayTo(deeper, nullptr, &end) || !model_.LiftHolds(end, half_cone)) continue;
        deeper.push_back(ops.back());
        if (!Replays(deeper)) continue;
        ops = std::move(deeper);
        return;
      }
    }
  }

 private:
  static constexpr double kJoin = 1e-7;
  static bool Near(const State& a, const State& b) {
    return a.grasp == b.grasp && a.pivot == b.pivot && std::abs(a.theta - b.theta) <= kJoin &&
           std::abs(a.x - b.x) <= kJoin && std::abs(a.u - b.u) <= kJoin;
  }
  static bool Same(const State& a, const State& b) {
    return a.grasp == b.grasp && a.pivot == b.pivot && a.theta == b.theta && a.x == b.x && a.u == b.u;
  }

  const Model& model_;
  State start_;
};

}  // namespace

void HybridSetup::ToPlan(const oc::PathControl& path, bool simplify, Plan* plan, OmplPlanInfo* info) const {
  const Model& model = *model_;
  PathReplay replay(model, path, setup_->getSpaceInformation()->getPropagationStepSize());
  if (!replay.Replays(replay.ops)) throw InternalError("the OMPL search's path does not replay in the model");
  const int found = static_cast<int>(replay.ops.size());
  if (simplify) replay.Simplify();
  replay.DeepenLift();
  hybrid::Trace trace;
  replay.Replays(replay.ops, &trace);
  const PlanningProblem& p = model.problem();
  const quasistatic::FinishResult finished =
      quasistatic::FinishPlan(p, CollisionWorld(p.scene), std::move(trace.steps), std::move(trace.waypoints), plan);
  // The model certified every state, so a plan it refuses is the model's fault.
  if (finished.failure == quasistatic::FinishFailure::kVerification) {
    throw InternalError("the OMPL plan failed verification: " + finished.message);
  }
  if (finished.failure == quasistatic::FinishFailure::kCollision) {
    throw InternalError("the OMPL plan collides: " + finished.message);
  }
  if (info) {
    info->operations = static_cast<int>(replay.ops.size());
    info->operations_found = found;
    info->regrasps = trace.regrasps;
    info->min_margin = trace.min_margin;
  }
}

}  // namespace tippick::omplx

namespace tippick {

const std::vector<std::string>& OmplPlannerNames() {
  static const std::vector<std::string> names{"RRT", "KPIECE1", "EST", "PDST", "SST"};
  return names;
}

void SeedOmplOnce(std::uint64_t seed) {
  static bool seeded = false;
  if (seeded) return;
  seeded = true;
  ompl::RNG::setSeed(omplx::Fold(seed, 0));
}

void SetOmplConsole(bool informative) {
  ompl::msg::setLogLevel(informative ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
}

Plan PlanOmpl(const PlanningProblem& problem, const OmplPlannerOptions& options, OmplPlanInfo* info) {
  const auto clock_start = std::chrono::steady_clock::now();
  const std::vector<std::string>& names = OmplPlannerNames();
  if (std::find(names.begin(), names.end(), options.planner) == names.end()) {
    ThrowInvalidData("unknown planner 'ompl:" + options.planner + "' (see tippick plan --list-planners)");
  }
  if (!(options.time_limit > 0) || !std::isfinite(options.time_limit)) {
    ThrowInvalidData("the time limit must be a finite number of seconds > 0");
  }
  omplx::HybridSetup setup(problem, options.model, options.seed);
  Plan plan = setup.BlankPlan(PlannerName{options.planner}.ToString(), options.seed);
  auto finish = [&](Plan& p) {
    p.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    return p;
  };
  if (setup.start_count() == 0) {
    plan.status = PlanStatus::kInfeasible;
    plan.reason = "no stable resting edge of the object is clear of the obstacles";
    return finish(plan);
  }
  if (problem.arm && setup.grasped_start_count() == 0) {
    // With the arm the approach can only make the grasps GraspedStartStates lists.
    plan.status = PlanStatus::kInfeasible;
    plan.reason = "the arm can make no valid grasp on the resting object: it holds finger 1 " +
                  omplx::Num(problem.arm->link_a * 1000) + " mm from its motor axis, and no boundary point there " +
                  "takes a grasp at delta " + omplx::Num(problem.gripper.delta * 1000) +
                  " mm that is in equilibrium, clear and within the joint limits";
    return finish(plan);
  }
  oc::SimpleSetup& ss = setup.simple_setup();
  ss.setPlanner(setup.MakePlanner(options.planner, options.seed));
  ss.setup();
  const auto search_start = std::chrono::steady_clock::now();
  ss.solve(options.time_limit);
  const double search_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - search_start).count();
  if (info) info->search_time_s = search_time;
  if (!ss.haveExactSolutionPath()) {
    plan.status = PlanStatus::kTimeout;
    plan.reason = PlannerName{options.planner}.ToString() + " found no pick in " + omplx::Num(options.time_limit) + " s";
    if (problem.arm) {
      plan.reason += " within the arm's reach (" + std::to_string(setup.grasped_start_count()) +
                     " grasps the arm can make on the resting object)";
    }
    return finish(plan);
  }
  setup.ToPlan(ss.getSolutionPath(), options.simplify, &plan, info);
  return finish(plan);
}

}  // namespace tippick
