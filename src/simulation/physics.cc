#include "tippick/simulation/physics.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "simulation/finger_paths.h"
#include "tippick/errors.h"
#include "tippick/geometry/polygon.h"

namespace tippick {
namespace {

// A rigid planar transform: p -> R(theta) p + t.
struct Pose2 {
  Vec2 t = Vec2::Zero();
  double theta = 0;
  Vec2 Apply(const Vec2& p) const { return Rotate(theta, p) + t; }
  Pose2 Inverse() const { return {-Rotate(-theta, t), -theta}; }
};

Pose2 PoseOf(const Vec3& p) { return {p.head<2>(), p.z()}; }

// Largest distance between where two poses put the object's hull vertices.
double HullDistance(const std::vector<Vec2>& hull, const Pose2& a, const Pose2& b) {
  double worst = 0;
  for (const Vec2& v : hull) worst = std::max(worst, (a.Apply(v) - b.Apply(v)).norm());
  return worst;
}

// Polygon vertices that waypoint w has on the ground.
std::vector<int> GroundVertices(const Plan& plan, const Waypoint& w) {
  std::vector<int> out;
  const Pose2 inv = PoseOf(w.object_pose).Inverse();
  for (const PlanContact& c : w.contacts) {
    if (c.with != Body::kGround) continue;
    const Vec2 p_B = inv.Apply(c.point);
    int best = -1;
    double best_d = 1e-4;
    for (std::size_t v = 0; v < plan.polygon.size(); ++v) {
      const double d = (plan.polygon[v] - p_B).norm();
      if (d < best_d) { best_d = d; best = static_cast<int>(v); }
    }
    if (best >= 0) out.push_back(best);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The plan as a function of plan time: segment lookup and linear interpolation.
class PlanTrack {
 public:
  PlanTrack(const Plan& plan, std::vector<std::array<Vec2, 2>> centres)
      : plan_(plan), centres_(std::move(centres)), turn_(plan.waypoints.size(), {0.0, 0.0}) {
    for (const Waypoint& w : plan.waypoints) ground_.push_back(GroundVertices(plan, w));
  }
  double start() const { return plan_.waypoints.front().t; }
  double end() const { return plan_.waypoints.back().t; }

  // Moves the segment cursor to plan time tau (monotone in tau).
  void Seek(double tau) {
    const std::size_t last = plan_.waypoints.size() - 1;
    while (k_ + 1 < last && plan_.waypoints[k_ + 1].t <= tau) ++k_;
    if (last == 0) { u_ = 0; return; }
    const double t0 = plan_.waypoints[k_].t, t1 = plan_.waypoints[k_ + 1].t;
    u_ = t1 > t0 ? std::clamp((tau - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
  }
  std::size_t next() const { return std::min(k_ + 1, plan_.waypoints.size() - 1); }
  // The finger centres at the cursor, before any guard turn.
  std::array<Vec2, 2> Centres() const {
    return {Lerp(centres_[k_][0], centres_[next()][0]), Lerp(centres_[k_][1], centres_[next()][1])};
  }
  // The plan's point fingers at the cursor.
  std::array<Vec2, 2> PointFingers() const {
    const std::array<Vec2, 2>&a = plan_.waypoints[k_].fingers, &b = plan_.waypoints[next()].fingers;
    return {Lerp(a[0], b[0]), Lerp(a[1], b[1])};
  }
  // Centres c with the guard turns: finger 1 turned by its turn about finger 2, then
  // finger 2 by its own about where finger 1 is.
  std::array<Vec2, 2> Turned(std::array<Vec2, 2> c) const {
    for (std::size_t f = 0; f < 2; ++f) {
      const double turn = (1 - u_) * turn_[k_][f] + u_ * turn_[next()][f];
      if (turn != 0.0) c[f] = c[1 - f] + Rotate(turn, Vec2(c[f] - c[1 - f]));
    }
    return c;
  }
  // Waypoint index the cursor's segment starts at, and how far along it is.
  std::size_t index() const { return k_; }
  double along() const { return u_; }
  // A guarded landing at waypoint `land` turned finger i on by `turn` about the other.
  void TurnFingerFrom(int i, std::size_t land, double turn) {
    std::vector<double> turns(turn_.size(), 0.0);
    AddTurn(plan_, FingerBody(i), land, turn, turns);
    for (std::size_t k = 0; k < turns.size(); ++k) turn_[k][static_cast<std::size_t>(i)] += turns[k];
  }
  Pose2 ObjectPose() const {
    const Vec3 p = (1 - u_) * plan_.waypoints[k_].object_pose + u_ * plan_.waypoints[next()].object_pose;
    return PoseOf(p);
  }
  int step() const { return plan_.waypoints[next()].step; }
  // Vertices on the ground at both ends of the current segment.
  std::vector<int> Ground() const {
    std::vector<int> both;
    std::set_intersection(ground_[k_].begin(), ground_[k_].end(), ground_[next()].begin(),
                          ground_[next()].end(), std::back_inserter(both));
    return both;
  }
  bool Held() const { return ground_[k_].empty() && ground_[next()].empty(); }

 private:
  Vec2 Lerp(const Vec2& a, const Vec2& b) const { return (1 - u_) * a + u_ * b; }

  const Plan& plan_;
  std::vector<std::array<Vec2, 2>> centres_;
  std::vector<std::array<double, 2>> turn_;  // each finger's extra turn about the other per waypoint (guarded landings), rad
  std::vector<std::vector<int>> ground_;
  std::size_t k_ = 0;
  double u_ = 0;
};

std::string Mm(double metres) {
  std::ostringstream s;
  s.precision(3);
  s << metres * 1000 << " mm";
  return s.str();
}

std::string Seconds(double seconds) {
  std::ostringstream s;
  s.precision(6);
  s << seconds << " s";
  return s.str();
}

}  // namespace

const char* FailureReasonName(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone: return "none";
    case FailureReason::kSlidAtPivot: return "slid_at_pivot";
    case FailureReason::kDroppedInRegrasp: return "dropped_in_regrasp";
    case FailureReason::kSlippedOutOfGrasp: return "slipped_out_of_grasp";
    case FailureReason::kKnockedOver: return "knocked_over";
    case FailureReason::kFingersMissed: return "fingers_missed";
  }
  return "unknown";
}

namespace {

// The fingers' path of a replay: the guarded placement, then the centres.
std::vector<std::array<Vec2, 2>> ReplayCentres(const Plan& plan, const PhysicalPerturbation& perturbation,
                                               double finger_clearance) {
  if (plan.waypoints.empty()) return {};
  const GuardedPlacement placed = GuardedApproach(plan, perturbation.finger_offset);
  return FingerCentres(plan, placed.offset, finger_clearance, placed.turn);
}

// SceneOfPlan with the fingers' first centres already known.
SceneSpec SceneWithCentres(const Plan& plan, const PhysicalPerturbation& perturbation,
                           const std::array<Vec2, 2>& first) {
  if (plan.status != PlanStatus::kSolved || plan.waypoints.empty())
    ThrowInvalidData("simulation: the plan is not solved or has no waypoints");
  if (!(perturbation.mass_scale > 0) || !(perturbation.mu_ground_scale >= 0) || !(perturbation.force_sensing_scale > 0) ||
      !(perturbation.mu_finger_scale >= 0))
    ThrowInvalidData("simulation: mass and force-sensing scales must be positive, friction scales non-negative");
  SceneSpec spec;
  spec.object.polygon = plan.polygon;
  spec.object.com = plan.com + perturbation.com_offset;
  spec.object.mass = plan.mass * perturbation.mass_scale;
  spec.object.pose = plan.waypoints.front().object_pose;
  spec.mu_ground = plan.mu_ground * perturbation.mu_ground_scale;
  spec.mu_finger = plan.mu_finger * perturbation.mu_finger_scale;
  spec.finger_radius = plan.finger_radius;
  spec.fingers = {first[0], first[1]};
  spec.gravity = Vec2(0, -plan.gravity);
  return spec;
}

}  // namespace

double LowestVertexHeight(const std::vector<Vec2>& vertices, const Vec3& pose) {
  const Pose2 at = PoseOf(pose);
  double lowest = 1e300;
  for (const Vec2& v : vertices) lowest = std::min(lowest, at.Apply(v).y());
  return lowest;
}

bool PickLifted(const PhysicsScene& scene, const std::vector<Vec2>& polygon, double min_height) {
  const ContactReport contacts = scene.Contacts();
  return contacts.ground_contacts == 0 && contacts.finger_contacts[0] + contacts.finger_contacts[1] > 0 &&
         LowestVertexHeight(polygon, scene.ObjectPose()) >= min_height;
}

SceneSpec SceneOfPlan(const Plan& plan, const PhysicalPerturbation& perturbation, double finger_clearance) {
  const std::vector<std::array<Vec2, 2>> centres = ReplayCentres(plan, perturbation, finger_clearance);
  return SceneWithCentres(plan, perturbation, centres.empty() ? std::array<Vec2, 2>{} : centres.front());
}


namespace {

// What the fingers follow: at motion time tau (s, before time_scale; the replay pauses
// it while a guard waits) the plan time and the finger centres before guard turns.
class Motion {
 public:
  virtual ~Motion() = default;
  virtual double duration() const = 0;
  // Moves the track's cursor to the plan time at tau and gives the centres there.
  virtual std::array<Vec2, 2> SeekCentres(PlanTrack& track, double tau) const = 0;
};

// The plan's own motion: its waypoints' centres, linear between their times.
class PlanMotion : public Motion {
 public:
  explicit PlanMotion(const Plan& plan) : start_(plan.waypoints.front().t), end_(plan.waypoints.back().t) {}
  double duration() const override { return end_ - start_; }
  std::array<Vec2, 2> SeekCentres(PlanTrack& track, double tau) const override {
    track.Seek(start_ + tau);
    return track.Centres();
  }

 private:
  double start_, end_;
};

// A trajectory's samples, linear between them: each finger's sampled point moved by
// what the plan's replay puts between its point finger and its centre at that plan time
// (the radius along the contact normal, the swing about the other centre, the guarded
// placement), so the same motion sampled gives the plan's centres.
class SampledMotion : public Motion {
 public:
  SampledMotion(const Plan& plan, const TrajectorySamples& samples) : start_(plan.waypoints.front().t), s_(samples) {}
  double duration() const override { return s_.time.back(); }
  std::array<Vec2, 2> SeekCentres(PlanTrack& track, double tau) const override {
    const std::vector<double>& t = s_.time;
    std::size_t k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), tau) - t.begin());
    k = std::clamp<std::size_t>(k, 1, t.size()) - 1;  // sample k at or before tau
    const std::size_t j = std::min(k + 1, t.size() - 1);
    const double u = j > k ? std::clamp((tau - t[k]) / (t[j] - t[k]), 0.0, 1.0) : 0.0;
    track.Seek(start_ + (1 - u) * s_.plan_time[k] + u * s_.plan_time[j]);
    const std::array<Vec2, 2> centre = track.Centres(), point = track.PointFingers();
    std::array<Vec2, 2> out;
    for (std::size_t f = 0; f < 2; ++f)
      out[f] = (1 - u) * s_.fingers[k][f] + u * s_.fingers[j][f] + (centre[f] - point[f]);
    return out;
  }

 private:
  double start_;
  const TrajectorySamples& s_;
};

// A guarded wait (ReplayGuards::kGuarded): where a regrasp swing lands finger 2 and it
// is not pressing on the object, and where the lift begins with a listed finger that
// touches nothing (the object a little off the plan, so the lift would start on one
// finger and swing the object into the other), the plan waits while that finger turns
// on about the other one, towards the object, at landing_turn_rate: a landing until the
// finger presses with landing_force, the lift's start until it touches at all, either
// at most by landing_max_turn.
struct Landing {
  std::size_t waypoint;  // guarded once the plan reaches it
  int finger;            // 0 or 1
  double dir;            // +1: the finger turns counter-clockwise about the other
  bool lift;             // the lift's start: guarded only if the finger touches nothing
};

std::vector<Landing> GuardedLandings(const Plan& plan) {
  std::vector<Landing> landings;
  for (std::size_t k = 1; k < plan.waypoints.size(); ++k) {
    const Waypoint& w = plan.waypoints[k];
    const Waypoint& before = plan.waypoints[k - 1];
    const auto s_k = static_cast<std::size_t>(w.step);
    if (s_k >= plan.steps.size()) continue;
    if (plan.steps[s_k].kind == StepKind::kRegrasp && FindContact(w, Body::kFinger2) && !FindContact(before, Body::kFinger2)) {
      const double swing = Cross(before.fingers[1] - before.fingers[0], w.fingers[1] - w.fingers[0]);
      landings.push_back(Landing{k, 1, swing >= 0 ? 1.0 : -1.0, false});
    }
    // The lift's first waypoint off the ground: guarded at the last one on it, each
    // listed finger turning the way whose velocity has a positive dot with its contact
    // normal (into the object).
    if (plan.steps[s_k].kind == StepKind::kLift && !FindContact(w, Body::kGround) && FindContact(before, Body::kGround)) {
      for (int f = 0; f < 2; ++f) {
        const PlanContact* c = FindContact(w, FingerBody(f));
        if (!c) continue;
        const Vec2 arm = w.fingers[static_cast<std::size_t>(f)] - w.fingers[static_cast<std::size_t>(1 - f)];
        landings.push_back(Landing{k - 1, f, Cross(arm, c->normal) >= 0 ? 1.0 : -1.0, true});
      }
    }
  }
  return landings;
}

// A place lets go: each finger backs off 10 mm along the outward normal of the face it
// ends on, or straight away from the nearest point of the object for a finger that ends
// standing off it. (Not a finger's last contact: it may be on another face, before a
// swing.)
std::array<Vec2, 2> BackOff(const Plan& plan) {
  std::array<Vec2, 2> away{Vec2::Zero(), Vec2::Zero()};
  const Waypoint& end = plan.waypoints.back();
  const Polygon polygon(plan.polygon);
  for (std::size_t f = 0; f < 2; ++f) {
    const Vec2 p_B = Rotate(-end.object_pose.z(), Vec2(end.fingers[f] - end.object_pose.head<2>()));
    if (const std::optional<Vec2> out_B = AwayFrom(polygon, p_B, 1e-5))
      away[f] = 0.010 * Rotate(end.object_pose.z(), *out_B);
  }
  return away;
}

// One replay: the scene, the plan's track, the motion the fingers follow, and what has
// been seen so far. Run() steps it to the end or the first failure.
class Replay {
 public:
  Replay(const Plan& plan, const SimulationSettings& settings, const PhysicalPerturbation& perturbation,
         const TrajectorySamples* samples, std::vector<SimulationSample>* trace)
      : plan_(plan), settings_(settings), perturbation_(perturbation), trace_(trace),
        track_(plan, ReplayCentres(plan, perturbation, settings.finger_clearance)),
        scene_(Start(samples), settings), hull_(ConvexHull(plan.polygon)), place_(plan.task == Task::kPlace),
        check_every_(std::max(1, static_cast<int>(std::lround(0.002 / settings.timestep)))) {
    plan_start_ = settings.settle_time;
    plan_end_ = plan_start_ + motion_->duration() * settings.time_scale;
    retreat_ = place_ ? 0.5 : 0.0;  // a place lets go: fingers back off 10 mm
    total_ = plan_end_ + retreat_ + settings.hold_time;
    if (settings.guards == ReplayGuards::kGuarded && !place_) landings_ = GuardedLandings(plan);
    if (place_) away_ = BackOff(plan);
  }

