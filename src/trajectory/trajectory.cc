#include "tippick/trajectory/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "tippick/errors.h"
#include "tippick/trajectory/joint_torque.h"
#include "trajectory/fixed_text.h"

namespace tippick {
namespace {

constexpr double kTwoPi = 6.283185307179586;
// Points closer than this in every coordinate (m or rad) are the same knot.
constexpr double kSamePoint = 1e-12;
// Finger distance the plan must keep, as tippick verify's rule 1.
constexpr double kDeltaTolerance = 1e-6;
// Waypoints closer in time than this (s) are at the same time.
constexpr double kSameTime = 1e-9;
constexpr int kMaxStretchPasses = 200;
constexpr double kMaxRepairPasses = 500;
// Bounds the repair work on huge plans; the common scale still makes them valid.
constexpr double kMaxRepairWork = 5e7;

// One coordinate on one piece of duration h: change dq, end velocities v0, v1.
struct Piece1d {
  double dq, h, v0, v1;

  // Acceleration is linear in time on a cubic piece, so its extremes are at the ends.
  double AccelStart() const { return 6.0 * dq / (h * h) - (4.0 * v0 + 2.0 * v1) / h; }
  double AccelEnd() const { return -6.0 * dq / (h * h) + (2.0 * v0 + 4.0 * v1) / h; }
  double PeakAcceleration() const { return std::max(std::abs(AccelStart()), std::abs(AccelEnd())); }

  // Velocity is quadratic: its extreme is at an end or where the acceleration is zero.
  double PeakSpeed() const {
    double peak = std::max(std::abs(v0), std::abs(v1));
    const double a0 = AccelStart(), a1 = AccelEnd();
    if ((a0 > 0.0 && a1 < 0.0) || (a0 < 0.0 && a1 > 0.0)) {
      const double s = a0 / (a0 - a1);
      peak = std::max(peak, std::abs(v0 + h * (a0 * s + 0.5 * (a1 - a0) * s * s)));
    }
    return peak;
  }
};

// Hermite basis on s in [0, 1] for position, and its first and second derivatives.
double HermitePosition(double q0, double q1, double v0, double v1, double h, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * q0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * q1 +
         (s3 - s2) * h * v1;
}
double HermiteVelocity(double q0, double q1, double v0, double v1, double h, double s) {
  const double s2 = s * s;
  return ((6 * s2 - 6 * s) * (q0 - q1)) / h + (3 * s2 - 4 * s + 1) * v0 + (3 * s2 - 2 * s) * v1;
}
double HermiteAcceleration(double q0, double q1, double v0, double v1, double h, double s) {
  return ((12 * s - 6) * (q0 - q1)) / (h * h) + ((6 * s - 4) * v0 + (6 * s - 2) * v1) / h;
}

// Knot velocities: the derivative at the knot of the parabola through it and its two
// neighbours (exact for constant acceleration, so a ramp keeps its acceleration), made
// monotone as Fritsch and Carlson do: zero at the ends (at rest) and wherever a
// coordinate turns, at most `slope_bound` (Fritsch-Carlson: 3) times the smaller slope.
// Scaling every duration by c scales these by 1/c, which TimePath's last step relies on.
std::vector<Eigen::VectorXd> KnotVelocities(const std::vector<Eigen::VectorXd>& q,
                                            const std::vector<double>& h, double slope_bound = 3.0) {
  const std::size_t n = q.size();
  std::vector<Eigen::VectorXd> v(n, Eigen::VectorXd::Zero(q.front().size()));
  for (std::size_t k = 1; k + 1 < n; ++k) {
    for (Eigen::Index j = 0; j < q[k].size(); ++j) {
      const double d0 = (q[k][j] - q[k - 1][j]) / h[k - 1];
      const double d1 = (q[k + 1][j] - q[k][j]) / h[k];
      if (!(d0 * d1 > 0.0)) continue;
      const double parabola = (h[k] * d0 + h[k - 1] * d1) / (h[k - 1] + h[k]);
      const double bound = slope_bound * std::min(std::abs(d0), std::abs(d1));
      v[k][j] = std::clamp(parabola, -bound, bound);
    }
  }
  return v;
}

// Path speeds at the knots from a forward-backward pass, as in time-optimal
// parameterisation of a piecewise-linear path, and the segment durations they give.
// Segment k is measured in ell_k, the time it takes at the speed limit, so the path
// speed sdot is at most 1 and its rate at most accel_k (from the coordinates' limits).
// A knot where the path turns gets a speed cap that keeps the turn within the
// acceleration limits when spread over the half-segments around it.
class SpeedProfile {
 public:
  SpeedProfile(const std::vector<Eigen::VectorXd>& q, const CoordinateLimits& limits)
      : ell_(q.size() - 1), accel_(q.size() - 1), cap_(q.size(), 0.0), sdot_(q.size(), 0.0) {
    const std::size_t pieces = ell_.size();
    std::vector<Eigen::VectorXd> direction(pieces);
    for (std::size_t k = 0; k < pieces; ++k) {
      const Eigen::VectorXd delta = q[k + 1] - q[k];
      ell_[k] = delta.cwiseAbs().cwiseQuotient(limits.max_speed).maxCoeff();
      direction[k] = delta / ell_[k];
      accel_[k] = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < delta.size(); ++j) {
        if (delta[j] != 0.0) {
          accel_[k] = std::min(accel_[k], limits.max_acceleration[j] / std::abs(direction[k][j]));
        }
      }
    }
    // Rest at both ends; 1 (the speed limit) or the turn's cap in between.
    for (std::size_t k = 1; k < pieces; ++k) {
      cap_[k] = 1.0;
      const Eigen::VectorXd turn = direction[k] - direction[k - 1];
      for (Eigen::Index j = 0; j < turn.size(); ++j) {
        if (turn[j] == 0.0) continue;
        cap_[k] = std::min(cap_[k], std::sqrt(limits.max_acceleration[j] * 0.5 *
                                              (ell_[k - 1] + ell_[k]) / std::abs(turn[j])));
      }
    }
  }

