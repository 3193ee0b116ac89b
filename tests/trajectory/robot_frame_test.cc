#include "tippick/trajectory/robot_frame.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tippick/io/cell_file.h"
#include "tippick/io/plan_file.h"

namespace tippick {
namespace {

// The CSV's rows as numbers, after checking its header.
std::vector<std::vector<double>> CsvRows(const std::string& text,
                                         const std::vector<std::string>& columns) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::string header;
  for (std::size_t c = 0; c < columns.size(); ++c) header += (c ? "," : "") + columns[c];
  REQUIRE(line == header);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    REQUIRE(row.size() == columns.size());
    rows.push_back(row);
  }
  return rows;
}

// A plan timed without an arm: its own times, (x, y, phi) of finger 1.
PlanTrajectory TimedPlan(const std::string& file) {
  const Plan plan = ReadPlanFile(std::string(TIPPICK_TEST_DATA_DIR) + "/plans/" + file);
  PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, std::nullopt);
  REQUIRE(timed.ok);
  return timed;
}

// A timed end-effector path that stands at one pose.
PlanTrajectory StandingAt(const Eigen::Vector3d& x_y_phi, double delta) {
  PlanTrajectory timed;
  timed.ok = true;
  timed.delta = delta;
  timed.trajectory = Trajectory({0.0}, {x_y_phi}, {Eigen::Vector3d::Zero()});
  return timed;
}

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

TEST_CASE(
    "a tool pose is the one computed by hand: plane turned 90 degrees about z and shifted, tool "
    "offset, phi 30 degrees",
    "[robot_frame]") {
  // The cell: W is B turned +90 deg about z and moved to (1, 2, 3), so W's x is B's y,
  // W's y is B's -x: R_BW (x, y, z) = (-y, x, z). The tool centre point is 2 cm along
  // E's y and 5 cm along E's z from the midpoint of fingers 0.1 m apart; T is E turned
  // +90 deg about x: q_ET = (cos 45, sin 45, 0, 0).
  RobotCell cell;
  cell.X_BW.linear() << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  cell.X_BW.translation() = Eigen::Vector3d(1, 2, 3);
  cell.anchor = ToolAnchor::kMidpoint;
  cell.p_AT_E = Eigen::Vector3d(0, 0.02, 0.05);
  cell.q_ET = Eigen::Quaterniond(std::sqrt(0.5), std::sqrt(0.5), 0, 0);
  // Finger 1 at (0.2, 0.3), phi = 30 deg (c = cos 30 = sqrt(3)/2, s = 1/2).
  // p_ET = (0.05, 0, 0) + (0, 0.02, 0.05); R_WE p_ET = (0.05 c - 0.02 s, 0.05 s + 0.02 c, 0.05)
  //      = (0.033301270, 0.042320508, 0.05); p_WT = (0.233301270, 0.342320508, 0.05);
  // p_BT = (1, 2, 3) + (-0.342320508, 0.233301270, 0.05) = (0.657679492, 2.233301270, 3.05).
  // q_BW q_z(30 deg) = q_z(120 deg) = (1/2, 0, 0, sqrt(3)/2); times q_ET = (r, r, 0, 0),
  // r = sqrt(2)/2: w = r/2, v = (r/2, 0, 0) + (0, 0, r sqrt(3)/2) + (0, 0, sqrt(3)/2) x (r, 0, 0)
  // = (r/2, r sqrt(3)/2, r sqrt(3)/2): q_BT = (0.353553391, 0.353553391, 0.612372436, 0.612372436).
  const ToolPose tool = ToolPoseInBase(cell, EndEffectorPose{Vec2(0.2, 0.3), kPi / 6}, 0.1);
  CHECK(tool.p_BT.x() == Approx(0.657679492).margin(1e-9));
  CHECK(tool.p_BT.y() == Approx(2.233301270).margin(1e-9));
  CHECK(tool.p_BT.z() == Approx(3.05).margin(1e-12));
  CHECK(tool.q_BT.w() == Approx(0.353553391).margin(1e-9));
  CHECK(tool.q_BT.x() == Approx(0.353553391).margin(1e-9));
  CHECK(tool.q_BT.y() == Approx(0.612372436).margin(1e-9));
  CHECK(tool.q_BT.z() == Approx(0.612372436).margin(1e-9));

  // The CSV row of the same pose, to the printed digits.
  std::ostringstream csv;
  WriteRobotFrameCsv(StandingAt(Eigen::Vector3d(0.2, 0.3, kPi / 6), 0.1), cell, 100.0, csv);
  CHECK(csv.str() ==
        "time_s,x_m,y_m,z_m,qw,qx,qy,qz,plan_time_s\n"
        "0.000000,0.657679492,2.233301270,3.050000000,0.353553391,0.353553391,0.612372436,0."
        "612372436,0.000000\n");

  // phi a whole turn on is the same pose; its product q_z(phi + 2 pi) = -q_z(phi) is
  // negated back, so that qw >= 0 at the first sample.
  const ToolPose turned = ToolPoseInBase(cell, EndEffectorPose{Vec2(0.2, 0.3), kPi / 6 + 2 * kPi}, 0.1);
  CHECK(turned.q_BT.coeffs().isApprox(-tool.q_BT.coeffs(), 1e-12));
  std::ostringstream turned_csv;
  WriteRobotFrameCsv(StandingAt(Eigen::Vector3d(0.2, 0.3, kPi / 6 + 2 * kPi), 0.1), cell, 100.0, turned_csv);
  CHECK(turned_csv.str() == csv.str());

  // With finger 1 as the anchor the midpoint's (0.05 c, 0.05 s) = (0.043301270, 0.025)
  // in W, i.e. (-0.025, 0.043301270) in B, drops out.
  cell.anchor = ToolAnchor::kFinger1;
  const ToolPose at_finger1 = ToolPoseInBase(cell, EndEffectorPose{Vec2(0.2, 0.3), kPi / 6}, 0.1);
  CHECK(at_finger1.p_BT.x() == Approx(0.657679492 + 0.025).margin(1e-9));
  CHECK(at_finger1.p_BT.y() == Approx(2.233301270 - 0.043301270).margin(1e-9));
  CHECK(at_finger1.q_BT.coeffs().isApprox(tool.q_BT.coeffs(), 1e-15));
}