  SimulationResult Run() {
    while (!failed_ && scene_.time() < total_ - 0.5 * settings_.timestep) {
      const double t = scene_.time();
      const std::array<Vec2, 2> now = TargetsAt(t);
      const std::array<Vec2, 2> next = TargetsAt(t + settings_.timestep);  // leaves the track at t + dt
      for (int i = 0; i < 2; ++i) {
        const auto f = static_cast<std::size_t>(i);
        scene_.SetFingerTarget(i, now[f], (next[f] - now[f]) / settings_.timestep);
      }
      scene_.Step();
      ++n_;
      if (n_ % check_every_ == 0) Check(t);
    }
    return Finish();
  }

 private:
  // The scene at the motion's start (and the motion itself, chosen here so that the
  // scene's fingers start where it does).
  SceneSpec Start(const TrajectorySamples* samples) {
    if (plan_.status != PlanStatus::kSolved || plan_.waypoints.empty())
      ThrowInvalidData("simulation: the plan is not solved or has no waypoints");
    if (!(settings_.time_scale > 0) || !(settings_.settle_time >= 0) || !(settings_.hold_time >= 0))
      ThrowInvalidData("simulation: time scale must be positive, settle and hold times >= 0");
    if (samples) {
      motion_ = std::make_unique<SampledMotion>(plan_, *samples);
    } else {
      motion_ = std::make_unique<PlanMotion>(plan_);
    }
    return SceneWithCentres(plan_, perturbation_, track_.Turned(motion_->SeekCentres(track_, 0.0)));
  }

