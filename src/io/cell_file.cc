#include "tippick/io/cell_file.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/SVD>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "geometry/input_file.h"
#include "io/yaml_field.h"
#include "tippick/errors.h"
#include "tippick/io/input_limits.h"

namespace tippick {
namespace {

// A cell file is a few lines; anything much bigger is not one.
constexpr std::uintmax_t kMaxCellBytes = 1u << 20;

using CellField = io::YamlField;
namespace lim = input_limits;

std::string Number(double value) {
  std::ostringstream text;
  text.precision(9);
  text << value + 0.0;  // no "-0"
  return text.str();
}

// [x, y, z], each finite and at most `bound` (m) in magnitude.
Eigen::Vector3d Triple(const CellField& field, double bound, const char* what) {
  if (!field.node().IsSequence() || field.node().size() != 3)
    field.Fail(std::string("expected ") + what);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const CellField item = field.Item(i);
    v[i] = item.Number();
    if (!(std::abs(v[i]) <= bound))
      item.Fail("must be from " + Number(-bound) + " to " + Number(bound) + " m, got " +
                item.node().Scalar());
  }
  return v;
}

// A frame's rotation from its three axes, the columns (each a unit vector in the
// parent frame): unit, orthogonal, right-handed, within the tolerance; the nearest
// exact rotation (U V^T of the SVD) is what is kept.
Eigen::Matrix3d Axes(const CellField& frame) {
  const char* names[3] = {"x_axis", "y_axis", "z_axis"};
  const double tolerance = lim::kCellAxisTolerance;
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    const CellField axis = frame.Required(names[i]);
    m.col(i) = Triple(axis, std::numeric_limits<double>::infinity(), "[x, y, z], a unit vector");
    const double length = m.col(i).norm();
    if (!(std::abs(length - 1.0) <= tolerance))
      axis.Fail("must be a unit vector (length 1 within " + Number(tolerance) +
                "), its length is " + Number(length));
    for (int j = 0; j < i; ++j) {
      const double dot = m.col(i).dot(m.col(j));
      if (!(std::abs(dot) <= tolerance))
        axis.Fail(std::string("must be orthogonal to ") + names[j] + " (dot product 0 within " +
                  Number(tolerance) + "), the dot product is " + Number(dot));
    }
  }
  const Eigen::Vector3d z = m.col(0).cross(m.col(1));
  if (!(z.dot(m.col(2)) > 0.0)) {
    frame.Child("z_axis").Fail(
        "must be x_axis cross y_axis (a right-handed frame), it is the opposite: [" +
        Number(z.x()) + ", " + Number(z.y()) + ", " + Number(z.z()) + "] would be right-handed");
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

RobotCell ParseCell(const std::string& text, const std::string& name) {
  const YAML::Node root = io::ParseYamlText(text, name);
  const CellField top(name, root, "");
  if (!root.IsMap()) top.Fail("a cell file must be a mapping (plane, tool)");
  top.OnlyKeys({"name", "plane", "tool"});

  RobotCell cell;
  cell.name =
      top.Has("name") ? top.Child("name").Text() : std::filesystem::path(name).stem().string();

  const CellField plane = top.Required("plane");
  plane.OnlyKeys({"origin", "x_axis", "y_axis", "z_axis"});
  cell.X_BW.setIdentity();
  cell.X_BW.translation() =
      Triple(plane.Required("origin"), lim::kMaxCellCoordinate, "[x, y, z] in metres");
  cell.X_BW.linear() = Axes(plane);

  const CellField tool = top.Required("tool");
  tool.OnlyKeys({"at", "offset", "x_axis", "y_axis", "z_axis"});
  const CellField at = tool.Required("at");
  const std::string anchor = at.Text();
  if (anchor == "finger1") {
    cell.anchor = ToolAnchor::kFinger1;
  } else if (anchor == "midpoint") {
    cell.anchor = ToolAnchor::kMidpoint;
  } else {
    at.Fail("expected finger1 or midpoint, got '" + anchor + "'");
  }
  if (tool.Has("offset"))
    cell.p_AT_E = Triple(tool.Child("offset"), lim::kMaxCellCoordinate, "[x, y, z] in metres");
  cell.q_ET = Eigen::Quaterniond(Axes(tool)).normalized();
  return cell;
}

}  // namespace

RobotCell ParseCellYaml(const std::string& text, const std::string& name) {
  return io::GuardedParse(name, "cell file", [&] { return ParseCell(text, name); });
}

RobotCell ReadCellFile(const std::string& path) {
  return ParseCellYaml(ReadInputFile(path, kMaxCellBytes, "a cell file"), path);
}

}  // namespace tippick