TEST_CASE("tool quaternions are unit and continuous over a whole plan whose phi turns almost twice",
          "[robot_frame]") {
  // The potato chip carton's place turns phi from 0.13 rad to -11.0 rad, so every
  // component of q_z(phi) changes sign; the rotation between two samples is the turn
  // of phi between them (the cell's rotations are fixed), so the chord between two
  // consecutive unit quaternions of the continuing sign is 2 sin(|dphi| / 4).
  const PlanTrajectory timed = TimedPlan("potato_chip_carton_mdf_place_swing.json");
  const RobotCell cell =
      ReadCellFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/cells/sawyer_table.yaml");
  std::ostringstream tool_csv;
  WriteRobotFrameCsv(timed, cell, 100.0, tool_csv);
  const auto tool = CsvRows(tool_csv.str(), RobotFrameColumns());
  const auto ee = CsvRows(TrajectoryCsv(timed, 100.0), TrajectoryColumns(timed));
  REQUIRE(tool.size() == ee.size());
  REQUIRE(tool.size() > 5000);

  int negative_w = 0, positive_w = 0;
  double phi_low = ee[0][3], phi_high = ee[0][3];
  for (std::size_t k = 0; k < tool.size(); ++k) {
    const Eigen::Vector4d q(tool[k][4], tool[k][5], tool[k][6], tool[k][7]);
    CHECK(std::abs(q.norm() - 1.0) < 2e-9);
    CHECK(tool[k][0] == ee[k][0]);
    CHECK(tool[k].back() == ee[k].back());
    (q[0] < 0 ? negative_w : positive_w) += 1;
    phi_low = std::min(phi_low, ee[k][3]);
    phi_high = std::max(phi_high, ee[k][3]);
    if (k == 0) {
      CHECK(q[0] >= 0.0);
      continue;
    }
    const Eigen::Vector4d before(tool[k - 1][4], tool[k - 1][5], tool[k - 1][6], tool[k - 1][7]);
    const double dphi = ee[k][3] - ee[k - 1][3];
    CHECK((q - before).norm() == Approx(2.0 * std::sin(std::abs(dphi) / 4.0)).margin(1e-8));
  }
  CHECK(phi_high - phi_low > 10.0);
  CHECK(negative_w > 100);
  CHECK(positive_w > 100);
}

TEST_CASE(
    "a half-turn tool orientation at the first sample takes the sign of its first non-zero "
    "component",
    "[robot_frame]") {
  // The bundled Sawyer cell at phi = 0: T's axes in B are x = (0, 0, 1), y = (0, -1, 0),
  // z = (1, 0, 0), a half turn about (1, 0, 1) / sqrt(2): q = +-(0, r, 0, r), r = sqrt(2)/2.
  const RobotCell cell =
      ReadCellFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/cells/sawyer_table.yaml");
  std::ostringstream csv;
  WriteRobotFrameCsv(StandingAt(Eigen::Vector3d(0, 0, 0), 0.06), cell, 100.0, csv);
  const auto rows = CsvRows(csv.str(), RobotFrameColumns());
  REQUIRE(rows.size() == 1);
  // The tool centre point is the midpoint (0.03, 0) in W: 0.03 m along B's -y from the origin.
  CHECK(rows[0][1] == Approx(0.65).margin(1e-12));
  CHECK(rows[0][2] == Approx(-0.03).margin(1e-12));
  CHECK(rows[0][3] == Approx(-0.12).margin(1e-12));
  CHECK(rows[0][4] == 0.0);
  CHECK(rows[0][5] == Approx(std::sqrt(0.5)).margin(1e-9));
  CHECK(rows[0][6] == 0.0);
  CHECK(rows[0][7] == Approx(std::sqrt(0.5)).margin(1e-9));
}