  // Lowers the speeds around piece k and its acceleration by `factor`, which lowers its
  // speed ratio by about `factor` and its acceleration ratio by about factor^2.
  void SlowPiece(std::size_t k, double factor) {
    accel_[k] /= factor * factor;
    cap_[k] = std::min(cap_[k], sdot_[k] / factor);
    cap_[k + 1] = std::min(cap_[k + 1], sdot_[k + 1] / factor);
  }

  std::vector<double> Durations() {
    const std::size_t pieces = ell_.size();
    sdot_ = cap_;
    for (std::size_t k = 0; k < pieces; ++k) {
      sdot_[k + 1] =
          std::min(sdot_[k + 1], std::sqrt(sdot_[k] * sdot_[k] + 2.0 * accel_[k] * ell_[k]));
    }
    for (std::size_t k = pieces; k-- > 0;) {
      sdot_[k] =
          std::min(sdot_[k], std::sqrt(sdot_[k + 1] * sdot_[k + 1] + 2.0 * accel_[k] * ell_[k]));
    }
    std::vector<double> h(pieces);
    for (std::size_t k = 0; k < pieces; ++k) {
      const double mean_speed = 0.5 * (sdot_[k] + sdot_[k + 1]);
      // From rest to rest on one segment: accelerate over half of it, brake over the other.
      h[k] = mean_speed > 0.0 ? std::max(ell_[k], ell_[k] / mean_speed)
                              : 2.0 * std::sqrt(ell_[k] / accel_[k]);
    }
    return h;
  }

