#include "tippick/trajectory/trajectory.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tippick/errors.h"
#include "tippick/trajectory/joint_torque.h"

namespace tippick {
namespace {


// Builds a plan by hand: only steps, times and finger positions matter for timing.
constexpr double kWaypointTime = 0.005;  // s from one waypoint to the next
class PlanBuilder {
 public:
  explicit PlanBuilder(double delta) { plan_.delta = delta; }

  int Step(StepKind kind, const Vec2& pole = Vec2::Zero()) {
    PlanStep step;
    step.kind = kind;
    step.pole = pole;
    plan_.steps.push_back(step);
    return static_cast<int>(plan_.steps.size()) - 1;
  }

  // Waypoints `dt` s apart (fast: the limits stretch them).
  void Add(const Vec2& p_WF1, double phi) {
    Waypoint w;
    w.t = plan_.waypoints.empty() ? 0.0 : plan_.waypoints.back().t + kWaypointTime;
    w.step = static_cast<int>(plan_.steps.size()) - 1;
    w.fingers = {p_WF1, p_WF1 + plan_.delta * Vec2(std::cos(phi), std::sin(phi))};
    plan_.waypoints.push_back(w);
    last_f1_ = p_WF1;
    last_phi_ = phi;
  }

  // Tip: the end-effector turns rigidly about the pole by `turn`.
  void Tip(const Vec2& pole, double turn, int n) {
    Step(StepKind::kTip, pole);
    const Vec2 f1 = last_f1_;
    const double phi = last_phi_;
    for (int i = 1; i <= n; ++i) Add(pole + Rotate(turn * i / n, f1 - pole), phi + turn * i / n);
  }

  // Regrasp about finger 1: finger 2 swings, finger 1 stays.
  void Regrasp(double turn, int n) {
    Step(StepKind::kRegrasp);
    const Vec2 f1 = last_f1_;
    const double phi = last_phi_;
    for (int i = 1; i <= n; ++i) Add(f1, phi + turn * i / n);
  }

  // Lift straight up by `rise`.
  void LiftUp(double rise, int n) {
    Step(StepKind::kLift);
    const Vec2 f1 = last_f1_;
    const double phi = last_phi_;
    for (int i = 1; i <= n; ++i) Add(f1 + Vec2(0, rise * i / n), phi);
  }

  // "Lift" the way the arm can: finger 1 on the circle about `centre`, phi fixed.
  void LiftOnCircle(const Vec2& centre, double turn, int n) {
    Step(StepKind::kLift);
    const Vec2 f1 = last_f1_;
    const double phi = last_phi_;
    for (int i = 1; i <= n; ++i) Add(centre + Rotate(turn * i / n, f1 - centre), phi);
  }

  Plan& plan() { return plan_; }

