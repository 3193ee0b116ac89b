#include "hardware/simulated_motor.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <optional>

#include "tippick/hardware/iquart.h"

namespace tippick::hw {
namespace {

namespace angle = iquart::angle;

// The defaults: Kp 20 N m/rad, Ki 0, Kd 0.1 N m s/rad, 0.5 N m.
SimulatedMotorSettings Defaults() { return SimulatedMotorSettings{}; }

TEST_CASE("simulated motor: coasts until the first ctrl_angle, then applies Kp e - Kd w",
          "[execution]") {
  SimulatedMotor motor(Defaults());
  CHECK(motor.coasting());
  const MotorOutput idle = motor.Update(0.3, 1.0, 0.001, 0.001);
  CHECK(idle.demand == 0.0);
  CHECK(idle.applied == 0.0);
  CHECK(motor.max_demand() == 0.0);

  motor.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  CHECK(!motor.coasting());
  CHECK(motor.set_point() == 1.0);
  // 20 (1 - 0.99) - 0.1 * 0.2 = 0.2 - 0.02.
  const MotorOutput out = motor.Update(0.99, 0.2, 0.002, 0.001);
  CHECK(out.demand == Approx(0.18).margin(1e-12));
  CHECK(out.applied == out.demand);
  CHECK(motor.max_demand() == Approx(0.18).margin(1e-12));
  // Moving towards the set point fast enough, the damping wins: 20 * 0.005 - 0.1 * 3 = -0.2.
  CHECK(motor.Update(0.995, 3.0, 0.003, 0.001).demand == Approx(-0.2).margin(1e-12));
}

TEST_CASE("simulated motor: the integral term accumulates e dt and is clamped to limit / Ki",
          "[execution]") {
  SimulatedMotor motor(Defaults());
  motor.OnAngleControlSet(angle::kAngleKi, 2.0f, 0.0);
  motor.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  // Three updates at e = 0.02 rad over 0.01 s: integral 6e-4 rad s; 20 * 0.02 + 2 * 6e-4.
  MotorOutput out;
  for (int i = 1; i <= 3; ++i) out = motor.Update(0.98, 0.0, 0.01 * i, 0.01);
  CHECK(out.demand == Approx(0.4012).margin(1e-9));

  // Kp = 0 isolates the integral: 0.01 rad over 100 s would be 1 rad s, held at 0.5 / 2.
  SimulatedMotor windup(Defaults());
  windup.OnAngleControlSet(angle::kAngleKp, 0.0f, 0.0);
  windup.OnAngleControlSet(angle::kAngleKd, 0.0f, 0.0);
  windup.OnAngleControlSet(angle::kAngleKi, 2.0f, 0.0);
  windup.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  CHECK(windup.Update(0.99, 0.0, 100.0, 100.0).demand == Approx(0.5).margin(1e-9));
  // The clamp keeps the integral at 0.25, so one second at e = -0.01 brings it to 0.24.
  CHECK(windup.Update(1.01, 0.0, 101.0, 1.0).demand == Approx(0.48).margin(1e-9));
  // A coast and a new set point start the integral from zero.
  windup.OnAngleControlSet(angle::kCtrlCoast, std::nullopt, 101.0);
  windup.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 101.0);
  CHECK(windup.Update(0.99, 0.0, 102.0, 1.0).demand == Approx(0.02).margin(1e-9));
}

TEST_CASE("simulated motor: the applied torque saturates at the limit, max_demand keeps the demand",
          "[execution]") {
  SimulatedMotor motor(Defaults());
  motor.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  // 20 N m/rad over 1 rad: 20 N m asked, 0.5 N m exerted.
  const MotorOutput up = motor.Update(0.0, 0.0, 0.001, 0.001);
  CHECK(up.demand == Approx(20.0));
  CHECK(up.applied == 0.5);
  const MotorOutput down = motor.Update(2.5, 0.0, 0.002, 0.001);
  CHECK(down.demand == Approx(-30.0));
  CHECK(down.applied == -0.5);
  CHECK(motor.max_demand() == Approx(30.0));
  // Smaller demands later leave the largest.
  motor.Update(1.0, 0.0, 0.003, 0.001);
  CHECK(motor.max_demand() == Approx(30.0));

  SimulatedMotorSettings strong = Defaults();
  strong.torque_limit = 50.0;
  SimulatedMotor unsaturated(strong);
  unsaturated.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  CHECK(unsaturated.Update(0.0, 0.0, 0.001, 0.001).applied == Approx(20.0));
}

TEST_CASE("simulated motor: ctrl_coast and ctrl_brake stop driving until the next set point",
          "[execution]") {
  SimulatedMotor motor(Defaults());
  motor.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  CHECK(motor.Update(0.9, 0.0, 0.001, 0.001).applied == Approx(0.5));
  motor.OnAngleControlSet(angle::kCtrlCoast, std::nullopt, 0.002);
  CHECK(motor.coasting());
  CHECK(motor.coast_received());
  const MotorOutput coasting = motor.Update(0.0, 0.0, 0.003, 0.001);
  CHECK(coasting.demand == 0.0);
  CHECK(coasting.applied == 0.0);
  // A coasting motor's demand does not count towards the largest.
  CHECK(motor.max_demand() == Approx(2.0));
  motor.OnAngleControlSet(angle::kCtrlAngle, 0.5f, 0.004);
  CHECK(motor.Update(0.49, 0.0, 0.005, 0.001).demand == Approx(0.2).margin(1e-6));

  SimulatedMotor braked(Defaults());
  braked.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  braked.OnAngleControlSet(angle::kCtrlBrake, std::nullopt, 0.001);
  CHECK(braked.coasting());
  CHECK(!braked.coast_received());  // only a ctrl_coast is reported as one
  CHECK(braked.Update(0.0, 0.0, 0.002, 0.001).applied == 0.0);

  // A ctrl_angle without a usable value, or an unknown sub-id, changes nothing.
  braked.OnAngleControlSet(angle::kCtrlAngle, std::nullopt, 0.003);
  braked.OnAngleControlSet(angle::kCtrlAngle, std::numeric_limits<float>::quiet_NaN(), 0.003);
  braked.OnAngleControlSet(angle::kCtrlVelocity, 3.0f, 0.003);
  braked.OnAngleControlSet(63, 3.0f, 0.003);
  CHECK(braked.coasting());
  CHECK(braked.set_point() == 1.0);
}

TEST_CASE(
    "simulated motor: no message for longer than the timeout coasts it, any message keeps it alive",
    "[execution]") {
  SimulatedMotor motor(Defaults());
  CHECK(motor.timeout() == 0.0);
  motor.OnAngleControlSet(angle::kTimeout, 0.5f, 0.0);
  CHECK(motor.timeout() == 0.5);
  motor.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  CHECK(motor.Update(0.99, 0.0, 0.4, 0.001).demand == Approx(0.2).margin(1e-6));
  motor.OnAnyMessage(0.25);  // a get, say: not a set point, yet the module heard from the host
  CHECK(motor.Update(0.99, 0.0, 0.5, 0.001).applied > 0.0);
  CHECK(motor.Update(0.99, 0.0, 0.75, 0.001).applied > 0.0);  // exactly the timeout: still driving
  CHECK(motor.Update(0.99, 0.0, 0.751, 0.001).applied == 0.0);
  CHECK(motor.coasting());
  CHECK(!motor.coast_received());
  // Once timed out, only a set point drives it again.
  motor.OnAnyMessage(1.0);
  CHECK(motor.Update(0.99, 0.0, 1.0, 0.001).applied == 0.0);
  motor.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 1.1);
  CHECK(motor.Update(0.99, 0.0, 1.2, 0.001).applied > 0.0);

