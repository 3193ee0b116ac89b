#pragma once
// An in-memory pair of motor modules behind a ByteLink, in simulated time: it decodes
// the host's frames with the tests' own IQUART code (independent_iquart.h) and answers
// like PD-controlled motors: tau = Kp (q_sp - q) - Kd w (Ki ignored), J dw/dt = tau - b w,
// coasting (tau = 0) on ctrl_coast, before the first set point and when the
// controller's timeout passes without a message. Time moves only in Read() (the reply
// latency, or the whole timeout when nothing is to be read) and in Advance().

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "hardware/independent_iquart.h"
#include "tippick/hardware/serial_port.h"

namespace tippick::fake {

struct Motor {
  double q = 0.0, w = 0.0;  // rad, rad/s
  double q_sp = 0.0;
  double kp = 0.0, ki = -1.0, kd = 0.0;  // ki < 0: never set
  double timeout = -1.0;                 // s; < 0: never set
  double last_message = 0.0;             // s
  bool coasting = true;
  int coasts = 0;                    // ctrl_coast received
  double first_coast = -1.0;         // time of the first ctrl_coast
  int set_points = 0;                // ctrl_angle received
  double worst_torque_at_set = 0.0;  // max |Kp (q_sp - q) - Kd w| when a set point came
  double Torque() const { return coasting ? 0.0 : kp * (q_sp - q) - kd * w; }
};

class FakeArm : public ByteLink {
 public:
  static constexpr double kInertia = 1e-3;   // kg m^2: rotor and link
  static constexpr double kFriction = 0.01;  // N m s/rad
  static constexpr double kStep = 1e-4;      // s, integration step
  static constexpr double kLatency = 1e-3;   // s from request to reply

  std::array<Motor, 2> motors;
  double time = 0.0;
  std::array<bool, 2> answering{{true, true}};  // false: silent, as an unplugged controller
  double first_ignored = -1.0;                  // time of the first get ignored while silent
  double noise_share = 0.0;                     // chance of a noise burst before each reply
  bool corrupt_replies = false;                 // flip a byte inside every reply
  std::vector<independent::Frame> received;     // everything the host sent, in order
  std::mt19937 rng{1234};

  std::string Name() const override { return "fake-arm"; }

  void Write(const std::vector<std::uint8_t>& bytes) override {
    const auto frames = independent::ParseCleanStream(bytes);
    REQUIRE(frames);  // the host writes whole, valid frames
    for (const independent::Frame& f : *frames) Handle(f);
  }

  std::vector<std::uint8_t> Read(std::chrono::milliseconds timeout) override {
    if (pending_.empty()) {
      Advance(static_cast<double>(timeout.count()) * 1e-3);
      return {};
    }
    Advance(kLatency);
    std::vector<std::uint8_t> out;
    for (const independent::Frame& request : pending_) Reply(request, out);
    pending_.clear();
    return out;
  }

  void Advance(double dt) {
    const double end = time + dt;
    while (time < end - 1e-12) {
      const double h = std::min(kStep, end - time);
      for (Motor& m : motors) {
        if (m.timeout > 0.0 && time - m.last_message > m.timeout) m.coasting = true;
        m.w += h * (m.Torque() - kFriction * m.w) / kInertia;  // semi-implicit Euler
        m.q += h * m.w;
      }
      time += h;
    }
  }

 private:
  void Handle(const independent::Frame& f) {
    received.push_back(f);
    REQUIRE(f.obj_id < 2);
    Motor& m = motors[static_cast<std::size_t>(f.obj_id)];
    m.last_message = time;
    const std::optional<float> value = independent::FloatOf(f);
    if (f.access == 0) {  // get
      if (answering[static_cast<std::size_t>(f.obj_id)]) {
        pending_.push_back(f);
      } else if (first_ignored < 0.0) {
        first_ignored = time;
      }
      return;
    }
    if (f.type != 59 || f.access != 1) return;
    if (f.sub_id == 2) {  // ctrl_coast
      m.coasting = true;
      if (m.coasts++ == 0) m.first_coast = time;
      return;
    }
    REQUIRE(value);
    if (f.sub_id == 3) {  // ctrl_angle
      m.q_sp = *value;
      m.coasting = false;
      ++m.set_points;
      m.worst_torque_at_set = std::max(m.worst_torque_at_set, std::abs(m.Torque()));
    } else if (f.sub_id == 5) {
      m.kp = *value;
    } else if (f.sub_id == 6) {
      m.ki = *value;
    } else if (f.sub_id == 7) {
      m.kd = *value;
    } else if (f.sub_id == 8) {
      m.timeout = *value;
    }
  }

  // The reply to one get, with the value of now; noise and corruption as configured.
  void Reply(const independent::Frame& request, std::vector<std::uint8_t>& out) {
    const Motor& m = motors[static_cast<std::size_t>(request.obj_id)];
    double value = 0.0;
    if (request.type == 59 && request.sub_id == 11) {
      value = m.q;
    } else if (request.type == 59 && request.sub_id == 12) {
      value = m.w;
    } else if (request.type == 50 && request.sub_id == 37) {
      value = m.Torque();
    } else {
      return;
    }
    std::uniform_real_distribution<double> chance(0.0, 1.0);
    std::uniform_int_distribution<int> byte(0, 255), length(1, 30);
    if (chance(rng) < noise_share) {
      for (int i = length(rng); i > 0; --i) out.push_back(static_cast<std::uint8_t>(byte(rng)));
    }
    std::vector<std::uint8_t> frame =
        independent::EncodeFrame({request.type, request.sub_id, request.obj_id, 3,
                                  independent::FloatBytes(static_cast<float>(value))});
    if (corrupt_replies) frame[5] ^= 0x5A;  // a data byte: the CRC fails
    out.insert(out.end(), frame.begin(), frame.end());
  }

  std::vector<independent::Frame> pending_;
};

}  // namespace tippick::fake