 private:
  Plan plan_;
  Vec2 last_f1_ = Vec2::Zero();
  double last_phi_ = 0.0;
};

DdArm TestArm() {
  DdArm arm;
  arm.link_a = 0.05;
  arm.base = ArmBasePlacement::kFirstTipPole;
  arm.theta1 = JointLimits{0.0, kPi, 1.0, 4.0};
  arm.theta2 = JointLimits{-kPi, kPi, 1.5, 5.0};
  return arm;
}

const Vec2 kPole(0.02, 0.0);

// End-effector limits for the tests (EndEffectorLimits{} has none).
const EndEffectorLimits kLimits{0.05, 0.2, 1.0, 4.0};

// Approach, a tip about the pole (which is where the arm's base goes), a regrasp
// about finger 1, then a lift that the arm can or cannot follow.
Plan PickPlan(bool straight_lift) {
  PlanBuilder b(0.06);
  b.Step(StepKind::kApproach);
  b.Add(kPole + 0.05 * Vec2(std::cos(2.0), std::sin(2.0)), 0.2);
  b.Tip(kPole, -0.5, 20);
  b.Regrasp(0.8, 25);
  if (straight_lift) {
    b.LiftUp(0.01, 10);
  } else {
    b.LiftOnCircle(kPole, -0.2, 10);
  }
  return b.plan();
}

// Finite-difference speeds and accelerations of one column over samples.
struct Rates {
  double peak_speed = 0.0;
  double peak_acceleration = 0.0;
};

Rates ColumnRates(const std::vector<double>& t, const std::vector<double>& q) {
  Rates rates;
  for (std::size_t i = 1; i < t.size(); ++i) {
    rates.peak_speed = std::max(rates.peak_speed, std::abs(q[i] - q[i - 1]) / (t[i] - t[i - 1]));
  }
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double second = 2.0 * ((q[i + 1] - q[i]) / h1 - (q[i] - q[i - 1]) / h0) / (h0 + h1);
    rates.peak_acceleration = std::max(rates.peak_acceleration, std::abs(second));
  }
  return rates;
}

std::vector<std::vector<double>> Sample(const PlanTrajectory& timed, double rate_hz) {
  std::vector<std::vector<double>> rows;
  for (double t : SampleTimes(timed.trajectory.duration(), rate_hz))
    rows.push_back(TrajectoryRow(timed, t));
  return rows;
}

std::vector<double> Column(const std::vector<std::vector<double>>& rows, std::size_t c) {
  std::vector<double> out;
  for (const auto& row : rows) out.push_back(row[c]);
  return out;
}

std::size_t ColumnIndex(const PlanTrajectory& timed, const std::string& name) {
  const std::vector<std::string> columns = TrajectoryColumns(timed);
  const auto it = std::find(columns.begin(), columns.end(), name);
  REQUIRE(it != columns.end());
  return static_cast<std::size_t>(it - columns.begin());
}

void CheckSampledLimits(const PlanTrajectory& timed, const std::vector<std::string>& names,
                        const std::vector<double>& max_speed,
                        const std::vector<double>& max_accel) {
  const std::vector<std::vector<double>> rows = Sample(timed, 1000.0);
  const std::vector<double> t = Column(rows, 0);
  double tightest = 0.0;
  for (std::size_t j = 0; j < names.size(); ++j) {
    INFO(names[j]);
    const Rates rates = ColumnRates(t, Column(rows, ColumnIndex(timed, names[j])));
    CHECK(rates.peak_speed <= max_speed[j] * 1.001);
    CHECK(rates.peak_acceleration <= max_accel[j] * 1.01);
    tightest = std::max(
        {tightest, rates.peak_speed / max_speed[j], rates.peak_acceleration / max_accel[j]});
  }
  // Some limit is nearly reached: the timing is not needlessly slow.
  CHECK(tightest > 0.9);
}

TEST_CASE("TimePath keeps random paths within their limits and passes every point",
          "[trajectory]") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> step(-0.003, 0.003);
  std::uniform_int_distribution<int> count(2, 60);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Eigen::VectorXd> points{Eigen::Vector3d::Zero()};
    const int n = count(rng);
    for (int i = 1; i < n; ++i)
      points.push_back(points.back() + Eigen::Vector3d(step(rng), step(rng), 10 * step(rng)));
    if (trial % 5 == 0) points.insert(points.begin() + n / 2, points[n / 2]);  // a repeat
    const CoordinateLimits limits{Eigen::Vector3d(0.05, 0.03, 1.0), Eigen::Vector3d(0.2, 0.5, 4.0)};
    const TimedPath timed = TimePath(points, limits);
    const Trajectory& trajectory = timed.trajectory;

    const Eigen::VectorXd peak_speed = trajectory.PeakSpeed(),
                          peak_accel = trajectory.PeakAcceleration();
    for (int j = 0; j < 3; ++j) {
      REQUIRE(peak_speed[j] <= limits.max_speed[j] * (1 + 1e-9));
      REQUIRE(peak_accel[j] <= limits.max_acceleration[j] * (1 + 1e-9));
    }
    REQUIRE(trajectory.Velocity(0.0).isZero());
    REQUIRE(trajectory.Velocity(trajectory.duration()).isZero());
    REQUIRE(timed.point_times.size() == points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      REQUIRE((trajectory.Position(timed.point_times[i]) - points[i]).cwiseAbs().maxCoeff() == 0.0);
      if (i > 0) REQUIRE(timed.point_times[i] >= timed.point_times[i - 1]);
    }
    // Monotone pieces: between two knots every coordinate stays inside their box.
    const std::vector<double>& knots = trajectory.knot_times();
    for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
      const Eigen::VectorXd& a = trajectory.knot_positions()[k];
      const Eigen::VectorXd& b = trajectory.knot_positions()[k + 1];
      for (int s = 1; s < 10; ++s) {
        const Eigen::VectorXd q =
            trajectory.Position(knots[k] + (knots[k + 1] - knots[k]) * s / 10.0);
        for (int j = 0; j < 3; ++j) {
          REQUIRE(q[j] >= std::min(a[j], b[j]) - 1e-15);
          REQUIRE(q[j] <= std::max(a[j], b[j]) + 1e-15);
        }
      }
    }
  }
}

TEST_CASE("TimePath on a dense straight line comes close to the trapezoidal optimum",
          "[trajectory]") {
  // 0.1 m at 0.05 m/s and 0.2 m/s^2: the time-optimal trapezoid takes 2 + 0.25 s.
  std::vector<Eigen::VectorXd> points;
  for (int i = 0; i <= 100; ++i) points.push_back(Eigen::VectorXd::Constant(1, 0.001 * i));
  const TimedPath timed =
      TimePath(points, {Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 0.2)});
  CHECK(timed.trajectory.duration() >= 2.25);
  CHECK(timed.trajectory.duration() < 1.3 * 2.25);
}

