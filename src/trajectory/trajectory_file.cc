// Trajectory CSVs: sampling and writing a timed plan, and reading the file back (the
// samples a replay drives the fingers along).

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/input_file.h"
#include "tippick/errors.h"
#include "tippick/trajectory/trajectory.h"
#include "trajectory/fixed_text.h"

namespace tippick {
namespace {

constexpr std::size_t kMaxSamples = 10'000'000;
// Bytes of a trajectory file: the trajectory's cap of 10 million samples
// (trajectory.cc) at up to ~180 bytes a row (~145 without an arm, ~160 with one, as
// TrajectoryCsv writes them) is 1.8 GB; 3 GiB leaves room for a few more columns.
// The file is held whole while it is parsed, and its samples take a third of it.
constexpr std::uintmax_t kMaxTrajectoryBytes = std::uintmax_t{3} << 30;

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double Number(const std::string& cell, const std::string& where) {
  const char* begin = cell.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (cell.empty() || end != begin + cell.size() || errno == ERANGE || !std::isfinite(value))
    ThrowInvalidData(where + ": '" + cell + "' is not a finite number");
  return value;
}

// Where motion time t falls among the waypoints: between waypoint `from` and `to` at
// the fraction u in [0, 1) of the way (from == to, u == 0 at or beyond either end).
struct WaypointSpan {
  std::size_t from = 0, to = 0;
  double u = 0.0;
};

WaypointSpan SpanAt(const std::vector<double>& m, double t) {
  if (t <= m.front()) return {};
  if (t >= m.back()) return {m.size() - 1, m.size() - 1, 0.0};
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(m.begin(), m.end(), t) - m.begin());
  return {k - 1, k, (t - m[k - 1]) / (m[k] - m[k - 1])};  // m[k] > t >= m[k - 1]
}

}  // namespace

std::vector<double> SampleTimes(double duration, double rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) ThrowInvalidData("sample rate must be > 0 Hz");
  const double count = std::floor(duration * rate_hz) + 2.0;
  if (!(count <= static_cast<double>(kMaxSamples))) {
    ThrowInvalidData("sampling " + FixedText("%.6g", duration) + " s at " + FixedText("%.6g", rate_hz) +
                     " Hz would give more than " + std::to_string(kMaxSamples) + " samples");
  }
  std::vector<double> times;
  // i / rate rather than a running sum, so late samples do not drift.
  for (std::size_t i = 0;; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    if (!(t < duration - 1e-9) && i > 0) break;
    times.push_back(t);
  }
  if (duration > times.back()) times.push_back(duration);
  return times;
}

double PlanTimeAt(const PlanTrajectory& timed, double t) {
  const std::vector<double>& p = timed.plan_times;
  if (timed.waypoint_times.empty() || timed.waypoint_times.size() != p.size()) return t;
  const WaypointSpan s = SpanAt(timed.waypoint_times, t);
  return p[s.from] + s.u * (p[s.to] - p[s.from]);
}

Vec2 TorqueAt(const PlanTrajectory& timed, double t) {
  const std::vector<Vec2>& tau = timed.waypoint_torques;
  if (timed.waypoint_times.empty() || timed.waypoint_times.size() != tau.size()) return Vec2::Zero();
  const WaypointSpan s = SpanAt(timed.waypoint_times, t);
  return tau[s.from] + s.u * (tau[s.to] - tau[s.from]);
}

int StepAt(const PlanTrajectory& timed, double t) {
  const std::vector<int>& steps = timed.waypoint_steps;
  if (timed.waypoint_times.empty() || timed.waypoint_times.size() != steps.size()) return 0;
  const WaypointSpan s = SpanAt(timed.waypoint_times, t);
  return steps[s.u > 0.0 ? s.to : s.from];
}

std::vector<std::string> TrajectoryColumns(const PlanTrajectory& timed) {
  std::vector<std::string> columns{"time_s",      "x_m",         "y_m",         "phi_rad",
                                   "finger1_x_m", "finger1_y_m", "finger2_x_m", "finger2_y_m"};
  if (timed.joint_space) {
    columns.insert(columns.end(),
                   {"theta1_rad", "theta2_rad", "theta1_rad_s", "theta2_rad_s", "tau1_nm", "tau2_nm"});
  } else {
    columns.insert(columns.end(), {"x_m_s", "y_m_s", "phi_rad_s"});
  }
  columns.push_back("plan_time_s");
  if (timed.joint_space) columns.insert(columns.end(), {"step_index", "step_kind"});
  return columns;
}

