#include "tippick/hardware/arm_driver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

namespace tippick {
namespace {

// Command() waits for its replies at most this share of the controllers' timeout, so
// that a caller commanding every controller_timeout_s / 2 keeps the timeout from firing.
constexpr double kReplyWaitShare = 0.2;

void Demand(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ArmDriver: " + what);
}

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }

void CheckJoint(const JointLimits& joint, const char* name) {
  Demand(std::isfinite(joint.min) && std::isfinite(joint.max) && joint.min < joint.max,
         std::string(name) + ": the range must be finite with min < max");
}

const DriverLimits& Validated(const DriverLimits& limits) {
  Demand(Positive(limits.torque_limit), "torque_limit must be > 0 N m");
  Demand(Positive(limits.kp), "kp must be > 0 N m/rad");
  Demand(std::isfinite(limits.kd) && limits.kd >= 0.0, "kd must be >= 0 N m s/rad");
  Demand(Positive(limits.controller_timeout_s), "controller_timeout_s must be > 0 s");
  Demand(Positive(limits.reply_timeout_s), "reply_timeout_s must be > 0 s");
  Demand(Positive(limits.stop_within_s), "stop_within_s must be > 0 s");
  CheckJoint(limits.theta1, "theta1");
  CheckJoint(limits.theta2, "theta2");
  return limits;
}

ArmModules Validated(ArmModules modules) {
  const auto id = [](int m) { return m >= 0 && m <= iquart::kMaxObjId; };
  Demand(id(modules.m1) && id(modules.m2) && modules.m1 != modules.m2,
         "the module ids must be two distinct ids from 0 to 63");
  return modules;
}

double Oldest(const MotorReading& r) {
  return std::min({r.angle.time, r.velocity.time, r.torque.time});
}

std::uint64_t OldestSequence(const MotorReading& r) {
  return std::min({r.angle.sequence, r.velocity.sequence, r.torque.sequence});
}

}  // namespace

DriverLimits DriverLimitsFor(const DdArm& arm) {
  DriverLimits limits;
  limits.torque_limit = arm.motors.torque_limit;
  limits.theta1 = arm.theta1;
  limits.theta2 = arm.theta2;
  limits.kp = arm.motors.angle_kp;
  limits.kd = arm.motors.angle_kd;
  limits.controller_timeout_s = arm.motors.controller_timeout;
  return limits;
}

SafeSetpoint ClampSetpoint(double q_setpoint, double q, double w, const JointLimits& joint,
                           double kp, double kd, double torque_limit) {
  const double in_range = std::clamp(q_setpoint, joint.min, joint.max);
  const double half_width = std::max(0.0, (torque_limit - kd * std::abs(w)) / kp);
  const double value = std::clamp(in_range, q - half_width, q + half_width);
  return SafeSetpoint{value, value != q_setpoint};
}

ArmDriver::ArmDriver(ByteLink& link, const DriverLimits& limits, ArmModules modules, Clock clock,
                     std::ostream* log)
    : limits_(Validated(limits)),
      modules_(Validated(modules)),
      clock_(std::move(clock)),
      bus_(link, clock_, log) {}

ArmDriver::~ArmDriver() { CoastAll(); }

void ArmDriver::RequestBoth() {
  bus_.RequestState(modules_.m1);
  bus_.RequestState(modules_.m2);
}

bool ArmDriver::Complete() const {
  return OldestSequence(bus_.Reading(modules_.m1)) > pending_sequence_ &&
         OldestSequence(bus_.Reading(modules_.m2)) > pending_sequence_;
}

void ArmDriver::TakeState() {
  const MotorReading& r1 = bus_.Reading(modules_.m1);
  const MotorReading& r2 = bus_.Reading(modules_.m2);
  state_.q = Vec2(r1.angle.value, r2.angle.value);
  state_.w = Vec2(r1.velocity.value, r2.velocity.value);
  state_.torque = Vec2(r1.torque.value, r2.torque.value);
  state_.time = std::min(Oldest(r1), Oldest(r2));
}

