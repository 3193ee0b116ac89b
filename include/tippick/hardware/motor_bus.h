#pragma once
/// Host-side clients of the motor modules on one IQUART link: set points, gains, the
/// controllers' timeout and coast out; state requests out, replies in, each kept as the
/// module's latest reading with the monotonic time it arrived.

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <ostream>

#include "tippick/hardware/clock.h"
#include "tippick/hardware/event_log.h"
#include "tippick/hardware/iquart.h"
#include "tippick/hardware/serial_port.h"

namespace tippick {

/// One measured value and when its reply arrived.
struct Sample {
  double value = 0.0;
  double time = -std::numeric_limits<double>::infinity();  ///< monotonic s; -inf: never
  std::uint64_t sequence = 0;  ///< the bus's count of replies taken when this one was; 0: never
  bool valid() const { return sequence > 0; }
};

/// The latest reading of one module.
struct MotorReading {
  Sample angle;     ///< obs_angular_displacement (type 59), rad
  Sample velocity;  ///< obs_angular_velocity (type 59), rad/s
  Sample torque;    ///< est_motor_torque (type 50), N m
  Sample set_point; ///< ctrl_angle (type 59) as the module holds it: how late replies come (ArmDriver)
};

/// The messages of the modules on one link. Every call writes at once; every message
/// sent and decoded goes to the event log.
class MotorBus {
 public:
  /// `link` and `log` (may be null) outlive the bus.
  MotorBus(ByteLink& link, Clock clock, std::ostream* log = nullptr);

  void SetAngle(int module, double angle);                     ///< ctrl_angle, rad
  void SetGains(int module, double kp, double ki, double kd);  ///< angle_Kp, angle_Ki, angle_Kd
  void SetTimeout(int module, double seconds);  ///< the controller's timeout (type 59 sub 8)
  void Coast(int module);                       ///< ctrl_coast
  /// Gets obs_angular_displacement, obs_angular_velocity and est_motor_torque.
  void RequestState(int module);

  /// One read of the link (waiting up to `timeout` for anything); decodes what came
  /// and keeps the replies' values. Returns the number of readings updated.
  int Poll(std::chrono::milliseconds timeout);

  /// The latest reading of `module` (0 to 63).
  const MotorReading& Reading(int module) const;
  /// Replies taken so far: a Sample with a larger sequence arrived after this call.
  std::uint64_t sequence() const { return sequence_; }
  const iquart::Decoder& decoder() const { return decoder_; }
  ByteLink& link() { return link_; }
  double Now() const { return clock_(); }

 private:
  void Send(const iquart::Message& message);
  bool Take(const iquart::Message& message, double now);

  ByteLink& link_;
  Clock clock_;
  EventLog log_;
  iquart::Decoder decoder_;
  std::array<MotorReading, iquart::kMaxObjId + 1> readings_{};
  std::uint64_t sequence_ = 0;
};

}  // namespace tippick
