#include "tippick/io/execution_plot.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io/xml_check.h"

namespace tippick {
namespace {

// A made-up run: 3 s at 100 Hz through approach, tip, lift and hold, angles and torques
// smooth, with values exact at the CSV's decimals.
ExecutionRecord MadeUpRecord() {
  ExecutionRecord r;
  r.torque_limit = 0.5;
  r.outcome = ExecutionOutcome::kAborted;
  r.reason = "M1 is 0.200 rad off its trajectory at t = 2.99 s (limit 0.150 rad)";
  const char* states[] = {"approach", "tip", "lift", "hold"};
  for (int k = 0; k < 300; ++k) {
    ExecutionSample s;
    s.t = k / 100.0;
    s.state = states[std::min(3, k / 80)];
    s.step = k < 240 ? k / 80 : -1;
    s.q_set = Vec2(0.001 * k, -0.5 + 0.002 * k);
    s.q_measured = s.q_set - Vec2(0.000125, -0.000375);
    s.omega_measured = Vec2(0.1, 0.2);
    s.tau_measured = Vec2(0.25 * std::sin(0.02 * k), -0.125);
    s.tau_predicted = Vec2(0.01 * (k % 7), 0.03125);
    s.clamped = k % 50 == 0;
    r.samples.push_back(s);
  }
  return r;
}

std::vector<testing::Element> Named(const std::vector<testing::Element>& doc,
                                    const std::string& name) {
  std::vector<testing::Element> found;
  for (const testing::Element& e : doc)
    if (e.name == name) found.push_back(e);
  return found;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// No number in the document is "nan" or "inf" (nor -nan, infinity).
void CheckAllFinite(const std::string& svg) {
  const std::string low = Lower(svg);
  CHECK(low.find("nan") == std::string::npos);
  CHECK(low.find("inf") == std::string::npos);
}

TEST_CASE("execution plot: well-formed, deterministic SVG with the angle and torque panels",
          "[execution]") {
  const ExecutionRecord r = MadeUpRecord();
  const std::string svg = ExecutionPlotSvg(r, "cylinder pick");
  CHECK(svg == ExecutionPlotSvg(MadeUpRecord(), "cylinder pick"));
  const std::vector<testing::Element> doc = testing::ParseXml(svg);
  REQUIRE(!doc.empty());
  CHECK(doc.front().name == "svg");
  CHECK(doc.front().attrs.at("xmlns") == "http://www.w3.org/2000/svg");
  CheckAllFinite(svg);

  // Set point and measurement of each motor's angle, prediction and measurement of its
  // torque: eight lines, each through every sample, left to right.
  const std::vector<testing::Element> lines = Named(doc, "polyline");
  REQUIRE(lines.size() == 8);
  for (const testing::Element& line : lines) {
    std::istringstream in(line.attrs.at("points"));
    std::vector<double> xs;
    double x = 0, y = 0;
    char comma = 0;
    while (in >> x >> comma >> y) xs.push_back(x);
    CHECK(xs.size() == r.samples.size());
    CHECK(std::is_sorted(xs.begin(), xs.end()));
  }
  // One band per run of a state, in each panel; the title and the outcome are written.
  std::vector<std::string> texts;
  for (const testing::Element& t : Named(doc, "text")) texts.push_back(t.text);
  for (const char* state : {"approach", "tip", "lift", "hold"})
    CHECK(std::count(texts.begin(), texts.end(), state) == 2);
  CHECK(std::count(texts.begin(), texts.end(), "cylinder pick") == 1);
  CHECK(std::count(texts.begin(), texts.end(), "aborted: " + r.reason) == 1);
}

TEST_CASE("execution plot: the title and the reason are escaped", "[execution]") {
  ExecutionRecord r = MadeUpRecord();
  r.reason = "a \"quoted\" <reason> & more";
  const std::string svg = ExecutionPlotSvg(r, "plan <a&b> 'x'");
  REQUIRE_NOTHROW(testing::ParseXml(svg));
  CHECK(svg.find("plan &lt;a&amp;b&gt; &apos;x&apos;") != std::string::npos);
  CHECK(svg.find("a &quot;quoted&quot; &lt;reason&gt; &amp; more") != std::string::npos);
  CHECK(svg.find("<a&b>") == std::string::npos);
  CHECK(svg.find("<reason>") == std::string::npos);
}

TEST_CASE(
    "execution plot: an empty record and records with NaN or infinite values plot finite numbers",
    "[execution]") {
  const ExecutionRecord empty;
  const std::string blank = ExecutionPlotSvg(empty, "empty");
  REQUIRE_NOTHROW(testing::ParseXml(blank));
  CheckAllFinite(blank);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ExecutionRecord holes = MadeUpRecord();
  holes.samples[10].q_measured = Vec2(nan, nan);
  holes.samples[20].tau_measured = Vec2(nan, -inf);
  holes.samples[30].tau_predicted = Vec2(inf, nan);
  holes.samples[40].q_set = Vec2(inf, -inf);
  const std::string svg = ExecutionPlotSvg(holes, "holes");
  REQUIRE_NOTHROW(testing::ParseXml(svg));
  CheckAllFinite(svg);

  // Everything unusable: every value, the times and the torque limit.
  ExecutionRecord worst = MadeUpRecord();
  worst.torque_limit = nan;
  for (ExecutionSample& s : worst.samples) {
    s.q_set = s.q_measured = s.tau_measured = s.tau_predicted = Vec2(nan, inf);
  }
  worst.samples.back().t = nan;
  const std::string all_nan = ExecutionPlotSvg(worst, "worst");
  REQUIRE_NOTHROW(testing::ParseXml(all_nan));
  CheckAllFinite(all_nan);
  worst.samples.back().t = inf;
  const std::string inf_time = ExecutionPlotSvg(worst, "worst");
  REQUIRE_NOTHROW(testing::ParseXml(inf_time));
  CheckAllFinite(inf_time);

  // Angles so large that a tick step of the axis's range does not move a value on (the
  // spacing of doubles at 1e15 is 0.125 rad, the axis 0.25 rad wide), and larger.
  for (const double big : {1e15, 1e20, 1e300}) {
    INFO(big);
    ExecutionRecord huge = MadeUpRecord();
    for (ExecutionSample& s : huge.samples) s.q_set = s.q_measured = Vec2(big, big);
    const std::string far = ExecutionPlotSvg(huge, "huge");
    REQUIRE_NOTHROW(testing::ParseXml(far));
    CheckAllFinite(far);
  }
}

// Splits one CSV line at its commas.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

TEST_CASE("execution log: a header and one row per sample that parse back to the record",
          "[execution]") {
  const ExecutionRecord r = MadeUpRecord();
  const std::string csv = ExecutionLogCsv(r);
  std::istringstream in(csv);
  std::string line;
  REQUIRE(std::getline(in, line));
  const std::vector<std::string> header = Cells(line);
  CHECK(header == std::vector<std::string>{"time_s", "state", "step", "theta1_set_rad",
                                           "theta2_set_rad", "theta1_rad", "theta2_rad",
                                           "theta1_rad_s", "theta2_rad_s", "tau1_nm", "tau2_nm",
                                           "tau1_predicted_nm", "tau2_predicted_nm", "clamped"});
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    REQUIRE(rows < r.samples.size());
    const ExecutionSample& s = r.samples[rows++];
    const std::vector<std::string> c = Cells(line);
    REQUIRE(c.size() == header.size());
    CHECK(std::stod(c[0]) == Approx(s.t).margin(5e-7));
    CHECK(c[1] == s.state);
    CHECK(std::stoi(c[2]) == s.step);
    const double angles[] = {s.q_set.x(),      s.q_set.y(),          s.q_measured.x(),
                             s.q_measured.y(), s.omega_measured.x(), s.omega_measured.y()};
    for (int i = 0; i < 6; ++i) CHECK(std::stod(c[3 + i]) == Approx(angles[i]).margin(5e-7));
    const double torques[] = {s.tau_measured.x(), s.tau_measured.y(), s.tau_predicted.x(),
                              s.tau_predicted.y()};
    for (int i = 0; i < 4; ++i) CHECK(std::stod(c[9 + i]) == Approx(torques[i]).margin(5e-6));
    CHECK(c[13] == (s.clamped ? "1" : "0"));
  }
  CHECK(rows == r.samples.size());
  CHECK(ExecutionLogCsv(ExecutionRecord{}) == csv.substr(0, csv.find('\n') + 1));
}

}  // namespace
}  // namespace tippick