 private:
  std::vector<double> ell_, accel_, cap_, sdot_;
};

// How much piece k breaks its limits: 1 means exactly at a limit. Speed scales as 1/c
// and acceleration as 1/c^2 with the durations, hence the square root.
double LimitRatio(const std::vector<Eigen::VectorXd>& q, const std::vector<Eigen::VectorXd>& v,
                  const std::vector<double>& h, std::size_t k, const CoordinateLimits& limits) {
  double ratio = 0.0;
  for (Eigen::Index j = 0; j < q[k].size(); ++j) {
    const Piece1d piece{q[k + 1][j] - q[k][j], h[k], v[k][j], v[k + 1][j]};
    ratio = std::max(ratio, piece.PeakSpeed() / limits.max_speed[j]);
    ratio = std::max(ratio, std::sqrt(piece.PeakAcceleration() / limits.max_acceleration[j]));
  }
  return ratio;
}

std::string Mm(double metres) { return FixedText("%.2f", metres * 1000.0) + " mm"; }
std::string Rad(double radians) { return FixedText("%.3f", radians) + " rad"; }

// Moves a whole joint path by 2 pi k so that it fits the joint's range, or if nothing
// fits, breaks it least. The path's shape is fixed by continuity; only k is free.
void FitBranch(std::vector<Eigen::VectorXd>& q, Eigen::Index joint, const JointLimits& limits) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Eigen::VectorXd& qk : q) {
    lo = std::min(lo, qk[joint]);
    hi = std::max(hi, qk[joint]);
  }
  const auto violation = [&](double k) {
    return std::max({limits.min - (lo + kTwoPi * k), (hi + kTwoPi * k) - limits.max, 0.0});
  };
  // The start is on the branch nearest mid-range; look a few turns either way.
  double best_k = 0.0;
  for (int k = -4; k <= 4; ++k) {
    const double cost = violation(k), best = violation(best_k);
    if (cost < best || (cost == best && std::abs(k) < std::abs(best_k))) best_k = k;
  }
  for (Eigen::VectorXd& qk : q) qk[joint] += kTwoPi * best_k;
}

// Places the arm's base, or says why it cannot be placed for this plan.
std::optional<std::string> PlaceArm(DdArm& arm, const Plan& plan) {
  if (arm.base != ArmBasePlacement::kFirstTipPole) return std::nullopt;
  for (const PlanStep& step : plan.steps) {
    if (step.kind == StepKind::kTip) {
      arm.p_WB = step.pole;
      return std::nullopt;
    }
  }
  return "the arm's base is first_pole, but the plan has no tip step to take a pole from";
}

// The first waypoint the arm cannot take, and why.
struct ArmProblem {
  int waypoint = -1;
  std::string reason;
};

// Joint angles of every waypoint into q, or the first waypoint the arm cannot take.
std::optional<ArmProblem> JointPath(const Plan& plan, const std::vector<EndEffectorPose>& poses,
                                    const DdArm& arm, std::vector<Eigen::VectorXd>& q) {
  ArmProblem out;
  const int n = static_cast<int>(poses.size());
  Vec2 q_near(0.5 * (arm.theta1.min + arm.theta1.max), 0.5 * (arm.theta2.min + arm.theta2.max));
  std::vector<double> reach_error(n);
  q.assign(n, Eigen::VectorXd::Zero(2));
  for (int k = 0; k < n; ++k) {
    const DdArmIkResult ik = DdArmInverse(arm, poses[k], q_near);
    q[k] = ik.q;
    reach_error[k] = ik.reach_error;
    q_near = ik.q;
  }
  FitBranch(q, 0, arm.theta1);
  FitBranch(q, 1, arm.theta2);

  int first = -1, out_of_reach = 0, worst = 0;
  for (int k = 0; k < n; ++k) {
    if (std::abs(reach_error[k]) > std::abs(reach_error[worst])) worst = k;
    if (std::abs(reach_error[k]) > arm.reach_tolerance) {
      ++out_of_reach;
      if (first < 0) first = k;
    }
  }
  const JointLimits* joint_limits[2] = {&arm.theta1, &arm.theta2};
  const char* joint_names[2] = {"theta1", "theta2"};
  for (int k = 0; k < n && (first < 0 || k < first); ++k) {
    for (int j = 0; j < 2; ++j) {
      const JointLimits& limits = *joint_limits[j];
      const double angle = q[k][j];
      if (angle >= limits.min && angle <= limits.max) continue;
      const double bound = angle < limits.min ? limits.min : limits.max;
      out.waypoint = k;
      out.reason = WaypointLabel(plan, k) + ": " + joint_names[j] + " = " + Rad(angle) +
                   " is beyond its limit " + Rad(bound) + " by " + Rad(std::abs(angle - bound)) +
                   " (the arm's range is [" + Rad(limits.min) + ", " + Rad(limits.max) + "])";
      return out;
    }
  }
  if (first >= 0) {
    const double wanted = arm.link_a + reach_error[first];
    const std::string what = arm.p_JF1_E.isZero() ? "finger 1" : "finger 1's pin J";
    out.waypoint = first;
    out.reason = WaypointLabel(plan, first) + " is out of the arm's reach by " +
                 Mm(std::abs(reach_error[first])) + ": the arm keeps " + what + " " +
                 Mm(arm.link_a) + " from its motor axis, the plan needs " + Mm(wanted) +
                 " (tolerance " + Mm(arm.reach_tolerance) + "); " + std::to_string(out_of_reach) +
                 " of " + std::to_string(n) + " waypoints are out of reach, the worst by " +
                 Mm(std::abs(reach_error[worst])) + " at " + WaypointLabel(plan, worst);
    const StepKind kind = plan.steps[plan.waypoints[first].step].kind;
    if (kind == StepKind::kLift || kind == StepKind::kTouchdown) {
      out.reason +=
          "; this arm moves finger 1 only on a circle about its motor axis, so it "
          "cannot lift straight up";
    }
    return out;
  }
  return std::nullopt;
}

}  // namespace