std::vector<double> TrajectoryRow(const PlanTrajectory& timed, double t) {
  const Eigen::VectorXd q = timed.trajectory.Position(t);
  const Eigen::VectorXd q_dot = timed.trajectory.Velocity(t);
  EndEffectorPose pose;
  if (timed.joint_space) {
    pose = DdArmForward(timed.arm, Vec2(q[0], q[1]));
  } else {
    pose = EndEffectorPose{Vec2(q[0], q[1]), q[2]};
  }
  const Vec2 p_WF2 = pose.p_WF1 + timed.delta * Vec2(std::cos(pose.phi), std::sin(pose.phi));
  std::vector<double> row{t,         pose.p_WF1.x(), pose.p_WF1.y(),
                          pose.phi,  pose.p_WF1.x(), pose.p_WF1.y(),
                          p_WF2.x(), p_WF2.y()};
  // Joint angles are columns of their own; end-effector coordinates already are.
  if (timed.joint_space) row.insert(row.end(), q.data(), q.data() + q.size());
  row.insert(row.end(), q_dot.data(), q_dot.data() + q_dot.size());
  if (timed.joint_space) {
    const Vec2 tau = TorqueAt(timed, t);
    row.insert(row.end(), {tau[0], tau[1]});
  }
  row.push_back(PlanTimeAt(timed, t));
  if (timed.joint_space) row.push_back(StepAt(timed, t));
  return row;
}

void WriteTrajectoryCsv(const PlanTrajectory& timed, double rate_hz, std::ostream& csv) {
  if (!timed.ok) throw std::invalid_argument("TrajectoryCsv: the plan was not timed");
  const std::vector<std::string> columns = TrajectoryColumns(timed);
  for (std::size_t c = 0; c < columns.size(); ++c) csv << (c ? "," : "") << columns[c];
  csv << '\n';
  const auto at = [&](const char* name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  const std::size_t plan_time = at("plan_time_s"), step_index = at("step_index");
  for (const double t : SampleTimes(timed.trajectory.duration(), rate_hz)) {
    if (!csv) return;
    const std::vector<double> row = TrajectoryRow(timed, t);
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) csv << ',';
      if (c == step_index) {
        csv << static_cast<int>(row[c]);
      } else {
        csv << FixedText(c == 0 || c == plan_time ? "%.6f" : "%.9f", row[c]);
      }
    }
    if (timed.joint_space) csv << ',' << ToString(timed.step_kinds[static_cast<std::size_t>(row[step_index])]);
    csv << '\n';
  }
}

std::string TrajectoryCsv(const PlanTrajectory& timed, double rate_hz) {
  std::ostringstream csv;
  WriteTrajectoryCsv(timed, rate_hz, csv);
  return csv.str();
}

TrajectorySamples ParseTrajectoryCsv(const std::string& text, const std::string& name) {
  // Line by line over the text itself: a stream over it would copy the whole file.
  std::size_t at = 0;
  std::string line;
  const auto next_line = [&]() {
    if (at >= text.size()) return false;
    const std::size_t end = std::min(text.find('\n', at), text.size());
    line.assign(text, at, end - at);
    at = end + 1;
    return true;
  };
  if (!next_line()) ThrowInvalidData(name + ": empty, expected a trajectory CSV header");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = SplitCells(line);
  const auto column = [&](const char* wanted) {
    const auto it = std::find(header.begin(), header.end(), wanted);
    if (it == header.end())
      ThrowInvalidData(name + ": line 1: no column '" + wanted + "' (tippick trajectory writes it)");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t t = column("time_s"), p = column("plan_time_s");
  const std::size_t f[4] = {column("finger1_x_m"), column("finger1_y_m"), column("finger2_x_m"),
                            column("finger2_y_m")};
  TrajectorySamples out;
  for (std::size_t number = 2; next_line(); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = name + ": line " + std::to_string(number);
    const std::vector<std::string> cells = SplitCells(line);
    if (cells.size() != header.size())
      ThrowInvalidData(where + ": " + std::to_string(cells.size()) + " values, the header has " +
                       std::to_string(header.size()));
    const double time = Number(cells[t], where), plan_time = Number(cells[p], where);
    if (out.time.empty() ? time != 0.0 : !(time > out.time.back()))
      ThrowInvalidData(where + ": time_s must start at 0 and increase");
    if (!out.plan_time.empty() && !(plan_time >= out.plan_time.back()))
      ThrowInvalidData(where + ": plan_time_s must not decrease");
    out.time.push_back(time);
    out.plan_time.push_back(plan_time);
    out.fingers.push_back({Vec2(Number(cells[f[0]], where), Number(cells[f[1]], where)),
                           Vec2(Number(cells[f[2]], where), Number(cells[f[3]], where))});
  }
  if (out.time.empty()) ThrowInvalidData(name + ": no samples after the header");
  return out;
}

TrajectorySamples ReadTrajectoryCsv(const std::string& path) {
  return ParseTrajectoryCsv(ReadInputFile(path, kMaxTrajectoryBytes, "a trajectory file"), path);
}

}  // namespace tippick
