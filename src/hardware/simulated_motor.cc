#include "simulated_motor.h"

#include <algorithm>
#include <cmath>

namespace tippick::hw {
namespace {

// Type-59 sub-ids the simulated controller acts on (reference/iquart.md).
constexpr std::uint8_t kCtrlBrake = 1;
constexpr std::uint8_t kCtrlCoast = 2;
constexpr std::uint8_t kCtrlAngle = 3;
constexpr std::uint8_t kAngleKp = 5;
constexpr std::uint8_t kAngleKi = 6;
constexpr std::uint8_t kAngleKd = 7;
constexpr std::uint8_t kTimeout = 8;

bool UsableGain(const std::optional<float>& v) { return v && std::isfinite(*v) && *v >= 0.0f; }

}  // namespace

SimulatedMotor::SimulatedMotor(const SimulatedMotorSettings& settings) : settings_(settings) {}

void SimulatedMotor::OnAnyMessage(double t) { last_message_ = t; }

void SimulatedMotor::OnAngleControlSet(std::uint8_t sub_id, std::optional<float> value, double t) {
  OnAnyMessage(t);
  switch (sub_id) {
    case kCtrlCoast:
    case kCtrlBrake:  // the model has no braking circuit: a brake stops driving too
      coasting_ = true;
      coast_received_ = coast_received_ || sub_id == kCtrlCoast;
      integral_ = 0.0;
      return;
    case kCtrlAngle:
      if (!value || !std::isfinite(*value)) return;
      if (coasting_) integral_ = 0.0;
      set_point_ = *value;
      coasting_ = false;
      return;
    case kAngleKp:
      if (UsableGain(value)) settings_.kp = *value;
      return;
    case kAngleKi:
      if (UsableGain(value)) settings_.ki = *value;
      return;
    case kAngleKd:
      if (UsableGain(value)) settings_.kd = *value;
      return;
    case kTimeout:
      if (UsableGain(value)) timeout_ = *value;
      return;
    default:
      return;
  }
}

MotorOutput SimulatedMotor::Update(double theta, double omega, double t, double dt) {
  if (!coasting_ && timeout_ > 0.0 && t - last_message_ > timeout_) coasting_ = true;
  if (coasting_) return {};
  const double error = set_point_ - theta;
  const double limit = settings_.torque_limit;
  // The integral is clamped so that its share alone never exceeds the limit.
  if (settings_.ki > 0.0) integral_ = std::clamp(integral_ + error * dt, -limit / settings_.ki, limit / settings_.ki);
  MotorOutput out;
  out.demand = settings_.kp * error + settings_.ki * integral_ - settings_.kd * omega;
  out.applied = std::clamp(out.demand, -limit, limit);
  if (std::abs(out.demand) > max_demand_) max_demand_ = std::abs(out.demand), max_demand_time_ = t;
  return out;
}

}  // namespace tippick::hw