  // Without a timeout set, silence never coasts it.
  SimulatedMotor untimed(Defaults());
  untimed.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  CHECK(untimed.Update(0.99, 0.0, 1e6, 0.001).applied > 0.0);
  // A timeout of zero switches it off again.
  motor.OnAngleControlSet(angle::kTimeout, 0.0f, 1.2);
  CHECK(motor.Update(0.99, 0.0, 100.0, 0.001).applied > 0.0);
}

TEST_CASE("simulated motor: negative or non-finite gains and timeouts are refused, valid ones used",
          "[execution]") {
  SimulatedMotor motor(Defaults());
  motor.OnAngleControlSet(angle::kCtrlAngle, 1.0f, 0.0);
  for (const std::uint8_t sub :
       {angle::kAngleKp, angle::kAngleKi, angle::kAngleKd, angle::kTimeout}) {
    for (const std::optional<float> bad :
         {std::optional<float>(-1.0f), std::optional<float>(-0.0001f),
          std::optional<float>(std::numeric_limits<float>::quiet_NaN()),
          std::optional<float>(std::numeric_limits<float>::infinity()), std::optional<float>()}) {
      motor.OnAngleControlSet(sub, bad, 0.0);
    }
  }
  CHECK(motor.timeout() == 0.0);
  // Still Kp 20, Ki 0, Kd 0.1: 20 * 0.01 - 0.1 * 1 over many integration steps.
  MotorOutput out;
  for (int i = 1; i <= 10; ++i) out = motor.Update(0.99, 1.0, 0.1 * i, 0.1);
  CHECK(out.demand == Approx(0.1).margin(1e-9));

  motor.OnAngleControlSet(angle::kAngleKp, 10.0f, 1.0);
  motor.OnAngleControlSet(angle::kAngleKd, 0.0f, 1.0);
  // 10 * 0.01 - 0 * 1.
  CHECK(motor.Update(0.99, 1.0, 1.1, 0.1).demand == Approx(0.1).margin(1e-6));
  motor.OnAngleControlSet(angle::kAngleKd, 0.05f, 1.1);
  CHECK(motor.Update(0.99, 1.0, 1.2, 0.1).demand == Approx(0.05).margin(1e-6));
}

TEST_CASE("simulated motor: the sensed torque is the applied torque times the sensing gain",
          "[execution]") {
  SimulatedMotorSettings s = Defaults();
  s.sensing_gain = 1.2;
  const SimulatedMotor high(s);
  CHECK(high.SensedTorque(0.4) == Approx(0.48));
  CHECK(high.SensedTorque(-0.25) == Approx(-0.3));
  s.sensing_gain = 0.8;
  CHECK(SimulatedMotor(s).SensedTorque(0.5) == Approx(0.4));
  CHECK(SimulatedMotor(Defaults()).SensedTorque(0.37) == 0.37);
}

}  // namespace
}  // namespace tippick::hw
