#pragma once
// The OMPL side of the hybrid search, shared by PlanOmpl and the benchmark driver:
// the state space, the propagator that runs hybrid::Model operations, the seeded
// samplers and planners, and the conversion of a solution path into a Plan.
// Private to the library: OMPL headers stay out of the public ones.

#include <cstdint>
#include <memory>
#include <string>

#include <ompl/control/PathControl.h>
#include <ompl/control/SimpleSetup.h>

#include "planning/hybrid_model.h"
#include "tippick/planning/ompl_planner.h"

namespace tippick::omplx {

/// Component order of the compound state space.
enum Component { kTheta = 0, kX = 1, kU = 2, kGrasp = 3, kPivot = 4 };

/// One planning problem set up for OMPL's control planners.
class HybridSetup {
 public:
  /// Every random generator made for this setup derives from `seed`.
  HybridSetup(const PlanningProblem& problem, const hybrid::ModelOptions& model, std::uint64_t seed);
  ~HybridSetup();

  ompl::control::SimpleSetup& simple_setup() { return *setup_; }
  const hybrid::Model& model() const { return *model_; }
  /// Number of start states (stable resting edges clear of obstacles).
  int start_count() const;
  /// Grasped start states offered to the search (antipodal grasps, or every grasp the
  /// arm can make on a start).
  int grasped_start_count() const { return grasped_starts_; }

  /// A seeded planner: RRT, KPIECE1, EST, PDST or SST, stopping at its first exact
  /// solution. Throws InputError(kInvalidData) for another name.
  ompl::base::PlannerPtr MakePlanner(const std::string& name, std::uint64_t seed);

  hybrid::State ToModel(const ompl::base::State* s) const;
  void FromModel(const hybrid::State& m, ompl::base::State* s) const;

  /// The plan skeleton: object, gripper, friction, task, planner name, seed.
  Plan BlankPlan(const std::string& planner, std::uint64_t seed) const;

  /// Replays a solution path through the model (simplified if asked), records it
  /// densely and finishes it (quasistatic::FinishPlan: reversed for a place, verified,
  /// checked for collisions) into plan.steps/waypoints. Throws InternalError when the
  /// path does not replay or the finished plan is refused: the model certified it.
  void ToPlan(const ompl::control::PathControl& path, bool simplify, Plan* plan, OmplPlanInfo* info) const;

 private:
  std::unique_ptr<hybrid::Model> model_;
  std::unique_ptr<ompl::control::SimpleSetup> setup_;
  std::uint64_t seed_;
  int starts_ = 0;
  int grasped_starts_ = 0;
};

}  // namespace tippick::omplx