TEST_CASE("TimePath of a single point, or of repeats only, takes no time", "[trajectory]") {
  const std::vector<Eigen::VectorXd> points(3, Eigen::Vector2d(0.1, 0.2));
  const TimedPath timed = TimePath(points, {Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)});
  CHECK(timed.trajectory.duration() == 0.0);
  CHECK(timed.point_times == std::vector<double>(3, 0.0));
  CHECK(timed.trajectory.Position(0.5) == Eigen::Vector2d(0.1, 0.2));
  CHECK(SampleTimes(0.0, 100.0) == std::vector<double>{0.0});
}

TEST_CASE("TimePath rejects bad limits", "[trajectory]") {
  const std::vector<Eigen::VectorXd> points{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0)};
  CHECK_THROWS_AS(TimePath(points, {Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1)}),
                  std::invalid_argument);
  CHECK_THROWS_AS(TimePath(points, {Eigen::Vector2d(1, 1), Eigen::Vector3d(1, 1, 1)}),
                  std::invalid_argument);
  CHECK_THROWS_AS(TimePath({}, {Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)}),
                  std::invalid_argument);
}

TEST_CASE("SampleTimes is the fixed rate plus the exact end", "[trajectory]") {
  const std::vector<double> times = SampleTimes(0.025, 100.0);
  REQUIRE(times == std::vector<double>{0.0, 0.01, 0.02, 0.025});
  CHECK(SampleTimes(0.03, 100.0).size() == 4);  // 0.03 is on the grid: no extra sample
  CHECK_THROWS_AS(SampleTimes(1e6, 1e6), InputError);
  CHECK_THROWS_AS(SampleTimes(1.0, 0.0), InputError);
}

TEST_CASE("a plan is timed in end-effector space without an arm", "[trajectory]") {
  const Plan plan = PickPlan(/*straight_lift=*/true);
  const EndEffectorLimits limits = kLimits;
  const PlanTrajectory timed = TimePlan(plan, limits, std::nullopt);
  REQUIRE(timed.ok);
  CHECK_FALSE(timed.joint_space);
  CHECK(TrajectoryColumns(timed) ==
        std::vector<std::string>{"time_s", "x_m", "y_m", "phi_rad", "finger1_x_m", "finger1_y_m",
                                 "finger2_x_m", "finger2_y_m", "x_m_s", "y_m_s", "phi_rad_s", "plan_time_s"});
  CheckSampledLimits(timed, {"x_m", "y_m", "phi_rad"},
                     {limits.max_linear_speed, limits.max_linear_speed, limits.max_angular_speed},
                     {limits.max_linear_acceleration, limits.max_linear_acceleration,
                      limits.max_angular_acceleration});

  const std::vector<std::vector<double>> rows = Sample(timed, 100.0);
  for (const auto& row : rows) {
    REQUIRE(std::hypot(row[6] - row[4], row[7] - row[5]) == Approx(plan.delta).epsilon(1e-12));
  }
  for (std::size_t c = 8; c < 11; ++c) {
    CHECK(rows.front()[c] == 0.0);
    CHECK(rows.back()[c] == 0.0);
  }
  REQUIRE(timed.waypoint_times.size() == plan.waypoints.size());
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const std::vector<double> row = TrajectoryRow(timed, timed.waypoint_times[i]);
    REQUIRE(row[4] == Approx(plan.waypoints[i].fingers[0].x()).margin(1e-12));
    REQUIRE(row[5] == Approx(plan.waypoints[i].fingers[0].y()).margin(1e-12));
    REQUIRE(row[6] == Approx(plan.waypoints[i].fingers[1].x()).margin(1e-12));
    REQUIRE(row[7] == Approx(plan.waypoints[i].fingers[1].y()).margin(1e-12));
  }
}

TEST_CASE("end-effector limits are the caller's", "[trajectory]") {
  const Plan plan = PickPlan(true);
  EndEffectorLimits slow = kLimits;
  slow.max_linear_speed = 0.01;
  slow.max_angular_speed = 0.2;
  const double fast = TimePlan(plan, kLimits, std::nullopt).trajectory.duration();
  const PlanTrajectory timed = TimePlan(plan, slow, std::nullopt);
  CHECK(timed.trajectory.duration() > fast);
  CHECK(timed.stretch.added_time == Approx(timed.trajectory.duration() - plan.waypoints.back().t));
  CheckSampledLimits(timed, {"x_m", "y_m", "phi_rad"}, {0.01, 0.01, 0.2}, {0.2, 0.2, 4.0});
}

