#include "tippick/io/cell_file.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "tippick/errors.h"

namespace tippick {
namespace {

// The cell of the hand computation in robot_frame_test.cc: W turned +90 deg about B's
// z and moved to (1, 2, 3); T turned +90 deg about E's x, 2 cm and 5 cm off the midpoint.
const char* const kTurnedCell = R"(name: turned
plane:
  origin: [1, 2, 3]
  x_axis: [0, 1, 0]
  y_axis: [-1, 0, 0]
  z_axis: [0, 0, 1]
tool:
  at: midpoint
  offset: [0, 0.02, 0.05]
  x_axis: [1, 0, 0]
  y_axis: [0, 0, 1]
  z_axis: [0, -1, 0]
)";

// kTurnedCell with `from` replaced by `to` (which must be there).
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = kTurnedCell;
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseCellYaml(text, "c.yaml");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kInvalidData);
    return e.what();
  }
  FAIL("no error for:\n" << text);
  return "";
}

}  // namespace

TEST_CASE("a cell file gives the frames it names", "[cell_file]") {
  const RobotCell cell = ParseCellYaml(kTurnedCell, "turned.yaml");
  CHECK(cell.name == "turned");
  Eigen::Matrix3d R_BW;
  R_BW << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // columns: the plan's x, y, z in B
  CHECK(cell.X_BW.linear().isApprox(R_BW, 1e-15));
  CHECK(cell.X_BW.translation() == Eigen::Vector3d(1, 2, 3));
  CHECK(cell.anchor == ToolAnchor::kMidpoint);
  CHECK(cell.p_AT_E == Eigen::Vector3d(0, 0.02, 0.05));
  // A quarter turn about x: (cos 45, sin 45, 0, 0), either sign.
  const Eigen::Quaterniond quarter_x(std::sqrt(0.5), std::sqrt(0.5), 0, 0);
  CHECK(std::abs(cell.q_ET.coeffs().dot(quarter_x.coeffs())) == Approx(1.0).margin(1e-15));
}

TEST_CASE("a cell's offset defaults to zero and its name to the file's", "[cell_file]") {
  const RobotCell cell = ParseCellYaml(Edited("name: turned\n", ""), "dir/my_cell.yaml");
  CHECK(cell.name == "my_cell");
  const RobotCell no_offset = ParseCellYaml(Edited("  offset: [0, 0.02, 0.05]\n", ""), "c.yaml");
  CHECK(no_offset.p_AT_E == Eigen::Vector3d::Zero());
  CHECK(ParseCellYaml(Edited("at: midpoint", "at: finger1"), "c.yaml").anchor ==
        ToolAnchor::kFinger1);
}

TEST_CASE("axes typed to seven decimals are accepted and kept as the nearest exact rotation",
          "[cell_file]") {
  // The plane turned 45 deg about B's z: 0.7071068 is 1.2e-8 off sqrt(1/2).
  const std::string text =
      Edited("  x_axis: [0, 1, 0]\n  y_axis: [-1, 0, 0]\n",
             "  x_axis: [0.7071068, 0.7071068, 0]\n  y_axis: [-0.7071068, 0.7071068, 0]\n");
  const RobotCell cell = ParseCellYaml(text, "c.yaml");
  const Eigen::Matrix3d R = cell.X_BW.linear();
  CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(R.determinant() == Approx(1.0).margin(1e-15));
  CHECK(R(0, 0) == Approx(std::sqrt(0.5)).margin(1e-15));
  CHECK(R(1, 0) == Approx(std::sqrt(0.5)).margin(1e-15));
  CHECK(std::abs(cell.q_ET.norm() - 1.0) < 1e-15);
}

TEST_CASE("the bundled Sawyer cell faces the robot and points the tool into the plane",
          "[cell_file]") {
  const RobotCell cell =
      ReadCellFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/cells/sawyer_table.yaml");
  CHECK(cell.name == "sawyer_table");
  CHECK(cell.anchor == ToolAnchor::kMidpoint);
  // The plan's z (out of the plane) points back at the base; its y is up.
  CHECK(cell.X_BW.linear().col(2).isApprox(Eigen::Vector3d(-1, 0, 0)));
  CHECK(cell.X_BW.linear().col(1).isApprox(Eigen::Vector3d(0, 0, 1)));
  // The tool's approach axis (T's z) in B, at phi = 0: forward, away from the base.
  const Eigen::Matrix3d R_BT = cell.X_BW.linear() * cell.q_ET.toRotationMatrix();
  CHECK(R_BT.col(2).isApprox(Eigen::Vector3d(1, 0, 0)));
  // The jaws (T's y) along the finger line, the plan's x: B's -y.
  CHECK(R_BT.col(1).isApprox(Eigen::Vector3d(0, -1, 0)));
}

TEST_CASE("bad cell files are one-line errors naming the file, the line and the field",
          "[cell_file]") {
  struct Case {
    std::string text;
    std::vector<std::string> words;
  };
  const Case cases[] = {
      {Edited("x_axis: [0, 1, 0]", "x_axis: [0, 1.001, 0]"),
       {"line 4", "plane.x_axis", "unit vector", "1.001"}},
      {Edited("y_axis: [-1, 0, 0]", "y_axis: [-1, 0.01, 0]"), {"plane.y_axis", "length"}},
      {Edited("y_axis: [-1, 0, 0]", "y_axis: [0.6, 0.8, 0]"),
       {"plane.y_axis", "orthogonal to x_axis", "0.8"}},
      {Edited("z_axis: [0, 0, 1]", "z_axis: [0, 0, -1]"),
       {"plane.z_axis", "right-handed", "[0, 0, 1]"}},
      {Edited("  z_axis: [0, -1, 0]\n", ""), {"tool", "missing required field 'z_axis'"}},
      {Edited("z_axis: [0, -1, 0]", "z_axis: [0, -1]"), {"tool.z_axis", "[x, y, z]"}},
      {Edited("origin: [1, 2, 3]", "origin: [1, 2, .nan]"), {"plane.origin[2]", "finite"}},
      {Edited("origin: [1, 2, 3]", "origin: [1, 2e300, 3]"), {"plane.origin[1]", "10 m"}},
      {Edited("offset: [0, 0.02, 0.05]", "offset: [0, 11, 0.05]"), {"tool.offset[1]", "10 m"}},
      {Edited("at: midpoint", "at: finger2"), {"tool.at", "finger1 or midpoint", "finger2"}},
      {Edited("origin: [1, 2, 3]", "origin: [1, 2, 3]\n  origin: [0, 0, 0]"),
       {"line 4", "plane.origin", "duplicate key"}},
      {Edited("name: turned", "name: turned\nrobot: sawyer"), {"robot", "unknown field"}},
      {Edited("tool:\n", "tools:\n"), {"tools", "unknown field"}},
      {"- a list\n", {"c.yaml", "mapping"}},
      {Edited("at: midpoint", "at: [mid]"), {"tool.at", "string"}},
  };
  for (const Case& c : cases) {
    CAPTURE(c.text);
    const std::string what = ErrorOf(c.text);
    CHECK(what.rfind("c.yaml: ", 0) == 0);
    CHECK(what.find('\n') == std::string::npos);
    for (const std::string& word : c.words) {
      CAPTURE(what, word);
      CHECK(what.find(word) != std::string::npos);
    }
  }
}

TEST_CASE("a missing cell file is unreadable", "[cell_file]") {
  try {
    ReadCellFile("no/such/cell.yaml");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kUnreadable);
    CHECK(std::string(e.what()).find("no/such/cell.yaml") != std::string::npos);
  }
}

}  // namespace tippick
