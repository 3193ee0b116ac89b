// The analytic planner: the paper's picking procedure (analytic_procedure.h) run from
// every start edge, both tipping directions, each antipodal grasp at the gripper's
// delta, under criteria from the strictest down, keeping the Preferred plan that
// passes the finish pipeline (finish.h). The procedure is written for
// counter-clockwise tipping; clockwise tipping runs it on the mirror image of the
// object and mirrors the plan back.

#include "tippick/planning/analytic_planner.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "planning/analytic_procedure.h"
#include "planning/finish.h"
#include "planning/grasp_geometry.h"
#include "planning/number_text.h"
#include "planning/quasistatic.h"
#include "planning/roll_ahead.h"
#include "planning/start_edges.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/planning/ompl_planner.h"
#include "tippick/planning/robustness.h"

namespace tippick {
namespace analytic {
namespace {

using namespace quasistatic;  // NOLINT: the shared tolerances and angle helpers

std::string Num(double v) { return NumberText(v, 4); }

// --- mirror images, for clockwise tipping -----------------------------------------

// Mirror x -> -x of a polygon, listed CCW again with vertex 0 kept first:
// mirrored vertex k is original vertex (n - k) % n.
int MirrorVertex(int k, int n) { return (n - k) % n; }
// Mirrored edge k runs from original vertex n-k to n-k-1: original edge (n - k - 1) mod n.
int MirrorEdge(int k, int n) { return ((n - k - 1) % n + n) % n; }
Vec2 MirrorX(const Vec2& p) { return Vec2(-p.x(), p.y()); }

std::vector<Vec2> MirrorPolygon(const std::vector<Vec2>& v) {
  const int n = static_cast<int>(v.size());
  std::vector<Vec2> out;
  for (int k = 0; k < n; ++k) out.push_back(MirrorX(v[static_cast<std::size_t>(MirrorVertex(k, n))]));
  return out;
}

// Maps a plan of the mirrored object back to the original (both maps are involutions).
void MirrorPlanBack(std::vector<PlanStep>& steps, std::vector<Waypoint>& waypoints, int n) {
  for (PlanStep& s : steps) {
    if (s.kind == StepKind::kTip) {
      s.pivot = MirrorVertex(s.pivot, n);
      s.pole = MirrorX(s.pole);
      s.direction = s.direction == TurnDirection::kCcw ? TurnDirection::kCw : TurnDirection::kCcw;
      s.type = s.type == TipType::kI ? TipType::kII : TipType::kI;
    } else if (s.kind == StepKind::kRegrasp) {
      s.from_edge = MirrorEdge(s.from_edge, n);
      s.to_edge = MirrorEdge(s.to_edge, n);
    }
  }
  for (Waypoint& w : waypoints) {
    w.object_pose = Vec3(-w.object_pose.x(), w.object_pose.y(), -w.object_pose.z());
    for (Vec2& f : w.fingers) f = MirrorX(f);
    for (PlanContact& c : w.contacts) {
      c.point = MirrorX(c.point);
      c.normal = MirrorX(c.normal);
    }
  }
}

struct Attempt {
  std::vector<PlanStep> steps;
  std::vector<Waypoint> waypoints;
  double antipodal_margin = 0.0;
  int regrasps = 0;
  Criteria criteria;
  double friction_share = 0.0;  ///< GroundFrictionShare of the plan
  double grip_force = 0.0;      ///< GripForceNeeded of the plan, N (priced only where it decides)
};

// Needs no more of the ground's friction than quasistatic::kGroundFrictionShare.
bool FrictionRobust(const Attempt& a) { return a.friction_share <= kGroundFrictionShare; }

// The antipodal pair as found, and for two facing parallel edges the same pair slid
// along them (it stays antipodal): where the fingers sit along the faces decides the
// moment arm a finger has about the pivot, so several places are worth trying.
std::vector<std::pair<Finger, Finger>> GraspVariants(const Polygon& poly, const AntipodalPair& pair) {
  std::vector<std::pair<Finger, Finger>> out{{Finger{pair.point_a, pair.edge_a}, Finger{pair.point_b, pair.edge_b}}};
  const Vec2 da = poly.EdgeDirection(pair.edge_a), db = poly.EdgeDirection(pair.edge_b);
  if (std::abs(da.x() * db.y() - da.y() * db.x()) > kRoundoff || da.dot(db) > 0) return out;
  const double la = poly.EdgeLength(pair.edge_a), lb = poly.EdgeLength(pair.edge_b);
  const double ta = (pair.point_a - poly.vertex(pair.edge_a)).dot(da);
  const double tb = (pair.point_b - poly.vertex(pair.edge_b)).dot(db);
  const double ia = ContactInset(la), ib = ContactInset(lb);
  // Sliding by s along da moves point a to ta + s and point b to tb - s.
  const double s_min = std::max(ia - ta, tb - (lb - ib));
  const double s_max = std::min(la - ia - ta, tb - ib);
  if (!(s_max - s_min > 1e-6)) return out;
  for (const double f : {0.1, 0.9, 0.3, 0.7}) {
    const double s = s_min + f * (s_max - s_min);
    out.push_back({Finger{pair.point_a + s * da, pair.edge_a}, Finger{pair.point_b + s * da, pair.edge_b}});
  }
  return out;
}

// Between the two directions: squeeze-free first, then the lift deeper in the friction
// cone, then a plan that leaves the ground's friction a margin (FrictionRobust), or
// failing that the one that needs less of it, then the antipodal pair's margin, then
// fewer regrasps.
bool Preferred(const Attempt& a, const Attempt& b) {
  if (a.criteria.squeeze_free != b.criteria.squeeze_free) return a.criteria.squeeze_free;
  if (std::abs(a.criteria.lift_tilt - b.criteria.lift_tilt) > kRoundoff) {
    return a.criteria.lift_tilt < b.criteria.lift_tilt;
  }
  if (FrictionRobust(a) != FrictionRobust(b)) return FrictionRobust(a);
  if (!FrictionRobust(a) && std::abs(a.friction_share - b.friction_share) > 1e-6) {
    return a.friction_share < b.friction_share;
  }
  if (std::abs(a.antipodal_margin - b.antipodal_margin) > kRoundoff) return a.antipodal_margin > b.antipodal_margin;
  return a.regrasps < b.regrasps;
}

// Could a run with these criteria from a pair of this margin give an attempt that is
// Preferred over `best`? Preferred looks at the criteria, then the friction share,
// then the margin, and only then at the regrasps, fewer being better; so the answer is
// Preferred for the same criteria and margin with no need of friction and no regrasps
// at all. When it is no, every attempt of the run loses to `best` whatever the run
// does.
bool CouldBePreferred(const Criteria& criteria, double margin, const Attempt& best) {
  Attempt fewest_regrasps;
  fewest_regrasps.criteria = criteria;
  fewest_regrasps.antipodal_margin = margin;
  fewest_regrasps.regrasps = 0;
  fewest_regrasps.friction_share = 0.0;
  return Preferred(fewest_regrasps, best);
}

// Which equilibrium criteria a search uses (docs/planner.md): the squeeze-free ones,
// or the paper's own model.
enum class Model { kSqueezeFree, kPaper };

// The runs of one pass (one set of criteria) in one direction, as they come in.
// Within a pass the first attempt wins if it leaves the ground's friction its margin.
// If it does not, every attempt of the pass is made, and the one within the margin
// that needs the least grip force between the fingers wins (the grasps higher up a
// face need less friction to tip and more force to lift: docs/planner.md), or with
// none within it, the one that needs the least friction.
struct Pass {
  std::optional<Attempt> hungry, robust;
};

// The reasons of the failed runs of a direction: the first failure, and the first
// collision, since an obstacle in the way is what a user most needs to hear about.
struct Reasons {
  std::string first;
  bool collision = false;