TEST_CASE("a plan the arm can follow is timed in joint space", "[trajectory]") {
  const Plan plan = PickPlan(/*straight_lift=*/false);
  const DdArm arm = TestArm();
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, arm);
  REQUIRE(timed.ok);
  REQUIRE(timed.joint_space);
  CHECK(timed.arm.p_WB == kPole);
  CHECK(TrajectoryColumns(timed)[11] == "theta2_rad_s");
  CHECK(TrajectoryColumns(timed)[13] == "tau2_nm");
  CHECK(TrajectoryColumns(timed)[14] == "plan_time_s");
  CHECK(TrajectoryColumns(timed).back() == "step_kind");
  CheckSampledLimits(timed, {"theta1_rad", "theta2_rad"}, {1.0, 1.5}, {4.0, 5.0});

  const std::vector<std::vector<double>> rows = Sample(timed, 100.0);
  const std::size_t v1 = ColumnIndex(timed, "theta1_rad_s"),
                    v2 = ColumnIndex(timed, "theta2_rad_s");
  CHECK(rows.front()[v1] == 0.0);
  CHECK(rows.front()[v2] == 0.0);
  CHECK(rows.back()[v1] == 0.0);
  CHECK(rows.back()[v2] == 0.0);
  CHECK(rows.back()[0] == timed.trajectory.duration());

  // Through every waypoint: the arm's fingers are the plan's at the waypoint times.
  const std::size_t t1 = ColumnIndex(timed, "theta1_rad"), t2 = ColumnIndex(timed, "theta2_rad");
  std::vector<std::vector<double>> at_waypoints;
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const std::vector<double> row = TrajectoryRow(timed, timed.waypoint_times[i]);
    at_waypoints.push_back(row);
    REQUIRE(row[4] == Approx(plan.waypoints[i].fingers[0].x()).margin(1e-12));
    REQUIRE(row[5] == Approx(plan.waypoints[i].fingers[0].y()).margin(1e-12));
    REQUIRE(row[6] == Approx(plan.waypoints[i].fingers[1].x()).margin(1e-12));
    REQUIRE(row[7] == Approx(plan.waypoints[i].fingers[1].y()).margin(1e-12));
  }
  // Waypoints 0..20 tip about the base: both joints turn together, by -0.5 in all.
  for (std::size_t i = 1; i <= 20; ++i) {
    const double d1 = at_waypoints[i][t1] - at_waypoints[0][t1];
    const double d2 = at_waypoints[i][t2] - at_waypoints[0][t2];
    REQUIRE(d1 == Approx(d2).margin(1e-12));
  }
  CHECK(at_waypoints[20][t1] - at_waypoints[0][t1] == Approx(-0.5));
  // Waypoints 20..45 regrasp about finger 1: theta1 holds still all the way, between
  // waypoints too, while theta2 turns by 0.8.
  const double regrasp_start = timed.waypoint_times[20], regrasp_end = timed.waypoint_times[45];
  for (const auto& row : rows) {
    if (row[0] >= regrasp_start && row[0] <= regrasp_end) {
      REQUIRE(row[t1] == Approx(at_waypoints[20][t1]).margin(1e-12));
    }
  }
  CHECK(at_waypoints[45][t2] - at_waypoints[20][t2] == Approx(0.8));
  // The lift on the circle is M1 alone.
  CHECK(at_waypoints[55][t2] == Approx(at_waypoints[45][t2]).margin(1e-12));
  CHECK(at_waypoints[55][t1] - at_waypoints[45][t1] == Approx(-0.2));
}

TEST_CASE("a straight-up lift is out of this arm's reach, and said so", "[trajectory]") {
  const Plan plan = PickPlan(/*straight_lift=*/true);
  const DdArm arm = TestArm();
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, arm);
  REQUIRE_FALSE(timed.ok);
  // The first lift waypoint whose finger 1 is more than the tolerance off the circle.
  int expected = -1;
  for (std::size_t i = 0; i < plan.waypoints.size() && expected < 0; ++i) {
    const double off = (plan.waypoints[i].fingers[0] - kPole).norm() - arm.link_a;
    if (std::abs(off) > arm.reach_tolerance) expected = static_cast<int>(i);
  }
  REQUIRE(expected > 45);
  CHECK(timed.failed_waypoint == expected);
  const std::string& reason = timed.reason;
  INFO(reason);
  CHECK(reason.find("waypoint " + std::to_string(expected) + " (step 3, lift)") == 0);
  CHECK(reason.find("out of the arm's reach by") != std::string::npos);
  CHECK(reason.find("cannot lift straight up") != std::string::npos);
  CHECK(reason.find('\n') == std::string::npos);
}

TEST_CASE("a waypoint beyond a joint limit is reported with the joint", "[trajectory]") {
  const Plan plan = PickPlan(false);
  DdArm arm = TestArm();
  // theta2 is 0.2, -0.3 after the tip, 0.5 after the regrasp: the regrasp passes 0.4.
  arm.theta2 = JointLimits{-0.5, 0.4, 1.0, 4.0};
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, arm);
  REQUIRE_FALSE(timed.ok);
  INFO(timed.reason);
  CHECK(timed.reason.find("theta2") != std::string::npos);
  CHECK(timed.reason.find("(step 2, regrasp)") != std::string::npos);
  CHECK(timed.failed_waypoint > 20);
}

