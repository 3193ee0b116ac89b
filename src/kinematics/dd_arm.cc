#include "tippick/kinematics/dd_arm.h"

#include <cmath>

namespace tippick {
namespace {

constexpr double kTwoPi = 6.283185307179586;

}  // namespace

double NearestBranch(double a, double near) { return a + kTwoPi * std::round((near - a) / kTwoPi); }

Vec2 DdArmPin(const DdArm& arm, const Vec2& q) {
  return arm.p_WB + arm.link_a * Vec2(std::cos(q[0]), std::sin(q[0]));
}

EndEffectorPose DdArmForward(const DdArm& arm, const Vec2& q) {
  const double phi = q[1] + arm.phi_offset;
  return EndEffectorPose{DdArmPin(arm, q) + Rotate(phi, arm.p_JF1_E), phi};
}

Eigen::Matrix<double, 3, 2> DdArmJacobian(const DdArm& arm, const Vec2& q) {
  const double phi = q[1] + arm.phi_offset;
  // J moves with theta1 only; the finger offset turns with phi, i.e. with theta2 only.
  const Vec2 dJ_dtheta1 = arm.link_a * Vec2(-std::sin(q[0]), std::cos(q[0]));
  const Vec2 offset_W = Rotate(phi, arm.p_JF1_E);
  const Vec2 doffset_dtheta2(-offset_W.y(), offset_W.x());
  Eigen::Matrix<double, 3, 2> jacobian;
  // clang-format off
  jacobian << dJ_dtheta1.x(), doffset_dtheta2.x(),
              dJ_dtheta1.y(), doffset_dtheta2.y(),
              0.0, 1.0;
  // clang-format on
  return jacobian;
}

Vec2 DdArmHoldingTorque(const DdArm& arm, const Vec2& q, const Wrench& F_F1_W) {
  return -(DdArmJacobian(arm, q).transpose() * F_F1_W);
}

Vec2 DdArmGravityTorque(const DdArm& arm, const Vec2& q, double g) {
  const EndEffectorPose pose = DdArmForward(arm, q);
  const Vec2 weight(0.0, -arm.end_effector.mass * g);
  const Vec2 p_F1C_W = Rotate(pose.phi, arm.end_effector.com);
  Vec2 tau = DdArmHoldingTorque(arm, q, Wrench(weight.x(), weight.y(), Cross(p_F1C_W, weight)));
  // Link a's potential m g y_C rises by m g (R(theta1) com).x per radian of theta1.
  tau[0] += arm.link_a_mass.mass * g * Rotate(q[0], arm.link_a_mass.com).x();
  return tau;
}

DdArmIkResult DdArmInverse(const DdArm& arm, const EndEffectorPose& pose, const Vec2& q_near) {
  DdArmIkResult result;
  result.q[1] = NearestBranch(pose.phi - arm.phi_offset, q_near[1]);
  const Vec2 p_WJ = pose.p_WF1 - Rotate(pose.phi, arm.p_JF1_E);
  const Vec2 p_BJ = p_WJ - arm.p_WB;
  const double radius = p_BJ.norm();
  result.reach_error = radius - arm.link_a;
  // At B every theta1 is as good (and as wrong) as any other: keep the previous one.
  result.q[0] =
      radius > 1e-12 ? NearestBranch(std::atan2(p_BJ.y(), p_BJ.x()), q_near[0]) : q_near[0];
  return result;
}

}  // namespace tippick