  void Add(const RunFailure& failure, const Finger& a, const Finger& b) {
    const std::string why =
        failure.reason + " (edges " + std::to_string(a.edge) + " and " + std::to_string(b.edge) + ")";
    if (first.empty()) {
      first = why;
    } else if (failure.collision && !collision) {
      first += "; also " + why;
    }
    collision = collision || failure.collision;
  }
};

/// The search of one planning problem.
class Search {
 public:
  Search(const PlanningProblem& problem, const AnalyticPlannerOptions& options)
      : problem_(problem), options_(options), poly_(problem.object.polygon), n_(poly_.size()),
        world_(problem.scene), plan_(PlanSkeleton(problem, PlannerName{}.ToString(), 0)),
        pairs_(FindAntipodalPairs(poly_, problem.gripper.delta, problem.mu_finger)) {}

  Plan Run(AnalyticPlanInfo* info);

 private:
  bool SearchStart(const RestingEdge& rest, const AnalyticPlannerOptions& opts, Model model, std::string* why);
  Setup SetupFor(bool cw, const AnalyticPlannerOptions& opts);
  std::optional<Attempt> RunDirection(const Setup& setup, Model model, const std::vector<AntipodalPair>& pairs,
                                      int rest_i, int rest_j, const Attempt* to_beat, Plan* candidate,
                                      std::string* reason);
  std::optional<Attempt> TryGrasp(const Setup& setup, const Vec3& start, int rest_i, const Finger& a, const Finger& b,
                                  const Criteria& criteria, double margin, Pass* pass, Reasons* reasons,
                                  Plan* candidate);
  std::optional<RunFailure> Accept(const Setup& setup, Attempt& attempt, Plan* candidate) const;