TEST_CASE("a joint path is moved by whole turns to fit the joint range", "[trajectory]") {
  const Plan plan = PickPlan(false);
  DdArm arm = TestArm();
  // theta2 runs from 0.2 - 0.5 to 0.2 + 0.3 here; shifted by one turn it fits.
  arm.theta2 = JointLimits{2 * kPi - 0.5, 2 * kPi + 0.6, 1.0, 4.0};
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, arm);
  REQUIRE(timed.ok);
  CHECK(timed.trajectory.Position(0.0)[1] == Approx(2 * kPi + 0.2));
}

TEST_CASE("a base at a given point makes the tip unreachable when it is not the pole",
          "[trajectory]") {
  const Plan plan = PickPlan(false);
  DdArm arm = TestArm();
  arm.base = ArmBasePlacement::kWorldPoint;
  // Off the pole at right angles to finger 1's start: in reach at first, 1.9 mm off
  // by the end of the tip.
  arm.p_WB = kPole + 0.004 * Vec2(std::sin(2.0), -std::cos(2.0));
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, arm);
  REQUIRE_FALSE(timed.ok);
  INFO(timed.reason);
  CHECK(timed.reason.find("(step 1, tip) is out of the arm's reach") != std::string::npos);
  CHECK(timed.failed_waypoint > 1);
  CHECK(timed.failed_waypoint < 20);
}

TEST_CASE("plans that cannot be timed are outcomes, not errors", "[trajectory]") {
  Plan plan = PickPlan(false);
  SECTION("not solved") {
    plan.status = PlanStatus::kInfeasible;
    plan.reason = "no antipodal pair";
    const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, std::nullopt);
    CHECK_FALSE(timed.ok);
    CHECK(timed.reason.find("'infeasible' (no antipodal pair)") != std::string::npos);
  }
  SECTION("first_pole with no tip step") {
    for (PlanStep& step : plan.steps) {
      if (step.kind == StepKind::kTip) step.kind = StepKind::kRegrasp;
    }
    const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, TestArm());
    CHECK_FALSE(timed.ok);
    CHECK(timed.reason.find("no tip step") != std::string::npos);
  }
}

TEST_CASE("malformed plans throw InputError naming the field", "[trajectory]") {
  Plan plan = PickPlan(false);
  SECTION("fingers not delta apart") {
    plan.waypoints[7].fingers[1] += Vec2(0.001, 0.0);
    try {
      TimePlan(plan, EndEffectorLimits{}, std::nullopt);
      FAIL("no throw");
    } catch (const InputError& e) {
      CHECK(e.kind() == InputErrorKind::kInvalidData);
      CHECK(std::string(e.what()).find("waypoints[7].fingers") == 0);
    }
  }
  SECTION("step index out of range") {
    plan.waypoints[3].step = 99;
    CHECK_THROWS_WITH(TimePlan(plan, EndEffectorLimits{}, std::nullopt),
                      Catch::Contains("waypoints[3].step"));
  }
  SECTION("no waypoints") {
    plan.waypoints.clear();
    CHECK_THROWS_AS(TimePlan(plan, EndEffectorLimits{}, std::nullopt), InputError);
  }
}

TEST_CASE("phi is unwrapped along the plan", "[trajectory]") {
  PlanBuilder b(0.05);
  b.Step(StepKind::kApproach);
  b.Add(Vec2(0, 0.05), 3.0);
  b.Regrasp(0.6, 10);  // through +pi: atan2 jumps to -pi, the path must not
  const PlanTrajectory timed = TimePlan(b.plan(), kLimits, std::nullopt);
  REQUIRE(timed.ok);
  CHECK(timed.trajectory.Position(timed.trajectory.duration())[2] == Approx(3.6));
  CHECK(timed.trajectory.PeakSpeed()[2] <= 1.0 + 1e-9);
}

TEST_CASE("the CSV is deterministic, with units in the header and no negative zeros",
          "[trajectory]") {
  const PlanTrajectory timed = TimePlan(PickPlan(false), EndEffectorLimits{}, TestArm());
  REQUIRE(timed.ok);
  const std::string csv = TrajectoryCsv(timed, 100.0);
  CHECK(csv == TrajectoryCsv(TimePlan(PickPlan(false), EndEffectorLimits{}, TestArm()), 100.0));
  CHECK(csv.rfind("time_s,x_m,y_m,phi_rad,finger1_x_m,finger1_y_m,finger2_x_m,finger2_y_m,"
                  "theta1_rad,theta2_rad,theta1_rad_s,theta2_rad_s,tau1_nm,tau2_nm,plan_time_s,"
                  "step_index,step_kind\n0.000000,",
                  0) == 0);
  CHECK(csv.find("-0.000000000,") == std::string::npos);
  CHECK(csv.find("-0.000000000\n") == std::string::npos);
  std::istringstream body(csv.substr(csv.find('\n') + 1));
  for (std::string line; std::getline(body, line);) {
    // Numbers but the last column, the step's word.
    const std::size_t last = line.rfind(',');
    REQUIRE(line.substr(0, last).find_first_not_of("0123456789.,-") == std::string::npos);  // no exponents, nan, inf
    const std::string kind = line.substr(last + 1);
    REQUIRE((kind == "approach" || kind == "tip" || kind == "regrasp" || kind == "lift"));
  }
  const std::size_t lines = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n'));
  CHECK(lines == 1 + SampleTimes(timed.trajectory.duration(), 100.0).size());
}

