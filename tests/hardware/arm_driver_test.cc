#include "tippick/hardware/arm_driver.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "hardware/fake_arm.h"
#include "tippick/io/arm_file.h"

namespace tippick {
namespace {

JointLimits Range(double min, double max) {
  JointLimits joint;
  joint.min = min;
  joint.max = max;
  return joint;
}

DriverLimits TestLimits() {
  DriverLimits limits;  // torque 0.5 N m, kp 2 N m/rad, kd 0.05 N m s/rad
  limits.theta1 = Range(0.0, kPi);
  limits.theta2 = Range(-kPi, kPi);
  return limits;
}

Clock FakeClock(const fake::FakeArm& arm) {
  return [&arm] { return arm.time; };
}

// The nearest point to q_sp of the safe set {x in [min, max] : kp |x - q| + kd |w| <=
// limit}, by enumerating the candidates (q_sp itself or an end of either interval) and
// keeping the nearest feasible one; nullopt when the set is empty.
std::optional<double> NearestSafe(double q_sp, double q, double w, const JointLimits& j, double kp,
                                  double kd, double limit) {
  const double h = (limit - kd * std::abs(w)) / kp;
  std::optional<double> best;
  for (const double x : {q_sp, j.min, j.max, q - h, q + h}) {
    const bool ok =
        x >= j.min && x <= j.max && kp * std::abs(x - q) + kd * std::abs(w) <= limit * (1 + 1e-12);
    if (ok && (!best || std::abs(x - q_sp) < std::abs(*best - q_sp))) best = x;
  }
  return best;
}

TEST_CASE("arm driver: the set point clamp in closed form", "[hardware]") {
  const JointLimits j = Range(0.0, kPi);
  // At rest the window is torque_limit / kp = 0.25 rad either side.
  CHECK(ClampSetpoint(2.0, 1.0, 0.0, j, 2.0, 0.05, 0.5).value == Approx(1.25));
  CHECK(ClampSetpoint(-2.0, 1.0, 0.0, j, 2.0, 0.05, 0.5).value == Approx(0.75));
  // Moving at 4 rad/s the damping takes 0.2 N m: (0.5 - 0.2) / 2 = 0.15 rad.
  CHECK(ClampSetpoint(2.0, 1.0, -4.0, j, 2.0, 0.05, 0.5).value == Approx(1.15));
  // Damping alone at the limit or beyond: the set point is the measured angle.
  CHECK(ClampSetpoint(2.0, 1.0, 12.0, j, 2.0, 0.05, 0.5).value == 1.0);
  // The joint range: beyond max, clamped to it when the window allows.
  CHECK(ClampSetpoint(4.0, 3.0, 0.0, j, 2.0, 0.05, 0.5).value == kPi);
  // A joint outside its range goes back no faster than the window.
  CHECK(ClampSetpoint(kPi, kPi + 1.0, 0.0, j, 2.0, 0.05, 0.5).value == Approx(kPi + 0.75));
  // Inside both: sent as asked, not clamped.
  const SafeSetpoint inside = ClampSetpoint(1.1, 1.0, 0.5, j, 2.0, 0.05, 0.5);
  CHECK(inside.value == 1.1);
  CHECK(!inside.clamped);
  CHECK(ClampSetpoint(2.0, 1.0, 0.0, j, 2.0, 0.05, 0.5).clamped);
}

TEST_CASE("arm driver: the clamp is the nearest safe set point found by enumeration",
          "[hardware]") {
  std::mt19937 rng(500);
  std::uniform_real_distribution<double> angle(-4.0, 4.0), speed(-15.0, 15.0), gain(0.1, 5.0),
      damping(0.0, 0.2);
  int nonempty = 0;
  for (int i = 0; i < 20000; ++i) {
    const double a = angle(rng), b = angle(rng);
    const JointLimits j = Range(std::min(a, b), std::max(a, b) + 1e-3);
    const double q_sp = angle(rng), q = angle(rng), w = speed(rng), kp = gain(rng),
                 kd = damping(rng);
    const SafeSetpoint s = ClampSetpoint(q_sp, q, w, j, kp, kd, 0.5);
    // Whatever happens, the command asks for no more torque than the limit allows
    // beyond the damping the motion itself causes.
    REQUIRE(kp * std::abs(s.value - q) <= std::max(0.0, 0.5 - kd * std::abs(w)) + 1e-12);
    const std::optional<double> nearest = NearestSafe(q_sp, q, w, j, kp, kd, 0.5);
    if (nearest) {
      ++nonempty;
      REQUIRE(s.value == Approx(*nearest).margin(1e-12));
      REQUIRE(s.clamped == (s.value != q_sp));
    }
  }
  CHECK(nonempty > 2000);
}

TEST_CASE(
    "arm driver: Start sets the gains with Ki = 0 and the controllers' timeout then reads the arm",
    "[hardware]") {
  fake::FakeArm arm;
  arm.motors[0].q = 0.3;
  arm.motors[1].q = -1.2;
  ArmDriver driver(arm, TestLimits(), {}, FakeClock(arm));
  const ArmState state = driver.Start();
  for (const fake::Motor& m : arm.motors) {
    CHECK(m.kp == Approx(2.0));
    CHECK(m.ki == 0.0);
    CHECK(m.kd == Approx(0.05));
    CHECK(m.timeout == Approx(0.25));
    CHECK(m.set_points == 0);  // Start moves nothing
  }
  CHECK(state.fresh);
  CHECK(state.q[0] == Approx(0.3));
  CHECK(state.q[1] == Approx(-1.2));
}

TEST_CASE(
    "arm driver: a far set point reaches the joint limits and never asks for more than the torque "
    "limit",
    "[hardware]") {
  fake::FakeArm arm;
  const DriverLimits limits = TestLimits();
  ArmDriver driver(arm, limits, {}, FakeClock(arm));
  driver.Start();
  bool clamped_on_the_way = false;
  ArmState state;
  while (arm.time < 3.0) {
    state = driver.Command(Vec2(10.0, -10.0));
    clamped_on_the_way = clamped_on_the_way || state.clamped;
  }
  CHECK(clamped_on_the_way);
  CHECK(state.q[0] == Approx(kPi).margin(1e-3));
  CHECK(state.q[1] == Approx(-kPi).margin(1e-3));
  // At the limits, inside them: a repeated set point is moved inwards by float ulps (the
  // set-point echo's tag), at most 255 of them.
  CHECK(state.q_sent[0] <= kPi);
  CHECK(state.q_sent[0] == Approx(kPi).margin(1e-4));
  CHECK(state.q_sent[1] >= -kPi);
  CHECK(state.q_sent[1] == Approx(-kPi).margin(1e-4));
  const double window = ArmDriver::kWindowShare * limits.torque_limit;
  for (const fake::Motor& m : arm.motors) {
    // The window was hit (the arm accelerated at its edge) and never exceeded; the
    // margin is the float rounding of the angles on the wire.
    CHECK(m.worst_torque_at_set > 0.99 * window);
    CHECK(m.worst_torque_at_set <= window + 1e-5);
  }
  // The sensed torques are the motors' own, as last replied.
  CHECK(state.torque[0] == Approx(arm.motors[0].Torque()).margin(1e-6));
  // Within the range and the window the set point goes out as asked.
  state = driver.Command(Vec2(kPi - 0.1, -kPi + 0.05));
  CHECK(!state.clamped);
  // As sent on the wire: single-precision floats.
  CHECK(state.q_sent[0] == static_cast<float>(kPi - 0.1));
  CHECK(state.q_sent[1] == static_cast<float>(-kPi + 0.05));
}

TEST_CASE("arm driver: commanding every controller_timeout / 2 keeps the motors from coasting",
          "[hardware]") {
  fake::FakeArm arm;
  {
    ArmDriver driver(arm, TestLimits(), {}, FakeClock(arm));
    driver.Start();
    for (int i = 0; i < 20; ++i) {
      driver.Command(Vec2(0.5, 0.0));
      for (const fake::Motor& m : arm.motors) REQUIRE(!m.coasting);
      arm.Advance(0.5 * driver.limits().controller_timeout_s);
    }
    // The controllers' own timeout: a host that stops leaves the motors coasting.
    arm.Advance(0.2);
    for (const fake::Motor& m : arm.motors) CHECK(m.coasting);
    CHECK(arm.motors[0].coasts == 0);
  }
  // The destructor sent ctrl_coast to every module, kCoastRepeats times, last.
  for (const fake::Motor& m : arm.motors) CHECK(m.coasts == ArmDriver::kCoastRepeats);
  CHECK(arm.received.back().sub_id == 2);
}

TEST_CASE(
    "arm driver: silence is found reply_timeout after the first unanswered request and coasts the "
    "motors",
    "[hardware]") {
  fake::FakeArm arm;
  const DriverLimits limits = TestLimits();
  const double period = 0.01;  // the caller's command period
  ArmDriver driver(arm, limits, {}, FakeClock(arm));
  driver.Start();
  std::optional<DeviceError> error;
  for (int i = 0; i < 1000 && !error; ++i) {
    if (arm.time > 0.2) arm.answering = {{false, false}};
    try {
      driver.Command(Vec2(0.4, 0.2));
    } catch (const DeviceError& e) {
      error = e;
    }
    arm.Advance(period);
  }
  REQUIRE(error);
  CHECK(error->kind() == DeviceErrorKind::kNotResponding);
  CHECK(error->device() == "fake-arm");
  REQUIRE(arm.first_ignored > 0.2);
  for (const fake::Motor& m : arm.motors) {
    CHECK(m.coasting);
    CHECK(m.coasts == ArmDriver::kCoastRepeats);
    const double detection = m.first_coast - arm.first_ignored;
    INFO("detected after " << detection << " s");
    CHECK(detection >= limits.reply_timeout_s);
    CHECK(detection <= limits.reply_timeout_s + period + 0.001 + 1e-9);
  }
  // Stopped for good: a later command throws again and sends nothing.
  const int set_points = arm.motors[0].set_points;
  CHECK_THROWS_AS(driver.Command(Vec2(0.4, 0.2)), DeviceError);
  CHECK(arm.motors[0].set_points == set_points);
}

TEST_CASE(
    "arm driver: a caller pausing past reply_timeout on a sound line is not taken for silence",
    "[hardware]") {
  fake::FakeArm arm;
  ArmDriver driver(arm, TestLimits(), {}, FakeClock(arm));
  driver.Start();
  arm.answering = {{false, false}};  // one request goes unanswered...
  CHECK(!driver.Command(Vec2(0.1, 0.1)).fresh);
  arm.answering = {{true, true}};
  arm.Advance(1.0);  // ...and the caller sleeps twice reply_timeout_s
  const ArmState state = driver.Command(Vec2(0.1, 0.1));
  CHECK(state.fresh);
  CHECK(arm.motors[0].coasts == 0);
}

TEST_CASE("arm driver: Start fails after reply_timeout when a module is silent and names it",
          "[hardware]") {
  fake::FakeArm arm;
  arm.answering = {{true, false}};
  const DriverLimits limits = TestLimits();
  ArmDriver driver(arm, limits, {}, FakeClock(arm));
  try {
    driver.Start();
    FAIL("Start succeeded without module 1");
  } catch (const DeviceError& e) {
    CHECK(e.kind() == DeviceErrorKind::kNotResponding);
    const std::string what = e.what();
    CHECK(what.find("fake-arm: motor module 1 not responding") == 0);
  }
  CHECK(arm.time >= limits.reply_timeout_s);
  CHECK(arm.time <= limits.reply_timeout_s + 0.001 + 1e-9);
  for (const fake::Motor& m : arm.motors) CHECK(m.coasts == ArmDriver::kCoastRepeats);
  CHECK_THROWS_AS(driver.Command(Vec2::Zero()), DeviceError);
}

TEST_CASE("arm driver: noise between replies is survived while a garbling line stops the arm",
          "[hardware]") {
  fake::FakeArm arm;
  const DriverLimits limits = TestLimits();
  ArmDriver driver(arm, limits, {}, FakeClock(arm));
  arm.noise_share = 0.5;
  driver.Start();
  ArmState state;
  int fresh = 0, commands = 0;
  while (arm.time < 2.0) {
    state = driver.Command(Vec2(1.0, -0.5));
    fresh += state.fresh ? 1 : 0;
    ++commands;
  }
  CHECK(driver.bus().decoder().discarded_bytes() > 1000);
  CHECK(fresh > commands * 9 / 10);
  CHECK(state.q[0] == Approx(1.0).margin(1e-3));
  CHECK(state.q[1] == Approx(-0.5).margin(1e-3));
  // Every reply garbled: the bad frames stop the arm long before the silence would.
  arm.noise_share = 0.0;
  arm.corrupt_replies = true;
  const double garbled_from = arm.time;
  std::optional<DeviceError> error;
  while (!error && arm.time < garbled_from + 2.0) {
    try {
      driver.Command(Vec2(1.0, -0.5));
    } catch (const DeviceError& e) {
      error = e;
    }
    arm.Advance(0.01);
  }
  REQUIRE(error);
  CHECK(error->kind() == DeviceErrorKind::kNotResponding);
  CHECK(std::string(error->what()).find("broken line") != std::string::npos);
  CHECK(arm.motors[0].first_coast - garbled_from < 0.5 * limits.reply_timeout_s);
  for (const fake::Motor& m : arm.motors) CHECK(m.coasting);
}

TEST_CASE("arm driver: limits come from the arm file and bad limits or module ids are refused",
          "[hardware]") {
  const DdArm arm = ReadArmFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/arms/dd_arm.yaml");
  const DriverLimits limits = DriverLimitsFor(arm);
  CHECK(limits.torque_limit == arm.motors.torque_limit);
  CHECK(limits.theta1.min == arm.theta1.min);
  CHECK(limits.theta1.max == arm.theta1.max);
  CHECK(limits.theta2.max == arm.theta2.max);
  fake::FakeArm link;
  const auto refused = [&](DriverLimits l, ArmModules m = {}) {
    CHECK_THROWS_AS(ArmDriver(link, l, m, FakeClock(link)), std::invalid_argument);
  };
  DriverLimits bad = limits;
  bad.kp = 0.0;
  refused(bad);
  bad = limits;
  bad.torque_limit = std::numeric_limits<double>::quiet_NaN();
  refused(bad);
  bad = limits;
  bad.reply_timeout_s = -1.0;
  refused(bad);
  bad = limits;
  bad.theta2 = Range(1.0, 1.0);
  refused(bad);
  refused(limits, ArmModules{3, 3});
  refused(limits, ArmModules{0, 64});
  ArmDriver driver(link, limits, {}, FakeClock(link));
  CHECK_THROWS_AS(driver.Command(Vec2::Zero()), std::logic_error);  // before Start
  driver.Start();
  CHECK_THROWS_AS(driver.Command(Vec2(std::nan(""), 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace tippick
