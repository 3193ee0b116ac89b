#include "tippick/hardware/armsim.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hardware/bundled_arm_plan.h"
#include "hardware/independent_iquart.h"
#include "tippick/errors.h"
#include "tippick/hardware/iquart.h"

namespace tippick {
namespace {

// --- the fault list ---------------------------------------------------------------

TEST_CASE("armsim faults: each kind and their combination parse to their values", "[execution]") {
  const ArmSimFaults none = ParseArmSimFaults("", "--fault");
  CHECK(none.drop == 0.0);
  CHECK(none.corrupt == 0.0);
  CHECK(none.delay_s == 0.0);
  CHECK(std::isinf(none.silence_after_s));

  CHECK(ParseArmSimFaults("drop:0.25", "--fault").drop == 0.25);
  CHECK(ParseArmSimFaults("corrupt:1", "--fault").corrupt == 1.0);
  CHECK(ParseArmSimFaults("delay:20", "--fault").delay_s == Approx(0.020));  // milliseconds
  CHECK(ParseArmSimFaults("silence-after:2.5", "--fault").silence_after_s == 2.5);
  CHECK(ParseArmSimFaults("silence-after:0", "--fault").silence_after_s == 0.0);
  CHECK(ParseArmSimFaults("drop:0", "--fault").drop == 0.0);

  const ArmSimFaults all =
      ParseArmSimFaults("drop:0.1,corrupt:0.2,delay:5,silence-after:3", "--fault");
  CHECK(all.drop == 0.1);
  CHECK(all.corrupt == 0.2);
  CHECK(all.delay_s == Approx(0.005));
  CHECK(all.silence_after_s == 3.0);
  // The kinds may come in any order; the others keep their defaults.
  const ArmSimFaults two = ParseArmSimFaults("silence-after:1,drop:1", "--fault");
  CHECK(two.drop == 1.0);
  CHECK(two.silence_after_s == 1.0);
  CHECK(two.corrupt == 0.0);
  CHECK(two.delay_s == 0.0);
}

// The message of the InputError `spec` raises; fails the test when it raises none.
std::string Refusal(const std::string& spec, const std::string& flag = "--fault") {
  try {
    ParseArmSimFaults(spec, flag);
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kInvalidData);
    return e.what();
  }
  FAIL("'" << spec << "' was accepted");
  return "";
}

TEST_CASE("armsim faults: unknown kinds, bad numbers and empty values are refused naming the flag",
          "[execution]") {
  for (const char* spec : {"jitter:1", "drop:0.1,jitter:1", "DROP:0.1", ",drop:0.1", "drop=0.1"}) {
    INFO(spec);
    const std::string m = Refusal(spec);
    CHECK(m.rfind("--fault: unknown fault '", 0) == 0);
    CHECK(m.find("drop:P, corrupt:P, delay:MS, silence-after:S") != std::string::npos);
  }
  CHECK(Refusal("jitter:1").find("'jitter'") != std::string::npos);

  struct Bad {
    const char* spec;
    const char* kind;
    const char* value;
  };
  for (const Bad& b :
       {Bad{"drop:1.5", "drop", "1.5"}, Bad{"drop:-0.1", "drop", "-0.1"},
        Bad{"corrupt:2", "corrupt", "2"}, Bad{"delay:-1", "delay", "-1"},
        Bad{"delay:20000", "delay", "20000"}, Bad{"silence-after:-1", "silence-after", "-1"},
        Bad{"silence-after:2e6", "silence-after", "2e6"}, Bad{"drop:abc", "drop", "abc"},
        Bad{"drop:0.5x", "drop", "0.5x"}, Bad{"drop:nan", "drop", "nan"},
        Bad{"delay:inf", "delay", "inf"}, Bad{"drop:", "drop", ""}, Bad{"drop", "drop", ""},
        Bad{"corrupt:0.1,delay:", "delay", ""}}) {
    INFO(b.spec);
    const std::string m = Refusal(b.spec);
    CHECK(m.rfind(std::string("--fault: ") + b.kind + ": '" + b.value + "' is not a number in [",
                  0) == 0);
  }
  // The flag is the caller's.
  CHECK(Refusal("drop:7", "--line-fault").rfind("--line-fault: drop: ", 0) == 0);
}

// --- the simulated arm on the wire -------------------------------------------------

constexpr int kM1 = 5, kM2 = 9;  // module ids other than the defaults, to see them carried

// The simulated arm of the bundled plan, as `tippick armsim --plan` builds it: the
// object at the plan's first pose, the arm where the trajectory starts.
ArmSimOptions FromBundledPlan(const std::string& faults) {
  const testing::ArmPlan& p = testing::BundledArmPlan();
  ArmSimOptions s = ArmSimOfPlan(p.plan, p.timed, p.arm);
  s.module_ids = {kM1, kM2};
  s.seed = 7;
  s.faults = ParseArmSimFaults(faults, "--fault");
  return s;
}

std::vector<std::uint8_t> Frames(const std::vector<iquart::Message>& messages) {
  std::vector<std::uint8_t> out;
  for (const iquart::Message& m : messages) {
    const std::vector<std::uint8_t> f = iquart::Encode(m);
    out.insert(out.end(), f.begin(), f.end());
  }
  return out;
}

// Gets of both modules' angles, both ways the modules give them.
std::vector<iquart::Message> AngleGets() {
  using namespace iquart;
  return {Get(type::kMultiTurnAngleControl, angle::kObsAngularDisplacement, kM1),
          Get(type::kMultiTurnAngleControl, angle::kObsAngularDisplacement, kM2),
          Get(type::kBrushlessDrive, drive::kObsAngle, kM1),
          Get(type::kBrushlessDrive, drive::kObsAngle, kM2)};
}

constexpr std::size_t kFloatReplyBytes = iquart::kFrameOverhead + 2 + 4;

TEST_CASE("armsim: gets are answered with float replies from the module asked, at the start angles",
          "[execution]") {
  const Vec2 q0 = testing::BundledArmPlan().timed.trajectory.Position(0.0);
  ArmSim sim(FromBundledPlan(""));
  const double t0 = 100.0;  // the clock's origin is the first exchange's time
  const std::vector<std::uint8_t> out = sim.Exchange(Frames(AngleGets()), t0);
  REQUIRE(out.size() == 4 * kFloatReplyBytes);
  // The independent parser: whole frames, valid CRCs, in the order asked.
  const auto frames = independent::ParseCleanStream(out);
  REQUIRE(frames);
  REQUIRE(frames->size() == 4);
  const std::vector<iquart::Message> asked = AngleGets();
  for (std::size_t i = 0; i < 4; ++i) {
    const independent::Frame& f = (*frames)[i];
    CHECK(f.type == asked[i].type);
    CHECK(f.sub_id == asked[i].sub_id);
    CHECK(f.obj_id == asked[i].obj_id);
    CHECK(f.access == static_cast<int>(iquart::Access::kReply));
    const std::optional<float> q = independent::FloatOf(f);
    REQUIRE(q);
    const int m = f.obj_id == kM1 ? 0 : 1;
    CHECK(std::abs(*q - q0[m]) < 3e-3);
  }

  // The modules hold the arm at the start angles with their default Kp of 20 N m/rad;
  // the fingers resting on the object deflect it by a few mrad.
  for (int k = 1; k <= 50; ++k) CHECK(sim.Exchange({}, t0 + 0.01 * k).empty());
  using namespace iquart;
  const std::vector<Message> state = {
      Get(type::kMultiTurnAngleControl, angle::kObsAngularDisplacement, kM1),
      Get(type::kMultiTurnAngleControl, angle::kObsAngularDisplacement, kM2),
      Get(type::kMultiTurnAngleControl, angle::kObsAngularVelocity, kM1),
      Get(type::kMultiTurnAngleControl, angle::kObsAngularVelocity, kM2),
      Get(type::kBrushlessDrive, drive::kEstMotorTorque, kM1),
      Get(type::kBrushlessDrive, drive::kEstMotorTorque, kM2),
      Get(type::kMultiTurnAngleControl, angle::kCtrlAngle, kM1),
      Get(type::kMultiTurnAngleControl, angle::kCtrlAngle, kM2)};
  Decoder decoder;
  decoder.Feed(sim.Exchange(Frames(state), t0 + 0.5));
  std::vector<Message> replies;
  while (const std::optional<Message> msg = decoder.Next()) replies.push_back(*msg);
  CHECK(decoder.bad_frames() == 0);
  REQUIRE(replies.size() == state.size());
  for (std::size_t i = 0; i < state.size(); ++i) {
    CHECK(replies[i].obj_id == state[i].obj_id);
    CHECK(replies[i].sub_id == state[i].sub_id);
    CHECK(replies[i].access == Access::kReply);
    REQUIRE(ReadFloat(replies[i]));
  }
  for (int m = 0; m < 2; ++m) {
    INFO("M" << m + 1);
    const double q = *ReadFloat(replies[m]), w = *ReadFloat(replies[2 + m]),
                 tau = *ReadFloat(replies[4 + m]);
    CHECK(std::abs(q - q0[m]) < 1e-2);
    CHECK(std::abs(w) < 1e-3);  // at rest
    CHECK(*ReadFloat(replies[6 + m]) ==
          static_cast<float>(q0[m]));  // the set point the modules hold
    // At rest the controller exerts Kp (q0 - q); the estimate is that times 1 +/- 0.2.
    const double exerted = 20.0 * (q0[m] - q);
    CHECK(std::abs(tau) >= 0.8 * std::abs(exerted) - 1e-4);
    CHECK(std::abs(tau) <= 1.2 * std::abs(exerted) + 1e-4);
    CHECK(tau * exerted >= 0.0);
  }

  const ArmSimReport report = sim.Report();
  CHECK(report.good_packets == 4 + state.size());
  CHECK(report.bad_packets == 0);
  CHECK(report.sim_time == Approx(0.5).margin(1e-3));
  CHECK(!report.lifted);
  CHECK(!report.coast_received[0]);
  CHECK(!report.coast_received[1]);
}

TEST_CASE("armsim: a module id it does not have and a sub-id it does not give get no reply",
          "[execution]") {
  ArmSim sim(FromBundledPlan(""));
  using namespace iquart;
  CHECK(sim.Exchange(Frames({Get(type::kMultiTurnAngleControl, angle::kObsAngularDisplacement, 0),
                             Get(type::kMultiTurnAngleControl, angle::kObsAngularDisplacement, 7),
                             Get(type::kMultiTurnAngleControl, angle::kCtrlPwm, kM1)}),
                     0.0)
            .empty());
  CHECK(sim.Report().good_packets == 3);
}

TEST_CASE("armsim: with corrupt:1 every reply fails its CRC", "[execution]") {
  ArmSim sim(FromBundledPlan("corrupt:1"));
  const std::vector<std::uint8_t> out = sim.Exchange(Frames(AngleGets()), 0.0);
  REQUIRE(out.size() == 4 * kFloatReplyBytes);
  for (std::size_t at = 0; at < out.size(); at += kFloatReplyBytes) {
    CHECK(out[at] == iquart::kStartByte);  // the flip is never on the start byte
    const std::uint16_t crc = independent::BitwiseCrc(&out[at + 1], kFloatReplyBytes - 3);
    const std::uint16_t sent = static_cast<std::uint16_t>(out[at + kFloatReplyBytes - 2] |
                                                          out[at + kFloatReplyBytes - 1] << 8);
    CHECK(crc != sent);
  }
  iquart::Decoder decoder;
  decoder.Feed(out);
  CHECK(!decoder.Next());
  CHECK(decoder.good_frames() == 0);
  // The requests got through whole.
  CHECK(sim.Report().good_packets == 4);
}

TEST_CASE("armsim: after silence-after:0 nothing comes back, yet commands still arrive",
          "[execution]") {
  ArmSim sim(FromBundledPlan("silence-after:0"));
  CHECK(sim.Exchange(Frames(AngleGets()), 0.0).empty());
  CHECK(sim.Exchange({}, 0.1).empty());
  CHECK(sim.Exchange(Frames(AngleGets()), 0.2).empty());
  CHECK(!sim.Report().coast_received[0]);
  const iquart::Message coast =
      iquart::Command(iquart::type::kMultiTurnAngleControl, iquart::angle::kCtrlCoast, kM2);
  CHECK(sim.Exchange(Frames({coast}), 0.3).empty());
  const ArmSimReport report = sim.Report();
  CHECK(!report.coast_received[0]);
  CHECK(report.coast_received[1]);
  CHECK(report.good_packets == 9);
}

TEST_CASE("armsim: with drop:1 no frame reaches a module: no reply, no coast", "[execution]") {
  ArmSim sim(FromBundledPlan("drop:1"));
  CHECK(sim.Exchange(Frames(AngleGets()), 0.0).empty());
  const iquart::Message coast =
      iquart::Command(iquart::type::kMultiTurnAngleControl, iquart::angle::kCtrlCoast, kM1);
  CHECK(sim.Exchange(Frames({coast}), 0.1).empty());
  const ArmSimReport report = sim.Report();
  CHECK(!report.coast_received[0]);
  CHECK(report.good_packets == 5);  // the line delivered them; the modules never saw them
}

TEST_CASE("armsim: with delay:20 a reply leaves 20 ms after its get", "[execution]") {
  ArmSim sim(FromBundledPlan("delay:20"));
  const std::vector<iquart::Message> get = {iquart::Get(
      iquart::type::kMultiTurnAngleControl, iquart::angle::kObsAngularDisplacement, kM1)};
  CHECK(sim.Exchange(Frames(get), 1.0).empty());
  CHECK(sim.Exchange({}, 1.01).empty());
  CHECK(sim.Exchange({}, 1.019).empty());
  const std::vector<std::uint8_t> late = sim.Exchange({}, 1.021);
  const auto frames = independent::ParseCleanStream(late);
  REQUIRE(frames);
  CHECK(frames->size() == 1);
}

TEST_CASE("armsim: the report as JSON names every field", "[execution]") {
  ArmSimReport r;
  r.lifted = true;
  r.good_packets = 12;
  r.coast_received = {true, false};
  const std::string json = ArmSimReportJson(r);
  for (const char* field : {"\"object_pose\": [", "\"lifted\": true", "\"max_torque_nm\": [",
                            "\"good\": 12", "\"bad\": 0", "\"coast_received\": [true, false]",
                            "\"sim_time_s\": ", "\"max_lift_height_m\": "})
    CHECK(json.find(field) != std::string::npos);
}

}  // namespace
}  // namespace tippick
