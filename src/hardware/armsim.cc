#include "tippick/hardware/armsim.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <random>
#include <sstream>

#include "simulated_motor.h"
#include "tippick/errors.h"
#include "tippick/hardware/clock.h"
#include "tippick/hardware/iquart.h"
#include "tippick/simulation/physics.h"

namespace tippick {
namespace {

constexpr double kLiftCheckPeriod = 0.01;  // s of simulated time between lift checks
constexpr double kLiftHeight = 0.005;      // m: the plan format's pick criterion
constexpr double kLiftHoldTime = 1.0;      // s the criterion must hold
constexpr double kMaxCatchUp = 0.05;       // s simulated per Exchange at most, so replies keep flowing

double FaultNumber(const std::string& text, const std::string& flag, const std::string& kind, double lo, double hi) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream m;
    m << flag << ": " << kind << ": '" << text << "' is not a number in [" << lo << ", " << hi << "]";
    ThrowInvalidData(m.str());
  }
  return v;
}

}  // namespace

ArmSimFaults ParseArmSimFaults(const std::string& spec, const std::string& flag) {
  ArmSimFaults faults;
  std::stringstream items(spec);
  std::string item;
  while (std::getline(items, item, ',')) {
    const std::size_t colon = item.find(':');
    const std::string kind = item.substr(0, colon);
    const std::string value = colon == std::string::npos ? "" : item.substr(colon + 1);
    if (kind == "drop") {
      faults.drop = FaultNumber(value, flag, kind, 0.0, 1.0);
    } else if (kind == "corrupt") {
      faults.corrupt = FaultNumber(value, flag, kind, 0.0, 1.0);
    } else if (kind == "delay") {
      faults.delay_s = FaultNumber(value, flag, kind, 0.0, 10000.0) / 1000.0;
    } else if (kind == "silence-after") {
      faults.silence_after_s = FaultNumber(value, flag, kind, 0.0, 1e6);
    } else {
      ThrowInvalidData(flag + ": unknown fault '" + kind + "' (drop:P, corrupt:P, delay:MS, silence-after:S)");
    }
  }
  return faults;
}

struct ArmSim::Impl {
  explicit Impl(const ArmSimOptions& o)
      : options(o), scene(o.scene, o.settings), rng(o.seed),
        motors{hw::SimulatedMotor(MotorSettings(o)), hw::SimulatedMotor(MotorSettings(o))} {
    // The modules start holding the arm where it stands, as a controller left holding
    // by the last run does; the host takes over with its first set point.
    const Vec2 q0 = scene.MotorAngles();
    for (int m = 0; m < 2; ++m) motors[m].OnAngleControlSet(iquart::angle::kCtrlAngle, static_cast<float>(q0[m]), 0.0);
  }

  // Each motor's torque estimate carries a gain error fixed for the run.
  hw::SimulatedMotorSettings MotorSettings(const ArmSimOptions& o) {
    hw::SimulatedMotorSettings s;
    s.torque_limit = o.torque_limit;
    std::uniform_real_distribution<double> error(-o.torque_error, o.torque_error);
    s.sensing_gain = 1.0 + error(rng);
    return s;
  }

  double SimTime(double now) {
    if (origin < 0.0) origin = now;
    return options.speed * (now - origin);
  }

  void Advance(double target) {
    const double dt = options.settings.timestep;
    const double until = std::min(target, scene.time() + kMaxCatchUp);
    while (scene.time() + 0.5 * dt < until) {
      const Vec2 q = scene.MotorAngles();
      const Vec2 w = scene.MotorVelocities();
      Vec2 tau;
      for (int m = 0; m < 2; ++m) tau[m] = motors[m].Update(q[m], w[m], scene.time(), dt).applied;
      scene.SetMotorTorques(tau);
      scene.Step();
      if (scene.time() >= next_lift_check) CheckLift();
    }
  }

  void CheckLift() {
    next_lift_check = scene.time() + kLiftCheckPeriod;
    const std::vector<Vec2>& polygon = options.scene.object.polygon;
    report.max_lift_height = std::max(report.max_lift_height, LowestVertexHeight(polygon, scene.ObjectPose()));
    const bool up = PickLifted(scene, polygon, kLiftHeight);
    lifted_for = up ? lifted_for + kLiftCheckPeriod : 0.0;
    if (lifted_for >= kLiftHoldTime - 1e-9) report.lifted = true;
  }

