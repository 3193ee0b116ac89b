#pragma once
// One motor module of the simulated arm: the multi-turn angle controller (IQUART type
// 59) as armsim runs it, and the current-based torque estimate (type 50) it reports.
//
// The controller is the one a host commands over the wire: it coasts (no torque)
// until it receives a ctrl_angle set point, then holds the set point with
//   demand = Kp (angle_sp - theta) + Ki integral(angle_sp - theta) - Kd omega,
// and drives the motor with the demand saturated at the torque limit. Gains are in
// N m/rad, N m/(rad s) and N m s/rad (the real controllers' are in volts; armsim's
// motor model turns volts into torque at once, so it states them in torque). A
// ctrl_coast, or no message at all for the `timeout` the host set, makes it coast
// until the next set point. The torque estimate is the applied torque times a gain
// error fixed per run (the paper's +/-20 %, drawn by the caller from its seed).

#include <cstdint>
#include <optional>

namespace tippick::hw {

/// Gains and limits of one simulated module.
struct SimulatedMotorSettings {
  double kp = 20.0;            ///< N m/rad until the host sets angle_Kp
  double ki = 0.0;             ///< N m/(rad s) until the host sets angle_Ki
  double kd = 0.1;             ///< N m s/rad until the host sets angle_Kd
  double torque_limit = 0.5;   ///< N m: the motor saturates here
  double sensing_gain = 1.0;   ///< reported torque / applied torque (1 + the run's error)
};

/// The torque of one control update.
struct MotorOutput {
  double demand = 0.0;   ///< N m the controller asks for, before saturation
  double applied = 0.0;  ///< N m the motor exerts: the demand clamped to the limit
};

class SimulatedMotor {
 public:
  explicit SimulatedMotor(const SimulatedMotorSettings& settings);

  /// A type-59 set (or command, for ctrl_coast and ctrl_brake) of `sub_id` with its
  /// value, arrived at time t (s). Unknown sub-ids are ignored, as the module does.
  void OnAngleControlSet(std::uint8_t sub_id, std::optional<float> value, double t);
  /// Any message addressed to this module at time t keeps the timeout from expiring.
  void OnAnyMessage(double t);

  /// The controller's output at angle theta (rad) and speed omega (rad/s), time t,
  /// integrating over dt (s) since the last update.
  MotorOutput Update(double theta, double omega, double t, double dt);

  /// What the current-based estimate reports for an applied torque.
  double SensedTorque(double applied) const { return applied * settings_.sensing_gain; }

  bool coasting() const { return coasting_; }
  /// A ctrl_coast has arrived at least once.
  bool coast_received() const { return coast_received_; }
  /// The largest |demand| of any update while the controller was driving, N m.
  double max_demand() const { return max_demand_; }
  /// When it was asked, s.
  double max_demand_time() const { return max_demand_time_; }
  double set_point() const { return set_point_; }
  double timeout() const { return timeout_; }

 private:
  SimulatedMotorSettings settings_;
  bool coasting_ = true;
  bool coast_received_ = false;
  double set_point_ = 0.0;
  double integral_ = 0.0;
  double timeout_ = 0.0;  // s; 0: none
  double last_message_ = 0.0;
  double max_demand_ = 0.0;
  double max_demand_time_ = 0.0;
};

}  // namespace tippick::hw
