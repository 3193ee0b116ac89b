// The hybrid model's recording: waypoints, and the idle finger standing off while tipping.

#include "planning/hybrid_impl.h"

#include <algorithm>
#include <cmath>

#include "planning/certify.h"
#include "planning/grasp_geometry.h"
#include "planning/quasistatic.h"
#include "planning/recorder.h"
#include "planning/standoff.h"
#include "planning/timing.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/equilibrium.h"

namespace tippick::hybrid {

using namespace quasistatic;  // NOLINT: the shared tolerances and angle helpers

void Model::Impl::AddStep(Trace* trace, const PlanStep& step) const {
  if (trace) trace->steps.push_back(step);
}

void Model::Impl::Record(Trace* trace, const Vec3& pose, const Fingers& f, const Vec2& f1_W, const Vec2& f2_W, Phase phase,
            double margin) const {
  if (!trace) return;
  const bool on1 = phase != Phase::kOnlyFinger2 && phase != Phase::kResting;
  const bool on2 = phase != Phase::kOnlyFinger1 && phase != Phase::kResting;
  const std::array<std::optional<Vec2>, 2> normals{
      on1 ? std::optional<Vec2>(FingerContact(f.f1, pose, problem.mu_finger).n_W) : std::nullopt,
      on2 ? std::optional<Vec2>(FingerContact(f.f2, pose, problem.mu_finger).n_W) : std::nullopt};
  trace->Record(pose, {f1_W, f2_W}, normals,
                phase != Phase::kLifted ? GroundContacts(VerticesW(pose)) : std::vector<Contact>{}, problem.mu_finger);
  trace->min_margin = std::min(trace->min_margin, margin);
}

void Model::Impl::RecordAt(Trace* trace, const State& s, const Fingers& f, Phase phase, double margin) const {
  if (!trace) return;
  const Vec3 pose = Pose(s);
  Record(trace, pose, f, ToWorld(pose, f.f1.p_B), ToWorld(pose, f.f2.p_B), phase, margin);
}

double Model::Impl::HolderMargin(const Fingers& f, int i, const Vec3& pose) const {
  const BoundaryPoint& b = i == 0 ? f.f1 : f.f2;
  if (!AboveGround(ToWorld(pose, b.p_B))) return -INFINITY;
  return WithOneFinger(GroundContacts(VerticesW(pose)), b, pose);
}

bool Model::Impl::StandoffClear(const State& s, const Vec3& pose, const Fingers& f, int holder, double turn) const {
  std::array<Vec2, 2> w{ToWorld(pose, f.f1.p_B), ToWorld(pose, f.f2.p_B)};
  const std::size_t idle = holder == 0 ? 1 : 0;
  w[idle] = IdleAt(w[static_cast<std::size_t>(holder)], w[idle], turn);
  if (!AboveGround(w[idle])) return false;
  if (arm && !ArmTakes(Base(s), w[0], w[1])) return false;
  return !Collides(pose, w[0], w[1], false);
}

void Model::Impl::RecordTip(Trace* trace, const Vec3& pose, const Fingers& f, double margin) const {
  std::array<Vec2, 2> w{ToWorld(pose, f.f1.p_B), ToWorld(pose, f.f2.p_B)};
  if (!trace->IdleStandsOff()) {
    Record(trace, pose, f, w[0], w[1], Phase::kBoth, margin);
    return;
  }
  w = StandingOff(w, trace->holder, trace->turn);
  Record(trace, pose, f, w[0], w[1], trace->holder == 0 ? Phase::kOnlyFinger1 : Phase::kOnlyFinger2, margin);
}

void Model::Impl::TurnIdle(Trace* trace, const Vec3& pose, const Fingers& f, double to) const {
  const double margin = HolderMargin(f, trace->holder, pose);
  trace->TurnIdle(to, problem.gripper.delta, options.max_travel, [&] { RecordTip(trace, pose, f, margin); });
}

Model::Impl::StandoffTurns Model::Impl::StandoffTurnsOf(const Fingers& f) const {
  StandoffTurns turns;
  if (!(options.tip_clearance > 0)) return turns;
  for (int holder = 0; holder < 2; ++holder) {
    const BoundaryPoint& h = holder == 0 ? f.f1 : f.f2;
    const BoundaryPoint& idle = holder == 0 ? f.f2 : f.f1;
    turns[static_cast<std::size_t>(holder)] =
        IdleTurn(poly, Vec3::Zero(), h.p_B, idle.p_B, idle.edge, problem.gripper.delta,
                 options.tip_clearance, -INFINITY);
  }
  return turns;
}

void Model::Impl::StandOff(Trace* trace, const State& s, const State& next, const Fingers& f, const StandoffTurns& turns) const {
  if (!(options.tip_clearance > 0) || trace->holder >= 0) return;
  const Vec3 pose = Pose(s), next_pose = Pose(next);
  const double m0 = std::min(HolderMargin(f, 0, pose), HolderMargin(f, 0, next_pose));
  const double m1 = std::min(HolderMargin(f, 1, pose), HolderMargin(f, 1, next_pose));
  const std::optional<int> chosen = StandoffHolder(m0, m1);
  if (!chosen) return;
  const int holder = *chosen;
  const std::optional<double>& turn = turns[static_cast<std::size_t>(holder)];
  if (!turn) return;
  const int steps = TurnWaypoints(0.0, *turn, problem.gripper.delta, options.max_travel);
  for (int k = 1; k <= steps; ++k) {
    if (!StandoffClear(s, pose, f, holder, *turn * k / steps)) return;
  }
  if (!StandoffClear(next, next_pose, f, holder, *turn)) return;
  trace->holder = holder;
  trace->turn = 0.0;
  TurnIdle(trace, pose, f, *turn);
}

void Model::Impl::StandBack(Trace* trace, const Vec3& pose, const Fingers& f) const {
  if (trace->holder < 0) return;
  TurnIdle(trace, pose, f, 0.0);
  trace->holder = -1;
}

State Model::Impl::HandOver(Trace* trace, const State& cur, double turn, const Fingers& f) const {
  const int before = trace->holder;
  const int after = 1 - before;
  const auto at = [&](double t) {
    State s = cur;
    s.theta = cur.theta + t;
    return s;
  };
  if (HolderMargin(f, after, Pose(cur)) < -kMarginTol) {
    const auto old_holds = [&](double t) {
      return HolderMargin(f, before, Pose(at(t))) > 0 && StandoffClear(at(t), Pose(at(t)), f, before, trace->turn);
    };
    const auto new_holds = [&](double t) { return HolderMargin(f, after, Pose(at(t))) > 0; };
    if (const std::optional<Handover> h = FindHandover(old_holds, new_holds, turn)) {
      const State switch_off = at(h->off), switch_on = at(h->on);
      RecordTip(trace, Pose(switch_off), f, HolderMargin(f, before, Pose(switch_off)));
      StandBack(trace, Pose(switch_off), f);
      if (h->on != h->off) RecordTip(trace, Pose(switch_on), f, HolderMargin(f, after, Pose(switch_on)));
      return switch_on;
    }
  }
  StandBack(trace, Pose(cur), f);
  return cur;
}

bool Model::Impl::StandoffHolds(const Trace& trace, const State& next, const Fingers& f) const {
  if (trace.holder < 0) return true;
  const Vec3 pose = Pose(next);
  return HolderMargin(f, trace.holder, pose) >= -kMarginTol &&
         StandoffClear(next, pose, f, trace.holder, trace.turn);
}

}  // namespace tippick::hybrid
