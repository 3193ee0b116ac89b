// The hybrid quasistatic model of the OMPL search (see hybrid_model.h and
// docs/planner.md). Equilibrium criteria are the analytic planner's, so both planners
// certify the same way:
//   resting (no grasp): the ground alone;
//   tipping, and at a regrasp's landing: ground + ONE finger with friction (the arm
//            may press the object onto the ground; the fingers never squeeze it);
//   during a regrasp: ground + the finger that stays, with friction;
//   lifted:  the finger under the object with friction, its normal within a fraction
//            of its friction cone from the vertical, the other finger frictionless;
//            with GripperSpec::max_grip_force, the gentlest distribution with both
//            fingers' friction within it.
// With an arm (the paper's direct-drive arm, kinematics/dd_arm.h) every grasped state
// must also be one the arm can hold: finger 1 on the circle of radius link_a about
// the motor axis, both joints in range; and the operations become the arm's own
// motions: tips only about the axis, regrasps only about finger 1 (motor 2 alone),
// the lift along finger 1's circle (motor 1 alone).

#include "planning/hybrid_impl.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "tippick/errors.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/equilibrium.h"
#include "planning/grasp_geometry.h"
#include "planning/quasistatic.h"
#include "planning/standoff.h"
#include "planning/start_edges.h"
#include "planning/timing.h"

namespace tippick::hybrid {

using namespace quasistatic;  // NOLINT: the shared tolerances and angle helpers

const char* ToString(Action action) {
  switch (action) {
    case Action::kApproach: return "approach";
    case Action::kTip: return "tip";
    case Action::kRegraspAbout1: return "regrasp about finger 1";
    case Action::kRegraspAbout2: return "regrasp about finger 2";
    case Action::kLift: return "lift";
  }
  return "?";
}


Model::Model(const PlanningProblem& problem, const ModelOptions& options) {
  ValidateProblem(problem);
  if (problem.arm && !problem.arm->p_JF1_E.isZero()) {
    ThrowInvalidData("planning with an arm needs finger1_offset [0, 0] (finger 1 at the pin J)");
  }
  impl_ = std::make_unique<Impl>(problem, options);
}

Model::~Model() = default;

const PlanningProblem& Model::problem() const { return impl_->problem; }
const ModelOptions& Model::options() const { return impl_->options; }
int Model::vertex_count() const { return impl_->n; }
double Model::perimeter() const { return impl_->perimeter; }
Vec3 Model::Pose(const State& s) const { return impl_->Pose(s); }
bool Model::IsValid(const State& s) const { return impl_->IsValid(s); }

std::vector<State> Model::StartStates() const {
  const Impl& m = *impl_;
  std::vector<State> out;
  for (const RestingEdge& e : StartEdges(m.problem, m.world)) {
    // Hull edge i -> j on the ground (the object above it, so i is its left end),
    // the CoM at start_x.
    State s;
    s.theta = -Angle(m.poly.vertex(e.end_vertex) - m.poly.vertex(e.index));
    s.pivot = e.index;
    s.grasp = kNoGrasp;
    const Vec2 com = Rotate(s.theta, m.com_B - m.poly.vertex(e.index));
    s.x = m.problem.scene.start_x - com.x();
    out.push_back(s);
  }
  return out;
}

std::vector<State> Model::GraspedStartStates(const std::vector<State>& starts) const {
  const Impl& m = *impl_;
  std::vector<State> out;
  if (m.arm) {
    // The arm cannot take the antipodal grasps (finger 1 is bound to its circle):
    // every grasp it can make on the start instead.
    for (const State& start : starts) {
      for (const Impl::ArmSpot& spot : m.ArmSpots(start)) {
        State s = start;
        s.u = spot.u < m.perimeter ? spot.u : 0.0;
        s.pivot = spot.pivot;
        s.x = spot.x;
        const Impl::BoundaryPoint f1 = m.AtArc(s.u);
        const int modes = std::min(kMaxModes, static_cast<int>(m.Circle(f1.p_B, f1.s).size()));
        for (s.grasp = 0; s.grasp < modes; ++s.grasp) {
          if (m.Approached(s, nullptr)) out.push_back(s);
        }
      }
    }
    return out;
  }
  const std::vector<AntipodalPair> pairs = FindAntipodalPairs(m.poly, m.problem.gripper.delta, m.problem.mu_finger);
  for (const State& start : starts) {
    for (const AntipodalPair& pair : pairs) {
      for (int assign = 0; assign < 2; ++assign) {
        const Vec2 p1 = assign == 0 ? pair.point_a : pair.point_b;
        const Vec2 p2 = assign == 0 ? pair.point_b : pair.point_a;
        const int e1 = assign == 0 ? pair.edge_a : pair.edge_b;
        State s = start;
        s.u = m.cumulative[static_cast<std::size_t>(e1)] + (p1 - m.poly.vertex(e1)).norm();
        const Impl::BoundaryPoint f1 = m.AtArc(s.u);
        const std::vector<Impl::BoundaryPoint> modes = m.Circle(f1.p_B, f1.s);
        s.grasp = kBroken;
        for (std::size_t k = 0; k < modes.size() && k < static_cast<std::size_t>(kMaxModes); ++k) {
          if ((modes[k].p_B - p2).norm() < 1e-8) s.grasp = static_cast<int>(k);
        }
        if (s.grasp != kBroken && m.Approached(s, nullptr)) out.push_back(s);
      }
    }
  }
  return out;
}

bool Model::LiftHolds(const State& s, double cone_fraction) const {
  if (s.grasp >= kMaxModes || IsLifted(s)) return false;
  const std::optional<Impl::Fingers> f = impl_->FingersOf(s);
  if (!f) return false;
  State up = s;
  up.pivot += vertex_count();
  return impl_->LiftMargin(*f, Pose(up), cone_fraction) >= -kMarginTol;
}

bool Model::RecordApproach(const State& s, Trace* trace) const { return impl_->Approached(s, trace); }

double Model::GoalDistance(const State& s) const {
  if (IsLifted(s)) return 0.0;
  const std::optional<Impl::Fingers> f = impl_->FingersOf(s);
  if (!f) return 1.0 + kPi;
  const Vec3 pose = Pose(s);
  return std::min(impl_->Tilt(f->f1, pose), impl_->Tilt(f->f2, pose));
}

State Model::Apply(const State& s, const Control& c, Trace* trace) const {
  switch (c.action) {
    case Action::kApproach: return impl_->Approach(s, c, trace);
    case Action::kTip: return impl_->Tip(s, c, trace);
    case Action::kRegraspAbout1: return impl_->Regrasp(s, c, true, trace);
    case Action::kRegraspAbout2: return impl_->Regrasp(s, c, false, trace);
    case Action::kLift: return impl_->Lift(s, trace);
  }
  return Broken(s);
}

}  // namespace tippick::hybrid
