#pragma once
/// The simulated arm behind `tippick armsim`: the direct-drive arm, the object and the
/// table in MuJoCo (simulation/physics_scene.h), two simulated motor modules
/// answering IQUART (reference: docs/hardware.md) on a byte stream, and faults
/// injected on the line. The physics is stepped against a clock `speed` times real
/// time; the modules run their angle controllers at every physics step.

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "tippick/simulation/physics_scene.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick {

/// Faults on the line, from `--fault drop:P,corrupt:P,delay:MS,silence-after:S`.
struct ArmSimFaults {
  double drop = 0.0;     ///< probability that a received frame is lost (never seen by a module)
  double corrupt = 0.0;  ///< probability that a reply has one byte flipped
  double delay_s = 0.0;  ///< every reply leaves this late, s
  double silence_after_s = std::numeric_limits<double>::infinity();  ///< s after the first frame
                         ///< received: from then on no reply leaves (commands still arrive)
};

/// Parses a fault list (comma-separated `kind:value`); throws InputError naming `flag`.
ArmSimFaults ParseArmSimFaults(const std::string& spec, const std::string& flag);

/// Everything the simulated arm is built from.
struct ArmSimOptions {
  SceneSpec scene;                    ///< with its arm (SceneSpec::arm)
  SimulationSettings settings;
  std::array<int, 2> module_ids{0, 1};  ///< IQUART module ids of M1 and M2
  double torque_limit = 0.5;          ///< N m, each motor
  double torque_error = 0.2;          ///< the estimate's gain error is drawn from [-e, e] per motor
  double speed = 1.0;                 ///< simulated seconds per second of the clock
  std::uint64_t seed = 0;
  ArmSimFaults faults;
};

/// m: the radius of armsim's fingers (see ArmSimOfPlan).
inline constexpr double kArmSimFingerRadius = 0.001;

/// The simulated arm for a solved plan timed for `arm` (`timed`, joint space): the
/// replay's scene of the plan (simulation/physics.h, SceneOfPlan) with the arm (base
/// placed, at the trajectory's first angles) carrying the fingers, the arm file's module
/// ids, torque limit and torque error. The plans' fingers are points on the contacts; a
/// finger of radius r fixed on the end-effector must have its centre r off the contact,
/// along the face's outward normal. Each finger's offset is taken, in frame E, at the
/// first waypoint where it touches; it stays right through tips (object and
/// end-effector turn together) and is off by r times the angle a regrasp rolls the face
/// under a finger, which thin fingers (kArmSimFingerRadius) keep small.
ArmSimOptions ArmSimOfPlan(const Plan& plan, const PlanTrajectory& timed, const DdArm& arm);

/// What `armsim` writes when it stops (docs/spec/cli.md, "armsim report").
struct ArmSimReport {
  Vec3 object_pose = Vec3::Zero();    ///< x, y, theta at the end
  bool lifted = false;                ///< the pick criterion (PickLifted) held for 1 s of simulated time at some point
  std::array<double, 2> max_torque_nm{0.0, 0.0};  ///< largest |torque| the controllers were asked, per motor
  std::array<double, 2> max_torque_time_s{0.0, 0.0};  ///< simulated time it was asked, s
  std::uint64_t good_packets = 0;     ///< frames received with a valid CRC
  std::uint64_t bad_packets = 0;      ///< frames with a bad CRC or length
  std::array<bool, 2> coast_received{false, false};
  double sim_time = 0.0;              ///< s simulated
  double max_lift_height = 0.0;       ///< m, highest the object's lowest vertex went
};

/// The report as one JSON object (the fields above; sim_time and max_lift_height after
/// the documented ones).
std::string ArmSimReportJson(const ArmSimReport& report);

class ArmSim {
 public:
  explicit ArmSim(const ArmSimOptions& options);
  ~ArmSim();
  ArmSim(const ArmSim&) = delete;
  ArmSim& operator=(const ArmSim&) = delete;

  /// Serves the line on `fd` (non-blocking, e.g. a pseudo-terminal's master) until `stop`
  /// is non-zero; `now` is the clock in seconds (monotonic).
  void Serve(int fd, const std::atomic<int>& stop);

  /// One turn of the loop without a file descriptor (tests): takes the bytes that arrived
  /// at clock time `now`, advances the physics to it, returns the bytes to send.
  std::vector<std::uint8_t> Exchange(const std::vector<std::uint8_t>& received, double now);

  ArmSimReport Report() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tippick