TEST_CASE("the plan's times are the time law: within the limits none is stretched", "[trajectory]") {
  Plan plan = PickPlan(/*straight_lift=*/true);
  for (Waypoint& w : plan.waypoints) w.t *= 40;  // 0.2 s a waypoint: well within the limits
  const PlanTrajectory timed = TimePlan(plan, kLimits, std::nullopt);
  const PlanTrajectory unlimited = TimePlan(PickPlan(true), EndEffectorLimits{}, std::nullopt);
  CHECK(unlimited.stretch.stretched == 0);  // no arm, no limits given: the plan's times
  CHECK(unlimited.waypoint_times.back() == PickPlan(true).waypoints.back().t);
  REQUIRE(timed.ok);
  CHECK(timed.stretch.stretched == 0);
  CHECK(timed.stretch.added_time == 0.0);
  CHECK(timed.stretch.intervals == static_cast<int>(plan.waypoints.size()) - 1);
  REQUIRE(timed.waypoint_times.size() == plan.waypoints.size());
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    REQUIRE(timed.waypoint_times[i] == plan.waypoints[i].t);  // to the bit
    const std::vector<double> row = TrajectoryRow(timed, plan.waypoints[i].t);
    REQUIRE(row[4] == Approx(plan.waypoints[i].fingers[0].x()).margin(1e-12));
    REQUIRE(row[7] == Approx(plan.waypoints[i].fingers[1].y()).margin(1e-12));
    REQUIRE(row.back() == plan.waypoints[i].t);  // plan_time_s
  }
  // A constant-speed stretch is the straight line at the plan's speed: the tip's phi
  // turns at 0.025 rad per 0.2 s between its waypoints.
  const double mid = 0.5 * (plan.waypoints[5].t + plan.waypoints[6].t);
  CHECK(timed.trajectory.Velocity(mid)[2] == Approx(-0.5 / 20 / 0.2).epsilon(1e-9));
}

TEST_CASE("only an interval that breaks a limit is stretched, to the least that keeps it", "[trajectory]") {
  // 1 mm per 0.1 s (0.01 m/s), but 5 mm in interval 5; limit 0.02 m/s. Interval 5's
  // knot velocities stay 0.01 m/s (at most the smaller slope), so its cubic's speed
  // peaks mid-way at 1.5 dq / h - (v0 + v1) / 4 = 0.02: h = 0.0075 / 0.025 = 0.3 s.
  std::vector<Eigen::VectorXd> points;
  std::vector<double> times;
  double q = 0.0;
  for (int k = 0; k <= 10; ++k) {
    points.push_back(Eigen::VectorXd::Constant(1, q));
    times.push_back(0.1 * k);
    q += k == 5 ? 0.005 : 0.001;
  }
  const CoordinateLimits limits{Eigen::VectorXd::Constant(1, 0.02), Eigen::VectorXd::Constant(1, 1.0)};
  StretchReport report;
  const TimedPath timed = TimeAtPlanTimes(points, times, limits, &report);
  const std::vector<double>& t = timed.point_times;
  CHECK(report.intervals == 10);
  CHECK(report.stretched == 1);
  CHECK(report.common_scale == 0.0);
  CHECK(t[6] - t[5] == Approx(0.3).epsilon(1e-6));
  CHECK(report.added_time == Approx(0.2).epsilon(1e-5));
  CHECK(report.largest_factor == Approx(3.0).epsilon(1e-5));
  for (int k = 0; k < 10; ++k) {
    if (k != 5) CHECK(t[k + 1] - t[k] == Approx(0.1).epsilon(1e-12));
  }
  CHECK(timed.trajectory.PeakSpeed()[0] <= 0.02 * (1 + 1e-8));
  CHECK(timed.trajectory.PeakSpeed()[0] >= 0.02 * (1 - 1e-6));  // the least stretch: at the limit
  CHECK_THROWS_AS(TimeAtPlanTimes(points, std::vector<double>(3, 0.0), limits), std::invalid_argument);
  std::vector<double> back = times;
  back[4] = 0.25;  // before waypoint 3
  CHECK_THROWS_AS(TimeAtPlanTimes(points, back, limits), std::invalid_argument);
}

