#include "tippick/hardware/motor_bus.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace tippick {
namespace {

namespace iq = iquart;

std::uint8_t ModuleId(int module) {
  if (module < 0 || module > iq::kMaxObjId) {
    throw std::invalid_argument("motor module id must be 0 to 63, got " + std::to_string(module));
  }
  return static_cast<std::uint8_t>(module);
}

iq::Message AngleFloat(std::uint8_t sub_id, int module, double value) {
  return iq::FloatSet(iq::type::kMultiTurnAngleControl, sub_id, ModuleId(module),
                      static_cast<float>(value));
}

}  // namespace

MotorBus::MotorBus(ByteLink& link, Clock clock, std::ostream* log)
    : link_(link), clock_(std::move(clock)), log_(log, clock_) {}

void MotorBus::Send(const iq::Message& message) {
  log_.Record(LogDirection::kTx, message);
  link_.Write(iq::Encode(message));
}

void MotorBus::SetAngle(int module, double angle) {
  Send(AngleFloat(iq::angle::kCtrlAngle, module, angle));
}

void MotorBus::SetGains(int module, double kp, double ki, double kd) {
  Send(AngleFloat(iq::angle::kAngleKp, module, kp));
  Send(AngleFloat(iq::angle::kAngleKi, module, ki));
  Send(AngleFloat(iq::angle::kAngleKd, module, kd));
}

void MotorBus::SetTimeout(int module, double seconds) {
  Send(AngleFloat(iq::angle::kTimeout, module, seconds));
}

void MotorBus::Coast(int module) {
  Send(iq::Command(iq::type::kMultiTurnAngleControl, iq::angle::kCtrlCoast, ModuleId(module)));
}

void MotorBus::RequestState(int module) {
  const std::uint8_t id = ModuleId(module);
  Send(iq::Get(iq::type::kMultiTurnAngleControl, iq::angle::kObsAngularDisplacement, id));
  Send(iq::Get(iq::type::kMultiTurnAngleControl, iq::angle::kObsAngularVelocity, id));
  Send(iq::Get(iq::type::kBrushlessDrive, iq::drive::kEstMotorTorque, id));
  Send(iq::Get(iq::type::kMultiTurnAngleControl, iq::angle::kCtrlAngle, id));
}

// Keeps a reply's value; false for anything else (echoes, other entries, non-finite values).
bool MotorBus::Take(const iq::Message& message, double now) {
  if (message.access != iq::Access::kReply) return false;
  const std::optional<float> value = iq::ReadFloat(message);
  if (!value || !std::isfinite(*value)) return false;
  MotorReading& reading = readings_[message.obj_id];
  Sample* sample = nullptr;
  if (message.type == iq::type::kMultiTurnAngleControl &&
      message.sub_id == iq::angle::kObsAngularDisplacement) {
    sample = &reading.angle;
  } else if (message.type == iq::type::kMultiTurnAngleControl &&
             message.sub_id == iq::angle::kObsAngularVelocity) {
    sample = &reading.velocity;
  } else if (message.type == iq::type::kMultiTurnAngleControl && message.sub_id == iq::angle::kCtrlAngle) {
    sample = &reading.set_point;
  } else if (message.type == iq::type::kBrushlessDrive &&
             message.sub_id == iq::drive::kEstMotorTorque) {
    sample = &reading.torque;
  }
  if (!sample) return false;
  *sample = Sample{static_cast<double>(*value), now, ++sequence_};
  return true;
}

int MotorBus::Poll(std::chrono::milliseconds timeout) {
  const std::vector<std::uint8_t> bytes = link_.Read(timeout);
  if (bytes.empty()) return 0;
  const double now = clock_();
  const std::uint64_t bad_before = decoder_.bad_frames();
  decoder_.Feed(bytes);
  if (decoder_.bad_frames() > bad_before) log_.RecordBad(bytes, decoder_.bad_frames() - bad_before);
  int taken = 0;
  while (std::optional<iq::Message> message = decoder_.Next()) {
    log_.Record(LogDirection::kRx, *message);
    if (Take(*message, now)) ++taken;
  }
  return taken;
}

const MotorReading& MotorBus::Reading(int module) const { return readings_[ModuleId(module)]; }

}  // namespace tippick