  const PlanningProblem& problem_;
  const AnalyticPlannerOptions& options_;
  const Polygon& poly_;
  const int n_;
  const CollisionWorld world_;
  Plan plan_;
  // The pairs of the object and, once clockwise tipping is tried, of its mirror image:
  // the same for every start, so found once.
  const std::vector<AntipodalPair> pairs_;
  std::optional<Polygon> mirrored_;
  std::optional<std::vector<AntipodalPair>> mirrored_pairs_;
  std::optional<Attempt> best_;
};

Plan Search::Run(AnalyticPlanInfo* info) {
  std::vector<RestingEdge> starts = StartEdges(problem_, world_);
  std::string reasons;
  if (pairs_.empty()) {
    starts.clear();  // the same answer from every start
    reasons = "no antipodal contact pair at delta = " + Num(problem_.gripper.delta) + " m with finger friction " +
              Num(problem_.mu_finger);
  }
  // Squeeze-free, start by start (the object's bottom first). The idle finger's
  // standoff is preferred, not required: where no squeeze-free plan from a start stands
  // it off (the hexagonal prisms of tests/data), one with both fingers on the object
  // while it tips is tried from that start before the next start.
  AnalyticPlannerOptions touching = options_;
  touching.tip_clearance = 0.0;
  for (const RestingEdge& rest : starts) {
    std::string rest_reasons, unused;
    if (SearchStart(rest, options_, Model::kSqueezeFree, &rest_reasons)) break;
    if (options_.tip_clearance > 0 && SearchStart(rest, touching, Model::kSqueezeFree, &unused)) break;
    reasons += std::string(reasons.empty() ? "" : " | ") + "resting on edge " + std::to_string(rest.index) +
               ": " + rest_reasons;
  }
  // Only then, and only when allowed, the paper's model, which may rest on squeezing.
  if (!best_ && options_.allow_squeeze) {
    for (const RestingEdge& rest : starts) {
      std::string unused;
      if (SearchStart(rest, options_, Model::kPaper, &unused)) break;
    }
  }
  if (info != nullptr && best_) {
    *info = AnalyticPlanInfo{best_->criteria.squeeze_free, best_->criteria.lift_tilt, best_->antipodal_margin,
                             best_->regrasps};
  }
  if (!best_) {
    plan_.status = PlanStatus::kInfeasible;
    plan_.reason = reasons;
    plan_.steps.clear();
    plan_.waypoints.clear();
  }
  return plan_;
}

// The object, or its mirror image for clockwise tipping, as a run sees it.
Setup Search::SetupFor(bool cw, const AnalyticPlannerOptions& opts) {
  if (cw && !mirrored_) mirrored_.emplace(MirrorPolygon(poly_.vertices()));
  const PlanningProblem& p = problem_;
  return Setup{cw ? *mirrored_ : poly_,       cw ? MirrorX(p.object.com) : p.object.com,
               p.object.mass,                 p.gravity,
               p.gripper.delta,               p.gripper.finger_radius,
               p.mu_ground,                   p.mu_finger,
               p.gripper.max_grip_force,      p.gripper.hold_stiffness,
               opts,                          p.gripper_body,
               cw,                            world_.obstacle_count() > 0};
}

// Both tipping directions from one start, with these options and criteria; keeps the
// Preferred attempt in best_ (and its plan in plan_). False when none succeeds, with
// the reasons in `why`.
bool Search::SearchStart(const RestingEdge& rest, const AnalyticPlannerOptions& opts, Model model,
                         std::string* why) {
  bool found = false;
  for (const bool cw : {false, true}) {
    if ((cw && !opts.try_cw) || (!cw && !opts.try_ccw)) continue;
    const Setup setup = SetupFor(cw, opts);
    // The mirrored hull edge i -> j runs from mirror(j) to mirror(i).
    const int rest_i = cw ? MirrorVertex(rest.end_vertex, n_) : rest.index;
    const int rest_j = cw ? MirrorVertex(rest.index, n_) : rest.end_vertex;
    if (cw && !mirrored_pairs_) mirrored_pairs_ = FindAntipodalPairs(setup.polygon, setup.delta, setup.mu_finger);
    Plan candidate = plan_;
    std::string reason;
    const std::optional<Attempt> attempt = RunDirection(setup, model, cw ? *mirrored_pairs_ : pairs_, rest_i, rest_j,
                                                        best_ ? &*best_ : nullptr, &candidate, &reason);
    if (!attempt) {
      *why += std::string(why->empty() ? "" : "; ") + (cw ? "cw: " : "ccw: ") + reason;
      continue;
    }
    if (!best_ || Preferred(*attempt, *best_)) {
      best_ = attempt;
      plan_.steps = candidate.steps;
      plan_.waypoints = candidate.waypoints;
    }
    found = true;
  }
  return found;
}

// A finished run, judged in the real (unmirrored) world: the finish pipeline. On
// success `candidate` holds the finished plan and `attempt` is back in the real world.
std::optional<RunFailure> Search::Accept(const Setup& setup, Attempt& attempt, Plan* candidate) const {
  if (setup.mirrored) MirrorPlanBack(attempt.steps, attempt.waypoints, n_);
  const FinishResult finished = FinishPlan(problem_, world_, attempt.steps, attempt.waypoints, candidate);
  attempt.steps = candidate->steps;
  attempt.waypoints = candidate->waypoints;
  switch (finished.failure) {
    case FinishFailure::kNone: return std::nullopt;
    case FinishFailure::kVerification: return RunFailure{"plan failed verification: " + finished.message, false};
    case FinishFailure::kCollision: return RunFailure{finished.message, true};
  }
  return std::nullopt;
}

// Runs the CCW procedure on one (possibly mirrored) object; the first success in
// antipodal-margin order, or the reasons of the failures. `pairs` are the object's
// antipodal pairs, found once per polygon by the caller.
//
// `to_beat`, when given, is the plan the other direction found from the same start;
// the caller keeps an attempt of this direction only if it is Preferred over that
// plan, and then uses neither this direction's failure reasons nor a losing attempt.
// So a run that cannot give a Preferred attempt (CouldBePreferred) is skipped: were
// it the first to succeed, its attempt would be dropped, and so would the attempt of
// any later run, the first success ending the search. The search then finds the same
// first Preferred attempt, or none, as without skipping; only `reason` differs, and it
// goes unused.
std::optional<Attempt> Search::RunDirection(const Setup& setup, Model model, const std::vector<AntipodalPair>& pairs,
                                            int rest_i, int rest_j, const Attempt* to_beat, Plan* candidate,
                                            std::string* reason) {
  const double start_x = setup.mirrored ? -problem_.scene.start_x : problem_.scene.start_x;
  const Vec3 start = RestingPose(setup.polygon, setup.com_B, rest_i, rest_j, start_x);
  if (pairs.empty()) {
    *reason = "no antipodal contact pair at delta = " + Num(setup.delta) + " m with finger friction " +
              Num(setup.mu_finger);
    return std::nullopt;
  }
  // Lift first with finger 1's normal well inside its friction cone (half the cone's
  // angle), so the held object does not depend on the last bit of friction; only if
  // no grasp manages that, anywhere in the cone. The paper's own model (Lemma 1),
  // searched on its own (Model::kPaper): both fingers with friction, which may rely on
  // the fingers squeezing the object; such plans are marked as not squeeze-free.
  const double alpha = std::atan(setup.mu_finger);
  Reasons reasons;
  RollAhead roll(setup, start, rest_i, rest_j);
  // The extra passes and the slid variants are tried for the best few pairs only, so a
  // polygon with many pairs (a finely faceted outline) costs what one pass costs.
  constexpr std::size_t kPairsForExtras = 4;
  for (const Criteria criteria : {Criteria{0.5 * alpha, true}, Criteria{alpha, true}, Criteria{alpha, false}}) {
    if (criteria.squeeze_free != (model == Model::kSqueezeFree)) continue;
    const bool full_pass = criteria.squeeze_free && criteria.lift_tilt == alpha;
    Pass pass;
    for (std::size_t rank = 0; rank < pairs.size(); ++rank) {
      if (!full_pass && rank >= kPairsForExtras) break;
      const AntipodalPair& pair = pairs[rank];
      if (to_beat != nullptr && !CouldBePreferred(criteria, pair.margin, *to_beat)) continue;
      std::vector<std::pair<Finger, Finger>> grasps = GraspVariants(setup.polygon, pair);
      if (rank >= kPairsForExtras) grasps.resize(1);
      for (const std::pair<Finger, Finger>& grasp : grasps) {
        for (int assign = 0; assign < 2; ++assign) {
          const Finger& a = assign == 0 ? grasp.first : grasp.second;
          const Finger& b = assign == 0 ? grasp.second : grasp.first;
          // A run known to fail is skipped once its failure could not change the reason
          // reported (the first failure and the first collision are in) or no reason is
          // reported at all (`to_beat`).
          const bool reason_settled = to_beat != nullptr || (!reasons.first.empty() && reasons.collision);
          if (reason_settled && roll.FingerOneGroundedBeforeCone(a, criteria.lift_tilt)) continue;
          std::optional<Attempt> first =
              TryGrasp(setup, start, rest_i, a, b, criteria, pair.margin, &pass, &reasons, candidate);
          if (first) return first;
        }
      }
    }
    // The pass is over; a later pass runs only when this one found nothing.
    if (pass.robust) return pass.robust;
    if (pass.hungry) return pass.hungry;
  }
  *reason = reasons.first;
  return std::nullopt;
}

// One run from grasp (a, b). Returns the attempt when it is the first of its pass and
// needs no more than its share of the ground's friction (the pass is then won);
// otherwise keeps a success in `pass` or the failure in `reasons`.
std::optional<Attempt> Search::TryGrasp(const Setup& setup, const Vec3& start, int rest_i, const Finger& a,
                                        const Finger& b, const Criteria& criteria, double margin, Pass* pass,
                                        Reasons* reasons, Plan* candidate) {
  ProcedureRun run = RunProcedure(setup, start, rest_i, a, b, criteria);
  std::optional<RunFailure> failure = run.failure;
  if (!failure) {
    Attempt attempt{std::move(run.steps), std::move(run.waypoints), margin, run.regrasps, criteria};
    failure = Accept(setup, attempt, candidate);
    if (!failure) {
      const Vec2& com = problem_.object.com;  // the attempt is in the real world now
      attempt.friction_share = GroundFrictionShare(attempt.waypoints, com, setup.mass, setup.gravity);
      if (!FrictionRobust(attempt)) {
        if (!pass->hungry || attempt.friction_share < pass->hungry->friction_share) pass->hungry = std::move(attempt);
        return std::nullopt;
      }
      if (!pass->hungry && !pass->robust) return attempt;  // the first attempt of the pass
      attempt.grip_force = GripForceNeeded(attempt.waypoints, com, setup.mass, setup.gravity);
      if (!pass->robust || attempt.grip_force < pass->robust->grip_force - 1e-9) pass->robust = std::move(attempt);
      return std::nullopt;
    }
  }
  reasons->Add(*failure, a, b);
  return std::nullopt;
}

}  // namespace
}  // namespace analytic

Plan PlanAnalytic(const PlanningProblem& problem, const AnalyticPlannerOptions& options,
                  AnalyticPlanInfo* info) {
  const auto clock_start = std::chrono::steady_clock::now();
  ValidateProblem(problem);
  Plan plan = analytic::Search(problem, options).Run(info);
  plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return plan;
}

}  // namespace tippick