  int ModuleIndex(int obj_id) const {
    for (int m = 0; m < 2; ++m)
      if (options.module_ids[m] == obj_id) return m;
    return -1;
  }

  // The value a get asks for, when the simulated module has it.
  std::optional<float> Value(const iquart::Message& msg, int m) {
    const Vec2 q = scene.MotorAngles();
    const Vec2 w = scene.MotorVelocities();
    if (msg.type == iquart::type::kMultiTurnAngleControl) {
      switch (msg.sub_id) {
        case iquart::angle::kCtrlAngle: return static_cast<float>(motors[m].set_point());
        case iquart::angle::kTimeout: return static_cast<float>(motors[m].timeout());
        case iquart::angle::kObsAngularDisplacement: return static_cast<float>(q[m]);
        case iquart::angle::kObsAngularVelocity: return static_cast<float>(w[m]);
        default: return std::nullopt;
      }
    }
    if (msg.type == iquart::type::kBrushlessDrive) {
      switch (msg.sub_id) {
        case iquart::drive::kObsAngle: return static_cast<float>(q[m]);
        case iquart::drive::kObsVelocity: return static_cast<float>(w[m]);
        case iquart::drive::kEstMotorTorque:
          return static_cast<float>(motors[m].SensedTorque(scene.AppliedMotorTorques()[m]));
        default: return std::nullopt;
      }
    }
    return std::nullopt;
  }

  void Handle(const iquart::Message& msg, double t, double now) {
    const int m = ModuleIndex(msg.obj_id);
    if (m < 0) return;
    motors[m].OnAnyMessage(t);
    if (msg.access == iquart::Access::kSet && msg.type == iquart::type::kMultiTurnAngleControl) {
      motors[m].OnAngleControlSet(msg.sub_id, iquart::ReadFloat(msg), t);
      if (msg.sub_id == iquart::angle::kCtrlCoast) report.coast_received[m] = true;
      return;
    }
    if (msg.access != iquart::Access::kGet) return;
    const std::optional<float> value = Value(msg, m);
    if (!value) return;
    const iquart::Message reply = iquart::FloatReply(msg.type, msg.sub_id, msg.obj_id, *value);
    outbox.push_back({now + options.faults.delay_s, iquart::Encode(reply)});
  }

  std::vector<std::uint8_t> Exchange(const std::vector<std::uint8_t>& received, double now) {
    const double t = SimTime(now);
    Advance(t);
    decoder.Feed(received.data(), received.size());
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    while (std::optional<iquart::Message> msg = decoder.Next()) {
      if (first_frame < 0.0) first_frame = now;
      if (options.faults.drop > 0.0 && unit(rng) < options.faults.drop) continue;
      Handle(*msg, scene.time(), now);
    }
    report.good_packets = decoder.good_frames();
    report.bad_packets = decoder.bad_frames();
    std::vector<std::uint8_t> out;
    const bool silent = first_frame >= 0.0 && now - first_frame >= options.faults.silence_after_s;
    while (!outbox.empty() && outbox.front().due <= now) {
      std::vector<std::uint8_t> bytes = std::move(outbox.front().bytes);
      outbox.pop_front();
      if (silent) continue;
      if (options.faults.corrupt > 0.0 && unit(rng) < options.faults.corrupt) {
        std::uniform_int_distribution<std::size_t> at(1, bytes.size() - 1);
        bytes[at(rng)] ^= 0x5A;
      }
      out.insert(out.end(), bytes.begin(), bytes.end());
    }
    return out;
  }

  struct Pending {
    double due;
    std::vector<std::uint8_t> bytes;
  };

  ArmSimOptions options;
  PhysicsScene scene;
  std::mt19937_64 rng;
  hw::SimulatedMotor motors[2];
  iquart::Decoder decoder;
  std::deque<Pending> outbox;
  ArmSimReport report;
  double origin = -1.0;
  double first_frame = -1.0;
  double next_lift_check = 0.0;
  double lifted_for = 0.0;
};

