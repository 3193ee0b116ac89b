#pragma once
/// A plan's timed motion as tool poses in a robot's base frame: where the plan's plane
/// sits in a robot cell and which frame the robot's tool is (docs/cell-format.md).
///
/// Frames: B, the robot's base; W, the plan's frame (x right, y up, z out of the
/// plane, docs/spec/plan-format.md); E, the plan's end-effector (origin at finger 1,
/// x from finger 1 to finger 2, z along W's z, so E is W turned by phi about z); T,
/// the robot's tool frame, its origin the tool centre point.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ostream>
#include <string>
#include <vector>

#include "tippick/kinematics/dd_arm.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick {

/// The point of the plan's end-effector that the tool centre point is given from.
enum class ToolAnchor { kFinger1, kMidpoint };

/// A robot cell: the plan's plane in the base frame and the tool frame on the plan's
/// end-effector. Rotations are exact (unit quaternions, orthonormal matrices).
struct RobotCell {
  std::string name;
  Eigen::Isometry3d X_BW = Eigen::Isometry3d::Identity();  ///< W in B, m
  ToolAnchor anchor = ToolAnchor::kFinger1;                ///< what p_AT_E starts from
  Eigen::Vector3d p_AT_E = Eigen::Vector3d::Zero();  ///< m, anchor A to the tool centre point, in E
  Eigen::Quaterniond q_ET = Eigen::Quaterniond::Identity();  ///< T's orientation in E
};

/// A tool pose in B: the tool centre point (m) and T's orientation.
struct ToolPose {
  Eigen::Vector3d p_BT = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_BT = Eigen::Quaterniond::Identity();
};

/// Where the tool is when the plan's end-effector is at `pose` (finger 1 in W, phi)
/// with the fingers `delta` m apart: X_BT = X_BW X_WE X_ET. q_BT = q_BW q_z(phi) q_ET
/// as that product, so an unwrapped, continuous phi gives continuous quaternions.
ToolPose ToolPoseInBase(const RobotCell& cell, const EndEffectorPose& pose, double delta);

/// CSV column names: time_s, x_m, y_m, z_m (the tool centre point in B), qw, qx, qy,
/// qz (T's orientation in B, unit), plan_time_s.
std::vector<std::string> RobotFrameColumns();

/// Streams the tool poses of an end-effector trajectory (TimePlan without an arm) at
/// SampleTimes(duration, rate_hz) to `out`: header, then one row per sample; times
/// as %.6f, every other value as %.9f (no exponents, no "-0"). The quaternions' sign
/// makes qw >= 0 at the first sample (when |qw| <= 1e-12 there, the first larger of
/// qx, qy, qz > 0) and then keeps each sample's dot product with the one before >= 0, so the
/// sequence is continuous. Stops at the first row after `out` fails. Throws
/// std::invalid_argument when `timed` is not ok or is in joint space. The file is io's
/// (WriteFileAtomically).
void WriteRobotFrameCsv(const PlanTrajectory& timed, const RobotCell& cell, double rate_hz,
                        std::ostream& out);

}  // namespace tippick