std::string ArmDriver::Silent() const {
  std::string who;
  for (const int m : {modules_.m1, modules_.m2}) {
    if (OldestSequence(bus_.Reading(m)) > pending_sequence_) continue;
    who += who.empty() ? std::to_string(m) : " and " + std::to_string(m);
  }
  char text[160];
  std::snprintf(
      text, sizeof text, "motor module%s %s not responding (no complete reply for %.3g s)",
      who.find(' ') == std::string::npos ? "" : "s", who.c_str(), limits_.reply_timeout_s);
  return text;
}

void ArmDriver::CheckLine() {
  const iquart::Decoder& decoder = bus_.decoder();
  const FrameCount latest{decoder.good_frames() - good_seen_, decoder.bad_frames() - bad_seen_};
  good_seen_ = decoder.good_frames();
  bad_seen_ = decoder.bad_frames();
  if (latest.good + latest.bad == 0) return;
  frames_.push_back(latest);
  std::uint64_t good = 0, bad = 0;
  for (const FrameCount& f : frames_) {
    good += f.good;
    bad += f.bad;
  }
  const auto window = static_cast<std::uint64_t>(kBrokenLineFrames);
  while (good + bad - frames_.front().good - frames_.front().bad >= window) {
    good -= frames_.front().good;
    bad -= frames_.front().bad;
    frames_.pop_front();
  }
  if (good + bad >= window && 2 * bad > good + bad) {
    char text[160];
    std::snprintf(
        text, sizeof text, "broken line: %llu of the latest %llu frames refused (CRC or length)",
        static_cast<unsigned long long>(bad), static_cast<unsigned long long>(good + bad));
    Fail(DeviceError(DeviceErrorKind::kNotResponding, bus_.link().Name(), text));
  }
}

// Reads replies until the pending request is answered in full (fresh state), until
// cycle_end (state left as it was, not fresh), or fails on silence or a broken line.
// The link is read at least once first: a caller that paused past the deadline gets
// the replies that came meanwhile before anything counts as silence.
void ArmDriver::Await(double cycle_end) {
  const double give_up = *pending_since_ + limits_.reply_timeout_s;
  for (bool read = false;; read = true) {
    if (Complete()) {
      pending_since_.reset();
      TakeState();
      state_.fresh = true;
      return;
    }
    CheckLine();
    const double now = clock_();
    if (read && now >= give_up) {
      Fail(DeviceError(DeviceErrorKind::kNotResponding, bus_.link().Name(), Silent()));
    }
    if (read && now >= cycle_end) {
      state_.fresh = false;
      return;
    }
    const double left_ms = std::ceil((std::min(cycle_end, give_up) - now) * 1e3);
    try {
      bus_.Poll(std::chrono::milliseconds(left_ms > 0.0 ? static_cast<long>(std::max(1.0, left_ms))
                                                        : 0L));
    } catch (const DeviceError& error) {
      Fail(error);
    }
  }
}

void ArmDriver::Fail(const DeviceError& error) {
  failure_ = error;
  CoastAll();
  throw *failure_;
}

ArmState ArmDriver::Start() {
  if (failure_) throw *failure_;
  pending_since_ = clock_();
  pending_sequence_ = bus_.sequence();
  for (;;) {
    try {
      SendSettings();
      RequestBoth();
    } catch (const DeviceError& error) {
      Fail(error);
    }
    Await(clock_() + kStartRetryS);  // throws after reply_timeout_s without a complete state
    if (state_.fresh) break;
  }
  state_.q_sent = state_.q;
  started_ = true;
  return state_;
}

void ArmDriver::SendSettings() {
  for (const int m : {modules_.m1, modules_.m2}) {
    bus_.SetGains(m, limits_.kp, 0.0, limits_.kd);
    bus_.SetTimeout(m, limits_.controller_timeout_s);
  }
  settings_sent_ = clock_();
}

double ArmDriver::Tagged(int k, double value, const JointLimits& joint) {
  const float f = static_cast<float>(value);
  if (f != repeat_base_[k]) {
    repeat_base_[k] = f;
    repeats_[k] = 0;
    return f;
  }
  repeats_[k] = (repeats_[k] + 1) % static_cast<int>(kSentHistory);
  // Towards the middle of the joint's range, so a set point at a limit stays inside it.
  const float inward = value <= 0.5 * (joint.min + joint.max) ? std::numeric_limits<float>::infinity()
                                                                : -std::numeric_limits<float>::infinity();
  float tagged = f;
  for (int i = 0; i < repeats_[k]; ++i) tagged = std::nextafter(tagged, inward);
  return tagged;
}

