#include "tippick/trajectory/robot_frame.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tippick {
namespace {

// |qw| below this at the first sample is 0: its sign is a rounding's, so the first
// non-zero vector component decides instead (a half turn, common in cells, has qw = 0).
constexpr double kZeroComponent = 1e-12;

// A fixed-point number for the CSV; a tiny negative value printed as "-0.000..." is
// written "0.000...", as in the end-effector CSV.
void WriteFixed(std::ostream& out, double value, int digits) {
  char buffer[64];
  const int length = std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  const char* text = buffer;
  bool zero = true;
  for (int i = 1; i < length; ++i) zero = zero && (buffer[i] == '0' || buffer[i] == '.');
  if (buffer[0] == '-' && zero) ++text;
  out << text;
}

// The sign of q that continues `previous` (dot >= 0), or at the first sample
// (previous null) the one with qw >= 0.
Eigen::Quaterniond ContinuousSign(const Eigen::Quaterniond& q, const Eigen::Quaterniond* previous) {
  double lead = 0.0;
  if (previous) {
    lead = q.coeffs().dot(previous->coeffs());
  } else {
    const double components[4] = {q.w(), q.x(), q.y(), q.z()};
    for (const double c : components) {
      if (std::abs(c) > kZeroComponent) {
        lead = c;
        break;
      }
    }
  }
  if (lead >= 0.0) return q;
  return Eigen::Quaterniond(-q.coeffs());
}

}  // namespace

ToolPose ToolPoseInBase(const RobotCell& cell, const EndEffectorPose& pose, double delta) {
  const Eigen::AngleAxisd R_WE(pose.phi, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d p_WE(pose.p_WF1.x(), pose.p_WF1.y(), 0.0);
  const Eigen::Vector3d p_EA = cell.anchor == ToolAnchor::kMidpoint
                                   ? Eigen::Vector3d(0.5 * delta, 0.0, 0.0)
                                   : Eigen::Vector3d::Zero();
  const Eigen::Vector3d p_WT = p_WE + R_WE * (p_EA + cell.p_AT_E);
  ToolPose out;
  out.p_BT = cell.X_BW * p_WT;
  out.q_BT =
      (Eigen::Quaterniond(cell.X_BW.linear()) * Eigen::Quaterniond(R_WE) * cell.q_ET).normalized();
  return out;
}

std::vector<std::string> RobotFrameColumns() {
  return {"time_s", "x_m", "y_m", "z_m", "qw", "qx", "qy", "qz", "plan_time_s"};
}

void WriteRobotFrameCsv(const PlanTrajectory& timed, const RobotCell& cell, double rate_hz,
                        std::ostream& csv) {
  if (!timed.ok) throw std::invalid_argument("WriteRobotFrameCsv: the plan was not timed");
  if (timed.joint_space || timed.trajectory.dimension() != 3)
    throw std::invalid_argument(
        "WriteRobotFrameCsv: needs the end-effector trajectory (x, y, phi)");
  const std::vector<std::string> columns = RobotFrameColumns();
  for (std::size_t c = 0; c < columns.size(); ++c) csv << (c ? "," : "") << columns[c];
  csv << '\n';
  Eigen::Quaterniond previous;
  bool first = true;
  for (const double t : SampleTimes(timed.trajectory.duration(), rate_hz)) {
    if (!csv) return;
    const Eigen::VectorXd q = timed.trajectory.Position(t);
    ToolPose tool = ToolPoseInBase(cell, EndEffectorPose{Vec2(q[0], q[1]), q[2]}, timed.delta);
    tool.q_BT = ContinuousSign(tool.q_BT, first ? nullptr : &previous);
    previous = tool.q_BT;
    first = false;
    const double values[7] = {tool.p_BT.x(), tool.p_BT.y(), tool.p_BT.z(), tool.q_BT.w(),
                              tool.q_BT.x(), tool.q_BT.y(), tool.q_BT.z()};
    WriteFixed(csv, t, 6);
    for (const double v : values) {
      csv << ',';
      WriteFixed(csv, v, 9);
    }
    csv << ',';
    WriteFixed(csv, PlanTimeAt(timed, t), 6);
    csv << '\n';
  }
}

}  // namespace tippick