TEST_CASE("a trajectory CSV reads back as written; bad files are one-line errors naming the line", "[trajectory]") {
  const PlanTrajectory timed = TimePlan(PickPlan(false), EndEffectorLimits{}, TestArm());
  REQUIRE(timed.ok);
  const std::string csv = TrajectoryCsv(timed, 100.0);
  const TrajectorySamples samples = ParseTrajectoryCsv(csv, "t.csv");
  const std::vector<double> times = SampleTimes(timed.trajectory.duration(), 100.0);
  REQUIRE(samples.time.size() == times.size());
  const std::size_t plan_time = ColumnIndex(timed, "plan_time_s");
  for (std::size_t i = 0; i < times.size(); ++i) {
    const std::vector<double> row = TrajectoryRow(timed, times[i]);
    REQUIRE(samples.time[i] == Approx(times[i]).margin(5e-7));
    REQUIRE(samples.plan_time[i] == Approx(row[plan_time]).margin(5e-7));
    REQUIRE(samples.fingers[i][0].x() == Approx(row[4]).margin(5e-10));
    REQUIRE(samples.fingers[i][1].y() == Approx(row[7]).margin(5e-10));
  }
  const auto error = [](const std::string& text) {
    try {
      ParseTrajectoryCsv(text, "t.csv");
    } catch (const InputError& e) {
      CHECK(e.kind() == InputErrorKind::kInvalidData);
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string header = "time_s,finger1_x_m,finger1_y_m,finger2_x_m,finger2_y_m,plan_time_s\n";
  CHECK(error("time_s,finger1_x_m\n0,1\n").find("no column 'plan_time_s'") != std::string::npos);
  CHECK(error(header + "0,0,0,0.05,0,0\n0.01,0,0,0.05\n").find("t.csv: line 3: 4 values") == 0);
  CHECK(error(header + "0,0,0,0.05,0,0\n0.01,0,x,0.05,0,0.01\n").find("line 3: 'x' is not a finite number") != std::string::npos);
  CHECK(error(header + "0,0,0,0.05,0,0\n0,0,0,0.05,0,0\n").find("line 3: time_s must start at 0 and increase") != std::string::npos);
  CHECK(error(header + "0,0,0,0.05,0,0.5\n0.01,0,0,0.05,0,0.4\n").find("plan_time_s must not decrease") != std::string::npos);
  CHECK(error(header).find("no samples") != std::string::npos);
  CHECK(error("").find("empty") != std::string::npos);
}

// A plank held on both fingers (each under it, pushing up), carried by M1 alone along
// the arm's circle with phi = 0: finger 1 at J = L_a (cos a, sin a), the CoM kHeldArm
// right of finger 1. Whatever the two fingers share, they carry the plank's weight W
// and its moment, so the end-effector bears (0, -W) and -kHeldArm W about finger 1.
constexpr double kHeldMass = 0.2, kHeldArm = 0.005, kHeldDelta = 0.05;
Plan HeldPlankPlan() {
  PlanBuilder b(kHeldDelta);
  b.Step(StepKind::kLift);
  Plan& plan = b.plan();
  plan.mass = kHeldMass;
  plan.com = Vec2(kHeldArm, 0.03);
  for (int k = 0; k < 10; ++k) {
    const double a = 1.0 + 0.05 * k;
    b.Add(0.05 * Vec2(std::cos(a), std::sin(a)), 0.0);
    Waypoint& w = plan.waypoints.back();
    const Vec2 f1 = w.fingers[0];
    w.object_pose = Vec3(f1.x(), f1.y(), 0.0);
    // The contacts are on the plank's underside, 2 mm above the fingers' centres.
    w.contacts = {PlanContact{Body::kFinger1, f1 + Vec2(0, 0.002), Vec2(0, 1), 0.5},
                  PlanContact{Body::kFinger2, w.fingers[1] + Vec2(0, 0.002), Vec2(0, 1), 0.5}};
  }
  return plan;
}

DdArm MassiveArm() {
  DdArm arm = TestArm();
  arm.base = ArmBasePlacement::kWorldPoint;
  arm.end_effector = PartMass{0.03, Vec2(0.025, 0.0)};
  arm.link_a_mass = PartMass{0.01, Vec2(0.025, 0.0)};
  return arm;
}

// The closed form: tau1 = (W + m_E g) L_a cos a + m_a g 0.025 cos a, tau2 = kHeldArm W + m_E g 0.025.
Vec2 HeldPlankTorque(double a) {
  const double g = kStandardGravity, weight = kHeldMass * g;
  return Vec2((weight + 0.03 * g) * 0.05 * std::cos(a) + 0.01 * g * 0.025 * std::cos(a),
              kHeldArm * weight + 0.03 * g * 0.025);
}

TEST_CASE("joint torques of a held plank match the closed form at every waypoint", "[trajectory][torque]") {
  const Plan plan = HeldPlankPlan();
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, MassiveArm());
  REQUIRE(timed.ok);
  REQUIRE(timed.waypoint_torques.size() == plan.waypoints.size());
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k) {
    const Vec2 expected = HeldPlankTorque(1.0 + 0.05 * static_cast<double>(k));
    INFO("waypoint " << k);
    CHECK(timed.waypoint_torques[k][0] == Approx(expected[0]).epsilon(1e-9));
    CHECK(timed.waypoint_torques[k][1] == Approx(expected[1]).epsilon(1e-9));
    // The fingers' forces themselves: up, summing to the weight.
    const FingerForces forces = WaypointFingerForces(plan, static_cast<int>(k));
    REQUIRE(forces.balanced);
    CHECK((forces.f_W[0] + forces.f_W[1]).y() == Approx(kHeldMass * kStandardGravity).epsilon(1e-9));
  }
  const std::size_t tau1 = ColumnIndex(timed, "tau1_nm"), tau2 = ColumnIndex(timed, "tau2_nm");
  const std::size_t step = ColumnIndex(timed, "step_index");
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k) {
    const std::vector<double> row = TrajectoryRow(timed, timed.waypoint_times[k]);
    CHECK(row[tau1] == Approx(timed.waypoint_torques[k][0]).epsilon(1e-12));
    CHECK(row[tau2] == Approx(timed.waypoint_torques[k][1]).epsilon(1e-12));
    CHECK(row[step] == 0.0);
  }
  // Between waypoints the torque is linear in plan time.
  for (std::size_t k = 0; k + 1 < plan.waypoints.size(); ++k) {
    const double t = 0.3 * timed.waypoint_times[k] + 0.7 * timed.waypoint_times[k + 1];
    const double u = (PlanTimeAt(timed, t) - timed.plan_times[k]) / (timed.plan_times[k + 1] - timed.plan_times[k]);
    const Vec2 expected = timed.waypoint_torques[k] + u * (timed.waypoint_torques[k + 1] - timed.waypoint_torques[k]);
    CHECK(TorqueAt(timed, t)[0] == Approx(expected[0]).epsilon(1e-12));
    CHECK(TorqueAt(timed, t)[1] == Approx(expected[1]).epsilon(1e-12));
  }
  const Vec2 peak = PeakTorques(timed.waypoint_torques);
  CHECK(peak[0] == Approx(HeldPlankTorque(1.0)[0]).epsilon(1e-9));  // cos a falls along the path
  CHECK_FALSE(FindTorqueExcess(plan, timed.arm, timed.waypoint_torques));
}