  // Finger targets at simulation time t (moves the track's cursor to t).
  std::array<Vec2, 2> TargetsAt(double t) {
    const double tau = std::clamp(t - plan_start_ - waited_, 0.0, plan_end_ - plan_start_ - waited_) / settings_.time_scale;
    const std::array<Vec2, 2> c = track_.Turned(motion_->SeekCentres(track_, tau));
    const double r = place_ ? std::clamp((t - plan_end_) / std::max(retreat_, 1e-9), 0.0, 1.0) : 0.0;
    return std::array<Vec2, 2>{c[0] + r * away_[0], c[1] + r * away_[1]};
  }

  void Fail(FailureReason reason, const std::string& message, int step) {
    result_.reason = reason;
    result_.message = message;
    result_.failure_time = scene_.time();
    result_.failure_step = step;
    failed_ = true;
  }

  void Check(double t);
  void Guard(const ContactReport& contacts);
  bool SlippedInGrasp(double t, const Pose2& actual, int step);
  SimulationResult Finish();

  const Plan& plan_;
  const SimulationSettings& settings_;
  const PhysicalPerturbation& perturbation_;
  std::vector<SimulationSample>* trace_;
  PlanTrack track_;
  std::unique_ptr<Motion> motion_;  // set by Start, before scene_ is built
  PhysicsScene scene_;
  const std::vector<Vec2> hull_;
  const bool place_;
  const int check_every_;
  double plan_start_ = 0, plan_end_ = 0, retreat_ = 0, total_ = 0;  // s of simulation time; the end
                                                                    // and total move on while a guard waits
  double waited_ = 0.0;  // s of simulation time the plan has waited
  std::vector<Landing> landings_;
  std::size_t landing_ = 0;  // the next landing to guard
  double guard_turn_ = 0.0;  // the guarded finger's turn at it so far
  std::array<Vec2, 2> away_{Vec2::Zero(), Vec2::Zero()};
  SimulationResult result_;
  bool touched_ = false, failed_ = false;
  bool held_ = false;  // in a stretch the plan holds in the fingers alone
  std::array<Vec2, 2> grasp_ref_{Vec2::Zero(), Vec2::Zero()};  // finger centres in the object frame when that stretch began
  long long n_ = 0;
};

// The checks every 2 ms (the track's cursor is where the last targets left it, t + dt).
void Replay::Check(double t) {
  const int step = track_.step();
  const PlanStep* current =
      plan_.steps.empty() ? nullptr
                          : &plan_.steps[static_cast<std::size_t>(std::clamp(step, 0, int(plan_.steps.size()) - 1))];
  const std::string kind_name = current ? ToString(current->kind) : "";
  const Vec3 pose3 = scene_.ObjectPose();
  if (!pose3.allFinite()) return Fail(FailureReason::kKnockedOver, "the simulation diverged", step);
  const Pose2 actual = PoseOf(pose3);
  const Pose2 planned = track_.ObjectPose();
  const ContactReport contacts = scene_.Contacts();
  if (trace_) {
    SimulationSample sample;
    sample.t = scene_.time();
    sample.step = step;
    sample.pose = pose3;
    sample.planned_pose = Vec3(planned.t.x(), planned.t.y(), planned.theta);
    sample.fingers = {scene_.FingerPosition(0), scene_.FingerPosition(1)};
    sample.contacts = contacts;
    trace_->push_back(sample);
  }
  touched_ = touched_ || contacts.finger_contacts[0] > 0 || contacts.finger_contacts[1] > 0;
  Guard(contacts);

  // A planned ground contact must stay where the plan keeps it.
  double pivot_slip = 0;
  for (int v : track_.Ground()) {
    const Vec2 p = plan_.polygon[static_cast<std::size_t>(v)];
    pivot_slip = std::max(pivot_slip, std::abs(actual.Apply(p).x() - planned.Apply(p).x()));
  }
  result_.max_pivot_slip = std::max(result_.max_pivot_slip, pivot_slip);
  if (SlippedInGrasp(t, actual, step)) return;

  const double error = HullDistance(hull_, actual, planned);
  result_.max_tracking_error = std::max(result_.max_tracking_error, error);
  if (pivot_slip > settings_.pivot_slip_limit && t < plan_end_)
    return Fail(FailureReason::kSlidAtPivot, "a ground contact slid " + Mm(pivot_slip) + " during " + kind_name, step);
  // The pose is tracked while the ground has a part in holding the object. While the
  // fingers alone hold it, the slip at the contacts is what is judged: a cantilevered
  // grasp sags on the compliant mount, its far end 10 mm and more off the plan,
  // without a finger moving on the object (and a place starts held).
  const bool tracked = t <= plan_end_ && !track_.Held();
  if (error > settings_.track_limit && tracked) {
    std::string what = "the object is " + Mm(error) + " off its planned pose during " + kind_name;
    if (!touched_)
      Fail(FailureReason::kFingersMissed, what + " and no finger has touched it", step);
    else if (current && current->kind == StepKind::kRegrasp)
      Fail(FailureReason::kDroppedInRegrasp, what, step);
    else if (current && current->kind == StepKind::kLift)
      Fail(FailureReason::kSlippedOutOfGrasp, what, step);
    else
      Fail(FailureReason::kKnockedOver, what, step);
  }
}

// The next guarded landing, once reached, waits and turns its finger on until done.
// (The cursor stands still while the plan waits, so a landing once reached stays
// reached until it is done.)
void Replay::Guard(const ContactReport& contacts) {
  if (landing_ >= landings_.size()) return;
  const Landing& guard = landings_[landing_];
  const auto f = static_cast<std::size_t>(guard.finger);
  const std::size_t k = guard.waypoint;
  const bool reached = track_.index() >= k || (track_.index() + 1 == k && track_.along() >= 1.0);
  // A regrasp's landing waits for the finger to press. The lift's start waits only for
  // it to touch (the lift's own give loads it: pressing harder there turns the object),
  // and only while the object is on the ground (on one finger alone, waiting lets it
  // fall off that finger).
  const bool touching = contacts.finger_contacts[f] > 0;
  const bool pressing =
      touching && perturbation_.force_sensing_scale * contacts.finger_force[f].norm() >= settings_.landing_force;
  const bool done = guard.lift ? touching || contacts.ground_contacts == 0 : pressing;
  if (reached && (done || std::abs(guard_turn_) >= settings_.landing_max_turn)) {
    guard_turn_ = 0.0;
    ++landing_;
  } else if (reached) {
    const double dt = check_every_ * settings_.timestep;
    const double turn = guard.dir * settings_.landing_turn_rate * dt;
    track_.TurnFingerFrom(guard.finger, k, turn);
    guard_turn_ += turn;
    waited_ += dt;
    plan_end_ += dt;
    total_ += dt;
  }
}

// Slip while the fingers alone hold the object: each finger centre's travel in the
// object's frame since that stretch began (not while settling: a place that starts held
// first loads the compliant fingers). A turn of the object with both fingers sticking,
// as the gripper's own compliance lets it sag, moves neither. True when it failed.
bool Replay::SlippedInGrasp(double t, const Pose2& actual, int step) {
  const bool now_held =
      t >= plan_start_ && (place_ ? (track_.Held() && t < plan_end_) : (track_.Held() || t >= plan_end_));
  if (!now_held) {
    held_ = false;
    return false;
  }
  const Pose2 to_body = actual.Inverse();
  const std::array<Vec2, 2> in_body{to_body.Apply(scene_.FingerPosition(0)), to_body.Apply(scene_.FingerPosition(1))};
  if (!held_) grasp_ref_ = in_body;
  held_ = true;
  const double slip = std::max((in_body[0] - grasp_ref_[0]).norm(), (in_body[1] - grasp_ref_[1]).norm());
  result_.max_grasp_slip = std::max(result_.max_grasp_slip, slip);
  if (slip <= settings_.grasp_slip_limit) return false;
  Fail(FailureReason::kSlippedOutOfGrasp, "a finger slipped " + Mm(slip) + " along the object", step);
  return true;
}

// The end state, and the end's own checks: a pick ends up off the ground, a place at
// rest on its planned edge with the fingers clear.
SimulationResult Replay::Finish() {
  result_.sim_time = scene_.time();
  result_.sim_steps = n_;
  result_.final_pose = scene_.ObjectPose();
  const Pose2 final_pose = PoseOf(result_.final_pose);
  const double lowest = LowestVertexHeight(hull_, result_.final_pose);
  result_.final_height = lowest;
  result_.state_hash = scene_.StateHash();
  if (!failed_) {
    const int step = plan_.waypoints.back().step;
    if (!place_) {
      if (lowest < settings_.min_final_height)
        Fail(FailureReason::kSlippedOutOfGrasp,
             "the object ends " + Mm(lowest) + " above the ground (needs " + Mm(settings_.min_final_height) + ")", step);
    } else {
      const Vec3 v = scene_.ObjectVelocity();
      const double error = HullDistance(hull_, final_pose, PoseOf(plan_.waypoints.back().object_pose));
      int on_ground = 0;
      for (const Vec2& p : hull_) on_ground += final_pose.Apply(p).y() < 0.001;
      const ContactReport contacts = scene_.Contacts();
      if (on_ground < 2 || error > settings_.track_limit || v.head<2>().norm() > 0.002 || std::abs(v.z()) > 0.02 ||
          contacts.finger_contacts[0] + contacts.finger_contacts[1] > 0)
        Fail(FailureReason::kKnockedOver,
             "after release the object is not resting on its planned edge (" + Mm(error) + " off, " +
                 std::to_string(on_ground) + " hull vertices on the ground)",
             step);
    }
  }
  result_.success = !failed_;
  if (result_.success) result_.failure_time = -1;
  return result_;
}

}  // namespace

const char* ReplayGuardsName(ReplayGuards guards) {
  return guards == ReplayGuards::kGuarded ? "guarded" : "open loop";
}

SimulationResult SimulatePlan(const Plan& plan, const SimulationSettings& settings,
                              const PhysicalPerturbation& perturbation, std::vector<SimulationSample>* trace) {
  return Replay(plan, settings, perturbation, nullptr, trace).Run();
}

SimulationResult SimulateTrajectory(const Plan& plan, const TrajectorySamples& trajectory,
                                    const SimulationSettings& settings, const PhysicalPerturbation& perturbation,
                                    std::vector<SimulationSample>* trace) {
  if (trajectory.time.empty() || trajectory.plan_time.size() != trajectory.time.size() ||
      trajectory.fingers.size() != trajectory.time.size())
    ThrowInvalidData("simulation: the trajectory has no samples, or columns of different lengths");
  if (plan.waypoints.empty()) ThrowInvalidData("simulation: the plan is not solved or has no waypoints");
  // A trajectory of this plan runs over its whole time (plan_time_s is printed to 1 us)
  // and starts at its first waypoint (an arm's within its reach tolerance, 1 mm).
  const double span = plan.waypoints.back().t - plan.waypoints.front().t;
  const double off = std::max((trajectory.fingers.front()[0] - plan.waypoints.front().fingers[0]).norm(),
                              (trajectory.fingers.front()[1] - plan.waypoints.front().fingers[1]).norm());
  if (std::abs(trajectory.plan_time.back() - span) > 1e-5 || std::abs(trajectory.plan_time.front()) > 1e-5 ||
      !(off <= 0.002))
    ThrowInvalidData("simulation: not a trajectory of this plan: its plan_time_s runs from " +
                     Seconds(trajectory.plan_time.front()) + " to " + Seconds(trajectory.plan_time.back()) +
                     ", the plan lasts " + Seconds(span) + ", and its fingers start " + Mm(off) +
                     " from the plan's");
  return Replay(plan, settings, perturbation, &trajectory, trace).Run();
}

}  // namespace tippick