// Each finger's centre offset from its plan point, in frame E (ArmSimOfPlan).
std::array<Vec2, 2> FingerOffsets(const Plan& plan, double radius) {
  std::array<Vec2, 2> offsets{Vec2::Zero(), Vec2::Zero()};
  for (int i = 0; i < 2; ++i) {
    const Body finger = i == 0 ? Body::kFinger1 : Body::kFinger2;
    for (const Waypoint& w : plan.waypoints) {
      const PlanContact* c = FindContact(w, finger);
      if (!c) continue;
      const Vec2 d = w.fingers[1] - w.fingers[0];
      offsets[static_cast<std::size_t>(i)] = Rotate(-std::atan2(d.y(), d.x()), -radius * c->normal);
      break;
    }
  }
  return offsets;
}

ArmSimOptions ArmSimOfPlan(const Plan& plan, const PlanTrajectory& timed, const DdArm& arm) {
  ArmSimOptions s;
  s.scene = SceneOfPlan(plan);
  s.scene.fingers.clear();
  s.scene.finger_radius = kArmSimFingerRadius;
  ArmSpec spec;
  spec.arm = timed.arm;
  spec.delta = plan.delta;
  spec.q0 = timed.trajectory.Position(0.0);
  spec.finger_offset_E = FingerOffsets(plan, kArmSimFingerRadius);
  s.scene.arm = spec;
  s.module_ids = {arm.motors.m1_module, arm.motors.m2_module};
  s.torque_limit = arm.motors.torque_limit;
  s.torque_error = arm.motors.torque_error;
  return s;
}

ArmSim::ArmSim(const ArmSimOptions& options) : impl_(std::make_unique<Impl>(options)) {}
ArmSim::~ArmSim() = default;

std::vector<std::uint8_t> ArmSim::Exchange(const std::vector<std::uint8_t>& received, double now) {
  return impl_->Exchange(received, now);
}

void ArmSim::Serve(int fd, const std::atomic<int>& stop) {
  const Clock clock = SteadyClock();
  std::vector<std::uint8_t> buffer(4096);
  while (stop.load() == 0) {
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 1);
    std::vector<std::uint8_t> received;
    if (ready > 0 && (p.revents & POLLIN)) {
      const ssize_t n = ::read(fd, buffer.data(), buffer.size());
      if (n > 0) received.assign(buffer.begin(), buffer.begin() + n);
    } else if (ready > 0) {
      ::usleep(1000);  // no reader on the other side (POLLHUP): wait for one
    }
    const std::vector<std::uint8_t> out = Exchange(received, clock());
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::write(fd, out.data() + done, out.size() - done);
      if (n <= 0) break;  // a full line drops the rest, as a real one would
      done += static_cast<std::size_t>(n);
    }
  }
}

ArmSimReport ArmSim::Report() const {
  ArmSimReport r = impl_->report;
  r.object_pose = impl_->scene.ObjectPose();
  r.sim_time = impl_->scene.time();
  for (int m = 0; m < 2; ++m) {
    r.max_torque_nm[m] = impl_->motors[m].max_demand();
    r.max_torque_time_s[m] = impl_->motors[m].max_demand_time();
  }
  return r;
}

std::string ArmSimReportJson(const ArmSimReport& r) {
  const auto pair = [](const std::array<double, 2>& v) {
    std::ostringstream j;
    j.precision(9);
    j << '[' << v[0] << ", " << v[1] << ']';
    return j.str();
  };
  const auto flag = [](bool b) { return b ? "true" : "false"; };
  std::ostringstream j;
  j.precision(9);
  j << "{\"object_pose\": [" << r.object_pose.x() << ", " << r.object_pose.y() << ", " << r.object_pose.z()
    << "], \"lifted\": " << flag(r.lifted) << ", \"max_torque_nm\": " << pair(r.max_torque_nm)
    << ", \"packets\": {\"good\": " << r.good_packets << ", \"bad\": " << r.bad_packets
    << "}, \"coast_received\": [" << flag(r.coast_received[0]) << ", " << flag(r.coast_received[1])
    << "], \"max_torque_time_s\": " << pair(r.max_torque_time_s) << ", \"sim_time_s\": " << r.sim_time
    << ", \"max_lift_height_m\": " << r.max_lift_height << "}\n";
  return j.str();
}

}  // namespace tippick