TEST_CASE("the torque check names the first waypoint over the limit", "[trajectory][torque]") {
  const Plan plan = HeldPlankPlan();
  DdArm arm = MassiveArm();
  // Between waypoints 3 and 4's M1 torques (M2's is below both): waypoints 0 to 3 are over it.
  arm.motors.torque_limit = 0.5 * (HeldPlankTorque(1.15)[0] + HeldPlankTorque(1.2)[0]);
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, arm);
  REQUIRE(timed.ok);
  const std::optional<TorqueExcess> excess = FindTorqueExcess(plan, timed.arm, timed.waypoint_torques);
  REQUIRE(excess);
  REQUIRE(HeldPlankTorque(1.0)[1] < arm.motors.torque_limit);
  CHECK(excess->waypoint == 0);
  CHECK(excess->motor == 0);
  CHECK(excess->count == 4);
  CHECK(excess->torque == Approx(HeldPlankTorque(1.0)[0]).epsilon(1e-9));
  CHECK(excess->reason.rfind("waypoint 0 (step 0, lift): M1 needs ", 0) == 0);
  CHECK(excess->reason.find("over the arm's") != std::string::npos);
}

TEST_CASE("a joint-space CSV has step and torque columns and reads back", "[trajectory][torque]") {
  const Plan plan = HeldPlankPlan();
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, MassiveArm());
  REQUIRE(timed.ok);
  const std::string csv = TrajectoryCsv(timed, 200.0);
  CHECK(csv.rfind("time_s,", 0) == 0);
  CHECK(csv.find(",tau1_nm,tau2_nm,plan_time_s,step_index,step_kind\n") != std::string::npos);
  CHECK(csv.find(",0,lift\n") != std::string::npos);
  const TrajectorySamples samples = ParseTrajectoryCsv(csv, "held.csv");
  CHECK(samples.time.size() == SampleTimes(timed.trajectory.duration(), 200.0).size());
  CHECK(samples.fingers.back()[0].x() == Approx(plan.waypoints.back().fingers[0].x()).margin(1e-9));
}

TEST_CASE("a waypoint that nothing holds has no torques", "[trajectory][torque]") {
  Plan plan = HeldPlankPlan();
  plan.waypoints[4].contacts.pop_back();  // finger 1 alone, frictionless, off the CoM: it topples
  plan.waypoints[4].contacts[0].mu = 0.0;
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, MassiveArm());
  CHECK_FALSE(timed.ok);
  CHECK(timed.reason.rfind("waypoint 4 (step 0, lift): no finger forces", 0) == 0);
}

}  // namespace
}  // namespace tippick
