// Reading a trajectory CSV back (TrajectoryCsv writes it): the samples a replay drives
// the fingers along.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/input_file.h"
#include "tippick/errors.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick {
namespace {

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

}  // namespace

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