void ArmDriver::UpdateLatency() {
  const double now = clock_();
  double latency = 0.0;
  const int ids[2] = {modules_.m1, modules_.m2};
  for (int k = 0; k < 2; ++k) {
    const Sample& echo = bus_.Reading(ids[k]).set_point;
    if (!echo.valid()) continue;
    const float held = static_cast<float>(echo.value);
    for (auto it = sent_[k].rbegin(); it != sent_[k].rend(); ++it) {
      if (it->first != held) continue;
      latency = std::max(latency, echo.time - it->second);
      break;
    }
  }
  state_.latency = latency;
  if (latency <= limits_.max_reply_latency_s) {
    late_since_.reset();
    return;
  }
  state_.fresh = false;
  if (!late_since_) late_since_ = now;
  if (now - *late_since_ < limits_.reply_timeout_s) return;
  char text[160];
  std::snprintf(text, sizeof text, "replies come %.0f ms late (limit %.0f ms) for %.3g s", 1e3 * latency,
                1e3 * limits_.max_reply_latency_s, limits_.reply_timeout_s);
  Fail(DeviceError(DeviceErrorKind::kNotResponding, bus_.link().Name(), text));
}

ArmState ArmDriver::Command(const Vec2& q_setpoint) {
  if (failure_) throw *failure_;
  if (!started_) throw std::logic_error("ArmDriver::Command before Start");
  if (!q_setpoint.allFinite())
    throw std::invalid_argument("ArmDriver::Command: a set point is not finite");
  // The window is only as good as the angle it is centred on: when the last command got
  // no fresh replies, or replies come late, the set points stay where they are (the
  // motors then settle towards them, asking less and less).
  SafeSetpoint s1, s2;
  if (late_since_ || !state_.fresh) {
    s1 = SafeSetpoint{state_.q_sent[0], q_setpoint[0] != state_.q_sent[0]};
    s2 = SafeSetpoint{state_.q_sent[1], q_setpoint[1] != state_.q_sent[1]};
  } else {
    const double window_limit = kWindowShare * limits_.torque_limit;
    s1 = ClampSetpoint(q_setpoint[0], state_.q[0], state_.w[0], limits_.theta1, limits_.kp, limits_.kd, window_limit);
    s2 = ClampSetpoint(q_setpoint[1], state_.q[1], state_.w[1], limits_.theta2, limits_.kp, limits_.kd, window_limit);
  }
  try {
    if (clock_() - settings_sent_ >= kSettingsRefreshS) SendSettings();
    s1.value = Tagged(0, s1.value, limits_.theta1);
    s2.value = Tagged(1, s2.value, limits_.theta2);
    bus_.SetAngle(modules_.m1, s1.value);
    bus_.SetAngle(modules_.m2, s2.value);
    const double sent_at = clock_();
    for (int k = 0; k < 2; ++k) {
      sent_[k].emplace_back(static_cast<float>(k == 0 ? s1.value : s2.value), sent_at);
      if (sent_[k].size() > kSentHistory) sent_[k].pop_front();
    }
    RequestBoth();
  } catch (const DeviceError& error) {
    Fail(error);
  }
  state_.q_sent = Vec2(s1.value, s2.value);
  state_.clamped = s1.clamped || s2.clamped;
  const double now = clock_();
  if (!pending_since_) {
    pending_since_ = now;
    pending_sequence_ = bus_.sequence();
  }
  Await(now + kReplyWaitShare * limits_.controller_timeout_s);
  UpdateLatency();
  return state_;
}

void ArmDriver::CoastAll() noexcept {
  try {
    const double start = clock_();
    for (int repeat = 0; repeat < kCoastRepeats; ++repeat) {
      for (const int m : {modules_.m1, modules_.m2}) {
        try {
          bus_.Coast(m);
        } catch (...) {  // best effort: on to the other module, the next repeat
        }
        if (clock_() - start > limits_.stop_within_s) return;
      }
    }
  } catch (...) {  // the clock itself failed: nothing more to do
  }
}

}  // namespace tippick