// --- Trajectory -----------------------------------------------------------------

Trajectory::Trajectory()
    : times_{0.0}, positions_{Eigen::VectorXd()}, velocities_{Eigen::VectorXd()} {}

Trajectory::Trajectory(std::vector<double> times, std::vector<Eigen::VectorXd> positions,
                       std::vector<Eigen::VectorXd> velocities)
    : times_(std::move(times)),
      positions_(std::move(positions)),
      velocities_(std::move(velocities)) {
  if (times_.empty() || positions_.size() != times_.size() || velocities_.size() != times_.size()) {
    throw std::invalid_argument("Trajectory: need one position and velocity per knot time");
  }
  if (times_.front() != 0.0) throw std::invalid_argument("Trajectory: knot times start at 0");
  const Eigen::Index d = positions_.front().size();
  for (std::size_t k = 0; k < times_.size(); ++k) {
    if (positions_[k].size() != d || velocities_[k].size() != d) {
      throw std::invalid_argument("Trajectory: knots of different dimensions");
    }
    if (!std::isfinite(times_[k]) || !positions_[k].allFinite() || !velocities_[k].allFinite()) {
      throw std::invalid_argument("Trajectory: values must be finite");
    }
    if (k > 0 && !(times_[k] > times_[k - 1])) {
      throw std::invalid_argument("Trajectory: knot times must increase strictly");
    }
  }
}

int Trajectory::Piece(double t) const {
  if (times_.size() < 2) return -1;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const int k = static_cast<int>(it - times_.begin()) - 1;
  return std::clamp(k, 0, static_cast<int>(times_.size()) - 2);
}

Eigen::VectorXd Trajectory::Position(double t) const {
  t = std::clamp(t, 0.0, duration());
  const int k = Piece(t);
  if (k < 0) return positions_.front();
  const double h = times_[k + 1] - times_[k], s = (t - times_[k]) / h;
  Eigen::VectorXd out(dimension());
  for (int j = 0; j < dimension(); ++j) {
    out[j] = HermitePosition(positions_[k][j], positions_[k + 1][j], velocities_[k][j],
                             velocities_[k + 1][j], h, s);
  }
  // Land on knots exactly, so a sample at a waypoint's time is the waypoint.
  if (s == 1.0) out = positions_[k + 1];
  if (s == 0.0) out = positions_[k];
  return out;
}

Eigen::VectorXd Trajectory::Velocity(double t) const {
  t = std::clamp(t, 0.0, duration());
  const int k = Piece(t);
  if (k < 0) return velocities_.front();
  const double h = times_[k + 1] - times_[k], s = (t - times_[k]) / h;
  Eigen::VectorXd out(dimension());
  for (int j = 0; j < dimension(); ++j) {
    out[j] = HermiteVelocity(positions_[k][j], positions_[k + 1][j], velocities_[k][j],
                             velocities_[k + 1][j], h, s);
  }
  return out;
}

Eigen::VectorXd Trajectory::Acceleration(double t) const {
  t = std::clamp(t, 0.0, duration());
  const int k = Piece(t);
  if (k < 0) return Eigen::VectorXd::Zero(dimension());
  const double h = times_[k + 1] - times_[k], s = (t - times_[k]) / h;
  Eigen::VectorXd out(dimension());
  for (int j = 0; j < dimension(); ++j) {
    out[j] = HermiteAcceleration(positions_[k][j], positions_[k + 1][j], velocities_[k][j],
                                 velocities_[k + 1][j], h, s);
  }
  return out;
}

