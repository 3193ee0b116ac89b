#pragma once
/// The safety layer between every joint command and the wire, for the paper's 2-DOF
/// direct-drive arm (kinematics/dd_arm.h): module m1 drives theta1, m2 drives theta2,
/// each motor's multi-turn angle being its joint angle (the caller zeroes them).
///
/// The rules (docs/hardware.md, "Safety rules"):
/// - Joint limits: each set point is clamped into its JointLimits range.
/// - Torque window: the controller's torque is taken as the PD law
///     tau = Kp (q_sp - q) - Kd w      (N m; Ki set to 0 by Start())
///   so |tau| <= Kp |q_sp - q| + Kd |w|. The set point is clamped, after the joint
///   limits, into the window |q_sp - q| <= (torque_limit - Kd |w|) / Kp around the last
///   measured angle q, velocity w, so no command asks a motor for more than
///   torque_limit. When Kd |w| >= torque_limit the window is empty and the set point is
///   q itself: the damping alone brakes the joint. The torque window wins over the joint
///   limits: a joint outside its range is led back no faster than the window allows.
///   Assumptions: the controllers' gains are in torque units (N m/rad, N m s/rad), the
///   derivative acts on the measured velocity (no kick on set-point steps), and q, w are
///   those of the latest replies (one command period old); what the motion does between
///   two commands the motor-side torque limit covers.
/// - Keep-alive: Start() sets the controllers' own timeout (controller_timeout_s); the
///   caller keeps it from firing by calling Command() at least every
///   controller_timeout_s / 2 (Command() itself waits at most controller_timeout_s / 5).
///   If the host stops, the motors coast.
/// - Silence: with no complete set of fresh replies (angle, velocity and torque of both
///   modules) for reply_timeout_s since the first unanswered request, or when the
///   decoder's bad frames show a broken line (more than half of the latest
///   kBrokenLineFrames frames refused), the driver coasts every module and throws
///   DeviceError(kNotResponding); every later Command() throws it again.
/// - Late replies: every request also gets ctrl_angle back, the set point the module
///   holds when it answers; its arrival time minus when that set point was sent is how
///   late the replies come (ArmState::latency). Above max_reply_latency_s the readings
///   are stale: the set points are held where they were (no command moves on a stale
///   angle) and, late for reply_timeout_s on end, the driver coasts and throws
///   DeviceError(kNotResponding). So that the echo names one command, a set point sent
///   again is moved towards the middle of its joint's range by one float ulp per repeat (at most kSentHistory - 1 ulps, 3e-5 rad at
///   pi), which no encoder resolves.
/// - Settings: Start() repeats the gains and the timeout with every request until a
///   complete state arrives, and Command() sends them again every kSettingsRefreshS, so a
///   lost frame cannot leave a module with gains the torque window does not assume.
/// - Hold: after a command that got no fresh replies (lost, corrupt or late), the next
///   one sends the same set points again instead of moving them.
/// - Margin: the torque window uses kWindowShare of the torque limit; the rest covers the
///   joint's motion during the command period the readings are old.
/// - Stop: CoastAll() sends ctrl_coast to every module, best effort, several times; the
///   destructor calls it.

#include <chrono>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <ostream>
#include <string>

#include "tippick/hardware/clock.h"
#include "tippick/hardware/device_error.h"
#include "tippick/hardware/motor_bus.h"
#include "tippick/hardware/serial_port.h"
#include "tippick/kinematics/dd_arm.h"
#include "tippick/types.h"

