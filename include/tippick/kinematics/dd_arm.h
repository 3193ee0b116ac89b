#pragma once
/// The paper's 2-DOF direct-drive arm (Sec. V-A) as we read it: a parallelogram
/// five-bar linkage with two collinear motor axes at the base B.
///
/// Link a (length L_a) turns with motor M1 at theta1 about B; the end-effector is
/// pinned at its far joint J = B + L_a (cos theta1, sin theta1) and turns with
/// motor M2 (through the parallelogram) at phi = theta2 + phi_offset. Finger 1 sits
/// at J plus a fixed offset in the end-effector frame E (zero on the paper's arm),
/// finger 2 at distance delta along E's x axis. Hence: both motors at equal speed
/// rotate everything about B (tip), M2 alone rotates the end-effector about finger 1
/// (regrasp), M1 alone moves finger 1 on the circle of radius L_a about B with phi
/// fixed (the arm's only "lift"). Frame W is the plan's world frame.

#include <Eigen/Core>
#include <string>

#include "tippick/types.h"

namespace tippick {

/// Range, speed and acceleration limits of one joint. Radians, seconds.
struct JointLimits {
  double min = -3.141592653589793;  ///< rad
  double max = 3.141592653589793;   ///< rad
  double max_speed = 1.0;           ///< rad/s
  double max_acceleration = 4.0;    ///< rad/s^2
};

/// Facts of the motors and controllers; kept for torque checks and the hardware driver.
struct DdArmMotors {
  std::string model;                 ///< motor, e.g. iPower GBM6212H-150T
  std::string controller;            ///< e.g. IQinetics IQ-MC-17-15-24C-H
  std::string link;                  ///< serial link, e.g. FTDI USB-UART
  double torque_limit = 0.5;         ///< N m, per motor
  int counts_per_revolution = 4096;  ///< position sensing resolution
  double torque_error = 0.2;         ///< relative error of the current-based torque estimate
  int m1_module = 0;                 ///< IQUART module id of M1's controller, 0..63
  int m2_module = 1;                 ///< IQUART module id of M2's controller, 0..63, not M1's
  int baud = 115200;                 ///< serial link's baud rate, bit/s
  double angle_kp = 20.0;            ///< N m/rad: the angle controllers' stiffness the host sets (ESTIMATE)
  double angle_kd = 0.1;             ///< N m s/rad: their damping (ESTIMATE)
  double controller_timeout = 0.25;  ///< s: with no message for this long a controller coasts
};

/// Mass of one moving part of the arm; zero (the default) leaves the part out of the torques.
struct PartMass {
  double mass = 0.0;        ///< kg
  Vec2 com = Vec2::Zero();  ///< m, the centre of mass in the part's own frame
};

/// Where the motor axis B sits in W.
enum class ArmBasePlacement {
  kWorldPoint,    ///< at DdArm::p_WB as given
  kFirstTipPole,  ///< at the pole of the plan's first tip step (the paper's setup)
};

/// An immutable description of the arm; the algorithms below are free functions.
struct DdArm {
  std::string name = "dd_arm";
  double link_a = 0.05;         ///< L_a, m: motor axis B to the pin J
  Vec2 p_JF1_E = Vec2::Zero();  ///< finger 1 from J in frame E, m (zero: finger 1 at J)
  double phi_offset = 0.0;      ///< rad: phi = theta2 + phi_offset
  ArmBasePlacement base = ArmBasePlacement::kWorldPoint;
  Vec2 p_WB = Vec2::Zero();       ///< motor axis in W, m (resolved for kFirstTipPole)
  double reach_tolerance = 1e-3;  ///< m: how far finger 1 may be off the reachable circle
  JointLimits theta1;             ///< M1
  JointLimits theta2;             ///< M2
  DdArmMotors motors;
  PartMass end_effector;  ///< frame E: origin at finger 1, x axis towards finger 2
  PartMass link_a_mass;   ///< frame A: origin at B, x axis along B -> J (turns with theta1)
};

/// End-effector pose: finger 1's position in W and phi, the angle of finger1 -> finger2.
struct EndEffectorPose {
  Vec2 p_WF1 = Vec2::Zero();
  double phi = 0.0;
};

/// The pin J in W at joint angles q = (theta1, theta2).
Vec2 DdArmPin(const DdArm& arm, const Vec2& q);

/// Forward kinematics: the end-effector pose at q = (theta1, theta2).
EndEffectorPose DdArmForward(const DdArm& arm, const Vec2& q);

/// d(finger1_x, finger1_y, phi) / d(theta1, theta2) at q; equals d(J, phi)/dq when
/// finger 1 sits at J.
Eigen::Matrix<double, 3, 2> DdArmJacobian(const DdArm& arm, const Vec2& q);

/// Joint torques (M1, M2) that hold the end-effector still at q against an external
/// wrench on it, F = (Fx, Fy, M) in W with M about finger 1 (N, N m): tau = -J^T F, from
/// virtual work (tau . dq + F . d(finger1_x, finger1_y, phi) = 0). N m.
Vec2 DdArmHoldingTorque(const DdArm& arm, const Vec2& q, const Wrench& F_F1_W);

/// Joint torques (M1, M2) that hold the arm's own parts at q against gravity g (m/s^2,
/// along -y of W): the end-effector's weight through DdArmHoldingTorque, link a's on M1
/// alone. Zero for massless parts. N m.
Vec2 DdArmGravityTorque(const DdArm& arm, const Vec2& q, double g = kStandardGravity);

/// What inverse kinematics found for one pose.
struct DdArmIkResult {
  Vec2 q = Vec2::Zero();     ///< (theta1, theta2), each the 2 pi branch nearest q_near
  double reach_error = 0.0;  ///< |J - B| - L_a, m: signed distance of J from the reachable circle
};

/// Inverse kinematics of the pose: theta1 = atan2(J - B), theta2 = phi - phi_offset,
/// each taken on the branch nearest q_near (so a path unwraps continuously). The
/// pose is reachable when |reach_error| <= reach_tolerance; theta1 is then the angle of
/// the nearest point on the circle. When J is at B, theta1 is q_near's.
DdArmIkResult DdArmInverse(const DdArm& arm, const EndEffectorPose& pose, const Vec2& q_near);

/// Angle a + 2 pi k nearest to `near`.
double NearestBranch(double a, double near);

}  // namespace tippick