Eigen::VectorXd Trajectory::PeakSpeed() const {
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(dimension());
  for (std::size_t k = 0; k + 1 < times_.size(); ++k) {
    for (int j = 0; j < dimension(); ++j) {
      const Piece1d piece{positions_[k + 1][j] - positions_[k][j], times_[k + 1] - times_[k],
                          velocities_[k][j], velocities_[k + 1][j]};
      peak[j] = std::max(peak[j], piece.PeakSpeed());
    }
  }
  return peak;
}

Eigen::VectorXd Trajectory::PeakAcceleration() const {
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(dimension());
  for (std::size_t k = 0; k + 1 < times_.size(); ++k) {
    for (int j = 0; j < dimension(); ++j) {
      const Piece1d piece{positions_[k + 1][j] - positions_[k][j], times_[k + 1] - times_[k],
                          velocities_[k][j], velocities_[k + 1][j]};
      peak[j] = std::max(peak[j], piece.PeakAcceleration());
    }
  }
  return peak;
}

// --- timing a path ----------------------------------------------------------------

TimedPath TimePath(const std::vector<Eigen::VectorXd>& points, const CoordinateLimits& limits) {
  if (points.empty()) throw std::invalid_argument("TimePath: no points");
  const Eigen::Index d = points.front().size();
  if (limits.max_speed.size() != d || limits.max_acceleration.size() != d) {
    throw std::invalid_argument("TimePath: one limit per coordinate");
  }
  for (Eigen::Index j = 0; j < d; ++j) {
    const double v = limits.max_speed[j], a = limits.max_acceleration[j];
    if (!(std::isfinite(v) && v > 0.0 && std::isfinite(a) && a > 0.0)) {
      throw std::invalid_argument("TimePath: limits must be finite and > 0");
    }
  }

  // Knots: the points with repeats merged (a zero-length piece has no duration).
  std::vector<Eigen::VectorXd> q;
  std::vector<std::size_t> knot_of_point;
  for (const Eigen::VectorXd& p : points) {
    if (p.size() != d || !p.allFinite()) throw std::invalid_argument("TimePath: bad point");
    if (q.empty() || (p - q.back()).cwiseAbs().maxCoeff() > kSamePoint) q.push_back(p);
    knot_of_point.push_back(q.size() - 1);
  }

  const std::size_t pieces = q.size() - 1;
  std::vector<double> h;
  std::vector<Eigen::VectorXd> v(q.size(), Eigen::VectorXd::Zero(d));
  if (pieces > 0) {
    // The cubic pieces only approximate the profile's constant-acceleration pieces,
    // most at turns and where a ramp ends; slow the profile where a piece breaks a
    // limit, a little at a time, and run the pass again so the neighbours follow.
    SpeedProfile profile(q, limits);
    const double passes = std::min(kMaxRepairPasses, kMaxRepairWork / static_cast<double>(pieces));
    for (int pass = 0;; ++pass) {
      h = profile.Durations();
      v = KnotVelocities(q, h);
      if (pass >= passes) break;
      bool slowed = false;
      for (std::size_t k = 0; k < pieces; ++k) {
        const double ratio = LimitRatio(q, v, h, k, limits);
        if (ratio > 1.0 + 1e-9) {
          profile.SlowPiece(k, std::min(1.0 + 0.5 * (ratio - 1.0), 2.0));
          slowed = true;
        }
      }
      if (!slowed) break;
    }
  }
  // Whatever the passes left, one common scale settles exactly.
  double worst = 0.0;
  for (std::size_t k = 0; k < pieces; ++k) worst = std::max(worst, LimitRatio(q, v, h, k, limits));
  if (worst > 1.0) {
    for (double& hk : h) hk *= worst * (1.0 + 1e-12);
    v = KnotVelocities(q, h);
  }

  std::vector<double> times(q.size(), 0.0);
  for (std::size_t k = 0; k < pieces; ++k) times[k + 1] = times[k] + h[k];
  TimedPath out;
  for (std::size_t i = 0; i < points.size(); ++i)
    out.point_times.push_back(times[knot_of_point[i]]);
  out.trajectory = Trajectory(std::move(times), std::move(q), std::move(v));
  return out;
}

