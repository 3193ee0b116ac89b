#include "tippick/hardware/motor_bus.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "hardware/fake_arm.h"

namespace tippick {
namespace {

std::vector<std::string> Split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, separator)) fields.push_back(field);
  if (!line.empty() && line.back() == separator) fields.push_back("");
  return fields;
}

std::vector<std::uint8_t> FromHex(const std::string& hex) {
  std::vector<std::uint8_t> bytes;
  for (const std::string& pair : Split(hex, ' '))
    bytes.push_back(static_cast<std::uint8_t>(std::stoi(pair, nullptr, 16)));
  return bytes;
}

TEST_CASE("motor bus: replies become each module's latest reading stamped on arrival",
          "[hardware]") {
  fake::FakeArm arm;
  arm.motors[1].q = 0.625;
  arm.motors[1].w = -0.5;
  MotorBus bus(arm, [&arm] { return arm.time; });
  CHECK(!bus.Reading(1).angle.valid());
  bus.RequestState(1);
  CHECK(bus.Poll(std::chrono::milliseconds(10)) == 3);
  const MotorReading& r = bus.Reading(1);
  // Replies come kLatency after the request; the time is the arrival's.
  CHECK(r.angle.time == Approx(fake::FakeArm::kLatency));
  // Meanwhile the motor coasted against viscous friction b: w = w0 e^(-b t / J),
  // q = q0 + w0 (J / b) (1 - e^(-b t / J)).
  const double decay =
      std::exp(-fake::FakeArm::kFriction * fake::FakeArm::kLatency / fake::FakeArm::kInertia);
  CHECK(r.velocity.value == Approx(-0.5 * decay).epsilon(1e-5));
  CHECK(r.angle.value ==
        Approx(0.625 - 0.5 * fake::FakeArm::kInertia / fake::FakeArm::kFriction * (1 - decay))
            .epsilon(1e-6));
  CHECK(r.torque.value == 0.0);  // coasting
  CHECK(!bus.Reading(0).angle.valid());
  CHECK(bus.Poll(std::chrono::milliseconds(10)) == 0);  // nothing more: the timeout
  CHECK(arm.time == Approx(fake::FakeArm::kLatency + 0.010));
}

TEST_CASE("motor bus: the event log's lines say what their raw frames hold", "[hardware]") {
  fake::FakeArm arm;
  std::ostringstream log;
  MotorBus bus(
      arm, [&arm] { return arm.time; }, &log);
  bus.SetGains(0, 2.0, 0.0, 0.05);
  bus.SetTimeout(1, 0.25);
  bus.SetAngle(0, 1.0);
  bus.RequestState(0);
  bus.Coast(1);
  bus.Poll(std::chrono::milliseconds(10));
  arm.corrupt_replies = true;
  bus.RequestState(1);
  bus.Poll(std::chrono::milliseconds(10));

  std::istringstream in(log.str());
  std::string line;
  std::getline(in, line);
  CHECK(line == "time_s,direction,module,type,sub,access,value,raw_hex");
  int tx = 0, rx = 0, bad = 0;
  double last_time = 0.0;
  const std::vector<std::string> access{"get", "set", "save", "reply"};
  while (std::getline(in, line)) {
    INFO(line);
    const std::vector<std::string> f = Split(line, ',');
    REQUIRE(f.size() == 8);
    const double time = std::stod(f[0]);
    CHECK(time >= last_time);
    last_time = time;
    if (f[1] == "bad") {
      ++bad;
      CHECK(f[6] == "3");  // three garbled replies in that read
      CHECK(FromHex(f[7]).size() == 3 * 11);
      continue;
    }
    f[1] == "tx" ? ++tx : ++rx;
    const auto frames = independent::ParseCleanStream(FromHex(f[7]));
    REQUIRE(frames);
    REQUIRE(frames->size() == 1);
    const independent::Frame& frame = frames->front();
    CHECK(std::stoi(f[2]) == frame.obj_id);
    CHECK(std::stoi(f[3]) == frame.type);
    CHECK(std::stoi(f[4]) == frame.sub_id);
    CHECK(f[5] == access[static_cast<std::size_t>(frame.access)]);
    if (const std::optional<float> value = independent::FloatOf(frame)) {
      CHECK(static_cast<float>(std::stod(f[6])) == *value);  // %.9g round-trips a float
    } else {
      CHECK(f[6].empty());
    }
  }
  CHECK(tx == 3 + 1 + 1 + 4 + 1 + 4);  // a state request is four gets (ArmDriver reads ctrl_angle back)
  CHECK(rx == 3);
  CHECK(bad == 1);
}

}  // namespace
}  // namespace tippick