namespace tippick {

/// What the driver enforces. Angles rad, torques N m, times s.
struct DriverLimits {
  double torque_limit = 0.5;           ///< N m per motor, the most a command may ask (paper: 0.5)
  JointLimits theta1;                  ///< M1's range (speed and acceleration are the caller's)
  JointLimits theta2;                  ///< M2's range
  double kp = 2.0;                     ///< angle_Kp, N m/rad; ESTIMATE, tune on the arm
  double kd = 0.05;                    ///< angle_Kd, N m s/rad; ESTIMATE, tune on the arm
  double controller_timeout_s = 0.25;  ///< the controllers' own timeout (type 59 sub 8)
  double reply_timeout_s = 0.5;        ///< silence longer than this stops the arm
  double max_reply_latency_s = 0.05;   ///< replies later than this are stale (five command periods at 100 Hz)
  double stop_within_s = 3.0;          ///< the most CoastAll() spends repeating its coasts
};

/// DriverLimits with the arm's torque limit and joint ranges, the rest defaults.
DriverLimits DriverLimitsFor(const DdArm& arm);

/// The module ids of the two motors on the link.
struct ArmModules {
  int m1 = 0;  ///< drives theta1
  int m2 = 1;  ///< drives theta2
};

/// One joint's set point after the safety rules.
struct SafeSetpoint {
  double value = 0.0;    ///< rad, what may be sent
  bool clamped = false;  ///< value differs from what was asked
};

/// The joint-limit clamp, then the torque-window clamp around the measured angle q and
/// velocity w (the rules above). Pure; kp > 0, kd >= 0, torque_limit > 0.
SafeSetpoint ClampSetpoint(double q_setpoint, double q, double w, const JointLimits& joint,
                           double kp, double kd, double torque_limit);

/// The arm as last measured, and what was last sent.
struct ArmState {
  Vec2 q = Vec2::Zero();       ///< measured (theta1, theta2), rad
  Vec2 w = Vec2::Zero();       ///< measured joint velocities, rad/s
  Vec2 torque = Vec2::Zero();  ///< sensed est_motor_torque of (m1, m2), N m
  Vec2 q_sent = Vec2::Zero();  ///< the set points sent, rad (after clamping)
  bool clamped = false;        ///< a set point was clamped
  bool fresh = false;          ///< the replies to this command's request have arrived, and not late
  double latency = 0.0;        ///< s, how late the replies come (the set-point echo), the larger of the two modules
  double time = 0.0;           ///< monotonic s: when the oldest of these readings arrived
};

/// The driver. Not thread-safe; one per link.
class ArmDriver {
 public:
  /// A broken line: of the latest frames (at least kBrokenLineFrames of them, good or
  /// bad), more than half refused. On a sound line a refused frame is a rare bit error;
  /// a wrong baud rate, a loose ground or a second talker garbles nearly every frame.
  /// One state request brings 6 replies, so the window spans about three requests.
  static constexpr int kBrokenLineFrames = 16;
  /// How often CoastAll() repeats its coasts, so that one lost frame does not matter.
  static constexpr int kCoastRepeats = 3;
  /// Start() repeats its settings and request this often until a state arrives, s.
  static constexpr double kStartRetryS = 0.02;
  /// Command() sends the gains and timeout again this often, s.
  static constexpr double kSettingsRefreshS = 0.5;
  /// The share of the torque limit the torque window gives the set points.
  static constexpr double kWindowShare = 0.9;

  /// `link` and `log` (CSV event log, may be null) outlive the driver. Throws
  /// std::invalid_argument for limits out of range (kp <= 0, kd < 0, a time <= 0, an
  /// empty joint range) or module ids not two distinct ones in 0 to 63.
  ArmDriver(ByteLink& link, const DriverLimits& limits, ArmModules modules = {},
            Clock clock = SteadyClock(), std::ostream* log = nullptr);
  ArmDriver(const ArmDriver&) = delete;
  ArmDriver& operator=(const ArmDriver&) = delete;
  /// Coasts every module.
  ~ArmDriver();

  /// Sets Kp, Ki = 0, Kd and the controllers' timeout on both modules, then waits up to
  /// reply_timeout_s for a first complete state; DeviceError(kNotResponding) without.
  ArmState Start();
  /// Clamps `q_setpoint` (theta1, theta2) by the rules above, sends both set points,
  /// requests the state and waits for it (at most controller_timeout_s / 5). Returns
  /// the latest state, `fresh` if it answers this request. Throws DeviceError (after
  /// coasting) on silence, a broken line or a failed write; std::logic_error before Start().
  ArmState Command(const Vec2& q_setpoint);
  /// ctrl_coast to every module, kCoastRepeats times, within stop_within_s; never throws.
  void CoastAll() noexcept;

  const ArmState& state() const { return state_; }
  const MotorBus& bus() const { return bus_; }
  const DriverLimits& limits() const { return limits_; }

 private:
  void RequestBoth();
  void SendSettings();
  void UpdateLatency();
  double Tagged(int k, double value, const JointLimits& joint);
  bool Complete() const;
  void TakeState();
  void Await(double cycle_end);
  void CheckLine();
  std::string Silent() const;
  [[noreturn]] void Fail(const DeviceError& error);

  DriverLimits limits_;
  ArmModules modules_;
  Clock clock_;
  MotorBus bus_;
  ArmState state_;
  bool started_ = false;
  std::optional<DeviceError> failure_;
  // The first request not yet answered in full: when it was sent, and the bus's reply
  // sequence then (a reply with a larger one came after it).
  std::optional<double> pending_since_;
  std::uint64_t pending_sequence_ = 0;
  // The set points sent to each module (as the float on the wire) and when; the latest
  // kSentHistory, for the echo's latency.
  static constexpr std::size_t kSentHistory = 256;
  std::deque<std::pair<float, double>> sent_[2];
  std::optional<double> late_since_;  // replies have come late since then
  double settings_sent_ = 0.0;
  // A set point repeated is sent kSentHistory ulps apart at most (repeats_ of them up
  // from repeat_base_), so that every command in the history is a distinct float.
  float repeat_base_[2] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN()};
  int repeats_[2] = {0, 0};
  struct FrameCount {
    std::uint64_t good, bad;
  };
  std::deque<FrameCount> frames_;  // per poll, the latest kBrokenLineFrames frames or more
  std::uint64_t good_seen_ = 0, bad_seen_ = 0;  // the decoder's counters at the last poll
};

}  // namespace tippick