TimedPath TimeAtPlanTimes(const std::vector<Eigen::VectorXd>& points, const std::vector<double>& times,
                          const CoordinateLimits& limits, StretchReport* report) {
  if (points.empty() || points.size() != times.size())
    throw std::invalid_argument("TimeAtPlanTimes: one time per point, at least one point");
  const Eigen::Index d = points.front().size();
  if (limits.max_speed.size() != d || limits.max_acceleration.size() != d)
    throw std::invalid_argument("TimeAtPlanTimes: one limit per coordinate");
  if (!(limits.max_speed.minCoeff() > 0.0) || !(limits.max_acceleration.minCoeff() > 0.0))
    throw std::invalid_argument("TimeAtPlanTimes: limits must be > 0");
  // Knots: the points, those at the same time as the one before merged when they are
  // the same point (a plan's step boundary repeats its waypoint).
  std::vector<Eigen::VectorXd> q;
  std::vector<double> h;  // the plan's interval durations, then the stretched ones
  std::vector<std::size_t> knot_of_point;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != d || !points[i].allFinite() || !std::isfinite(times[i]))
      throw std::invalid_argument("TimeAtPlanTimes: bad point or time");
    const double dt = i == 0 ? 0.0 : times[i] - times[i - 1];
    if (i > 0 && !(dt >= -1e-12)) throw std::invalid_argument("TimeAtPlanTimes: times must not decrease");
    const bool same = i > 0 && dt <= kSameTime && (points[i] - q.back()).cwiseAbs().maxCoeff() <= kSamePoint;
    if (i == 0 || !same) {
      if (i > 0) h.push_back(std::max(dt, kSameTime));  // a jump in no time: the stretch gives it one
      q.push_back(points[i]);
    }
    knot_of_point.push_back(q.size() - 1);
  }
  const std::vector<double> planned = h;
  const std::size_t pieces = h.size();
  std::vector<Eigen::VectorXd> v = KnotVelocities(q, h, 1.0);
  // Stretch each piece that breaks a limit, by half of how much it breaks it (at most
  // 2x a pass), and let the knot velocities follow, until none breaks one by more than
  // 1e-9: a piece's ends keep their speed while its middle slows, so a full step would
  // overshoot the least stretch; half steps approach it from below.
  bool within = pieces == 0;
  for (int pass = 0; pass < kMaxStretchPasses && !within; ++pass) {
    within = true;
    for (std::size_t k = 0; k < pieces; ++k) {
      const double ratio = LimitRatio(q, v, h, k, limits);
      if (ratio > 1.0 + 1e-9) {
        h[k] *= std::min(1.0 + 0.5 * (ratio - 1.0) + 1e-10, 2.0);
        within = false;
      }
    }
    v = KnotVelocities(q, h, 1.0);
  }
  StretchReport r;
  r.intervals = static_cast<int>(pieces);
  if (!within) {
    // Not settled in the passes: one common scale over the rest makes the limits hold.
    double worst = 0.0;
    for (std::size_t k = 0; k < pieces; ++k) worst = std::max(worst, LimitRatio(q, v, h, k, limits));
    if (worst > 1.0) {
      for (double& hk : h) hk *= worst * (1.0 + 1e-12);
      v = KnotVelocities(q, h, 1.0);
      r.common_scale = worst;
    }
  }
  for (std::size_t k = 0; k < pieces; ++k) {
    if (h[k] > planned[k] * (1.0 + 1e-12)) {
      ++r.stretched;
      r.added_time += h[k] - planned[k];
      r.largest_factor = std::max(r.largest_factor, h[k] / planned[k]);
    }
  }
  if (report) *report = r;
  std::vector<double> knot_times(q.size(), 0.0);
  for (std::size_t k = 0; k < pieces; ++k) knot_times[k + 1] = knot_times[k] + h[k];
  TimedPath out;
  for (std::size_t i = 0; i < points.size(); ++i) out.point_times.push_back(knot_times[knot_of_point[i]]);
  out.trajectory = Trajectory(std::move(knot_times), std::move(q), std::move(v));
  return out;
}

// --- plans ------------------------------------------------------------------------