TEST_CASE("tool poses mapped back into the plan's plane give finger 1 and phi", "[robot_frame]") {
  // A cell in no special position: W and T turned about skew axes, a tool offset in
  // all three axes. The way back uses rotation matrices, not the quaternion products.
  const char* const files[] = {"container_50ml_mdf_place_grazing.json",
                               "potato_chip_carton_mdf_place_swing.json"};
  const ToolAnchor anchors[] = {ToolAnchor::kFinger1, ToolAnchor::kMidpoint};
  for (int i = 0; i < 2; ++i) {
    CAPTURE(files[i]);
    RobotCell cell;
    cell.X_BW.linear() =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    cell.X_BW.translation() = Eigen::Vector3d(0.4, -0.3, 0.25);
    cell.anchor = anchors[i];
    cell.p_AT_E = Eigen::Vector3d(0.01, -0.02, 0.03);
    cell.q_ET =
        Eigen::Quaterniond(Eigen::AngleAxisd(-2.1, Eigen::Vector3d(0.3, 0.4, -1).normalized()));
    const PlanTrajectory timed = TimedPlan(files[i]);
    std::ostringstream tool_csv;
    WriteRobotFrameCsv(timed, cell, 50.0, tool_csv);
    const auto tool = CsvRows(tool_csv.str(), RobotFrameColumns());
    const auto ee = CsvRows(TrajectoryCsv(timed, 50.0), TrajectoryColumns(timed));
    REQUIRE(tool.size() == ee.size());

    const Eigen::Matrix3d R_BW = cell.X_BW.linear();
    const Eigen::Matrix3d R_ET = cell.q_ET.toRotationMatrix();
    const Eigen::Vector3d p_EA(anchors[i] == ToolAnchor::kMidpoint ? 0.5 * timed.delta : 0.0, 0, 0);
    double worst_position = 0, worst_phi = 0, worst_tilt = 0;
    for (std::size_t k = 0; k < tool.size(); ++k) {
      const Eigen::Vector3d p_BT(tool[k][1], tool[k][2], tool[k][3]);
      const Eigen::Quaterniond q_BT(tool[k][4], tool[k][5], tool[k][6], tool[k][7]);
      const Eigen::Matrix3d R_WE =
          R_BW.transpose() * q_BT.normalized().toRotationMatrix() * R_ET.transpose();
      const Eigen::Vector3d p_WT = R_BW.transpose() * (p_BT - cell.X_BW.translation());
      const Eigen::Vector3d p_WF1 = p_WT - R_WE * (p_EA + cell.p_AT_E);
      worst_position = std::max({worst_position, std::abs(p_WF1.x() - ee[k][4]),
                                 std::abs(p_WF1.y() - ee[k][5]), std::abs(p_WF1.z())});
      worst_phi =
          std::max(worst_phi, std::abs(WrapAngle(std::atan2(R_WE(1, 0), R_WE(0, 0)) - ee[k][3])));
      worst_tilt = std::max(worst_tilt, std::abs(R_WE(2, 2) - 1.0));
    }
    CHECK(worst_position < 1e-8);
    CHECK(worst_phi < 1e-8);
    CHECK(worst_tilt < 1e-8);
  }
}

TEST_CASE("tool poses are written only for an end-effector trajectory", "[robot_frame]") {
  std::ostringstream csv;
  PlanTrajectory not_timed;
  CHECK_THROWS_AS(WriteRobotFrameCsv(not_timed, RobotCell{}, 100.0, csv), std::invalid_argument);
  PlanTrajectory joints = StandingAt(Eigen::Vector3d::Zero(), 0.05);
  joints.joint_space = true;
  joints.trajectory = Trajectory({0.0}, {Eigen::Vector2d::Zero()}, {Eigen::Vector2d::Zero()});
  CHECK_THROWS_AS(WriteRobotFrameCsv(joints, RobotCell{}, 100.0, csv), std::invalid_argument);
  CHECK(csv.str().empty());
}

}  // namespace tippick