std::vector<EndEffectorPose> EndEffectorPath(const Plan& plan) {
  std::vector<EndEffectorPose> poses;
  double previous_phi = 0.0;
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const std::array<Vec2, 2>& f = plan.waypoints[i].fingers;
    const Vec2 p_F1F2 = f[1] - f[0];
    const double distance = p_F1F2.norm();
    if (!(std::abs(distance - plan.delta) <= kDeltaTolerance)) {
      ThrowInvalidData("waypoints[" + std::to_string(i) + "].fingers: the fingers are " +
                       FixedText("%.9g", distance) + " m apart, gripper.delta is " +
                       FixedText("%.9g", plan.delta) + " m (see tippick verify)");
    }
    double phi = std::atan2(p_F1F2.y(), p_F1F2.x());
    if (i > 0) phi = NearestBranch(phi, previous_phi);
    poses.push_back(EndEffectorPose{f[0], phi});
    previous_phi = phi;
  }
  return poses;
}

PlanTrajectory TimePlan(const Plan& plan, const EndEffectorLimits& limits,
                        const std::optional<DdArm>& arm) {
  PlanTrajectory out;
  out.delta = plan.delta;
  if (plan.status != PlanStatus::kSolved) {
    out.reason = "the plan's status is '" + std::string(ToString(plan.status)) + "'" +
                 (plan.reason.empty() ? std::string() : " (" + plan.reason + ")") +
                 "; only a solved plan has a motion to time";
    return out;
  }
  if (!(std::isfinite(plan.delta) && plan.delta > 0.0)) {
    ThrowInvalidData("gripper.delta: must be a finite distance > 0 m");
  }
  if (plan.waypoints.empty()) ThrowInvalidData("waypoints: a solved plan needs at least one");
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const int step = plan.waypoints[i].step;
    if (step < 0 || step >= static_cast<int>(plan.steps.size())) {
      ThrowInvalidData("waypoints[" + std::to_string(i) + "].step: " + std::to_string(step) +
                       " is not an index into steps (" + std::to_string(plan.steps.size()) +
                       " steps)");
    }
  }
  for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
    if (!(plan.waypoints[i].t >= plan.waypoints[i - 1].t)) {
      ThrowInvalidData("waypoints[" + std::to_string(i) + "].t: " + FixedText("%.9g", plan.waypoints[i].t) +
                       " s is before the previous waypoint's");
    }
  }
  const std::vector<EndEffectorPose> poses = EndEffectorPath(plan);

  std::vector<Eigen::VectorXd> points;
  CoordinateLimits coordinate_limits;
  if (arm) {
    out.arm = *arm;
    if (const auto why = PlaceArm(out.arm, plan)) {
      out.reason = *why;
      return out;
    }
    if (const auto problem = JointPath(plan, poses, out.arm, points)) {
      out.reason = problem->reason;
      out.failed_waypoint = problem->waypoint;
      return out;
    }
    std::vector<Vec2> q;
    for (const Eigen::VectorXd& point : points) q.push_back(Vec2(point[0], point[1]));
    PlanTorques torques = PlanJointTorques(plan, out.arm, q);
    if (!torques.ok) {
      out.reason = torques.reason;
      return out;
    }
    out.waypoint_torques = std::move(torques.tau);
    out.joint_space = true;
    coordinate_limits.max_speed =
        Eigen::Vector2d(out.arm.theta1.max_speed, out.arm.theta2.max_speed);
    coordinate_limits.max_acceleration =
        Eigen::Vector2d(out.arm.theta1.max_acceleration, out.arm.theta2.max_acceleration);
  } else {
    for (const EndEffectorPose& pose : poses) {
      points.push_back(Eigen::Vector3d(pose.p_WF1.x(), pose.p_WF1.y(), pose.phi));
    }
    coordinate_limits.max_speed =
        Eigen::Vector3d(limits.max_linear_speed, limits.max_linear_speed, limits.max_angular_speed);
    coordinate_limits.max_acceleration =
        Eigen::Vector3d(limits.max_linear_acceleration, limits.max_linear_acceleration,
                        limits.max_angular_acceleration);
  }
  for (const Waypoint& w : plan.waypoints) {
    out.plan_times.push_back(w.t - plan.waypoints.front().t);
    out.waypoint_steps.push_back(w.step);
  }
  for (const PlanStep& step : plan.steps) out.step_kinds.push_back(step.kind);
  TimedPath timed = TimeAtPlanTimes(points, out.plan_times, coordinate_limits, &out.stretch);
  out.trajectory = std::move(timed.trajectory);
  out.waypoint_times = std::move(timed.point_times);
  out.ok = true;
  return out;
}

}  // namespace tippick
