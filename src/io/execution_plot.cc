#include "tippick/io/execution_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

#include "io/xml_text.h"

namespace tippick {
namespace {

// Page layout, px.
constexpr double kWidth = 900.0;
constexpr double kLeft = 70.0;     // room for the y tick labels
constexpr double kRight = 150.0;   // room for the legend
constexpr double kTop = 50.0;      // title
constexpr double kPanel = 260.0;   // height of each of the two panels
constexpr double kGap = 50.0;      // between the panels (the upper one's time axis)
constexpr double kBottom = 45.0;   // the lower time axis
constexpr int kMaxPoints = 4000;   // per polyline: longer records are thinned evenly
constexpr int kMaxTicks = 30;      // per axis: TickStep gives about 10
constexpr const char* kFont = "DejaVu Sans, Helvetica, Arial, sans-serif";

// The states' shading; a state not listed is grey.
const std::map<std::string, const char*>& StateColours() {
  static const std::map<std::string, const char*> colours = {
      {"approach", "#eeeeee"}, {"tip", "#dcecf9"},  {"regrasp", "#fbe7d0"}, {"lift", "#dff2dc"},
      {"touchdown", "#efe0f5"}, {"release", "#f5f0d8"}, {"hold", "#e4f4f4"}, {"stop", "#f9d6d6"}};
  return colours;
}

std::string Num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f", std::isfinite(v) ? v : 0.0);
  std::string s(buf);
  if (s == "-0.00") s = "0.00";
  return s;
}

// A linear map of [lo, hi] onto pixels [p0, p1].
struct Axis {
  double lo, hi, p0, p1;
  double operator()(double v) const { return p0 + (std::clamp(v, lo, hi) - lo) / (hi - lo) * (p1 - p0); }
};

// A step of 1, 2 or 5 times a power of ten giving about `count` ticks over the range.
double TickStep(double range, int count) {
  const double raw = range / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10.0 * power;
}

// The whole multiples of `step` in [lo, hi], at most kMaxTicks of them; none when the
// range or the step is not finite or the step is too small to move a value on.
std::vector<double> Ticks(double lo, double hi, double step) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(step) || !(step > 0.0)) return ticks;
  const double first = std::ceil(lo / step);
  for (int i = 0; i < kMaxTicks; ++i) {
    const double v = (first + i) * step;
    if (v > hi + 1e-12 || (!ticks.empty() && v <= ticks.back())) break;
    ticks.push_back(v);
  }
  return ticks;
}

// [lo, hi] of the values `get` gives, widened by 8 % and to at least `min_half` about its middle.
std::pair<double, double> Range(const ExecutionRecord& r, const std::function<std::vector<double>(const ExecutionSample&)>& get,
                                double min_half) {
  double lo = INFINITY, hi = -INFINITY;
  for (const ExecutionSample& s : r.samples)
    for (double v : get(s))
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo <= hi)) lo = -min_half, hi = min_half;
  const double mid = 0.5 * (lo + hi);
  const double half = std::max(min_half, 0.54 * (hi - lo));
  return {mid - half, mid + half};
}

void Polyline(std::ostringstream& svg, const ExecutionRecord& r, const Axis& x, const Axis& y,
              const std::function<double(const ExecutionSample&)>& value, const char* colour, bool dashed) {
  const std::size_t n = r.samples.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxPoints - 1) / kMaxPoints);
  svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.6\""
      << (dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
  for (std::size_t i = 0; i < n; i += stride) svg << Num(x(r.samples[i].t)) << ',' << Num(y(value(r.samples[i]))) << ' ';
  if (n > 0 && (n - 1) % stride != 0) svg << Num(x(r.samples.back().t)) << ',' << Num(y(value(r.samples.back())));
  svg << "\"/>\n";
}

void StateBands(std::ostringstream& svg, const ExecutionRecord& r, const Axis& x, double top, double height) {
  const auto& colours = StateColours();
  std::size_t i = 0;
  while (i < r.samples.size()) {
    std::size_t j = i;
    while (j + 1 < r.samples.size() && r.samples[j + 1].state == r.samples[i].state) ++j;
    const double t1 = j + 1 < r.samples.size() ? r.samples[j + 1].t : r.samples[j].t;
    const double x0 = x(r.samples[i].t), x1 = std::max(x(t1), x0 + 1.0);
    const auto c = colours.find(r.samples[i].state);
    svg << "<rect x=\"" << Num(x0) << "\" y=\"" << Num(top) << "\" width=\"" << Num(x1 - x0) << "\" height=\""
        << Num(height) << "\" fill=\"" << (c == colours.end() ? "#e8e8e8" : c->second) << "\"/>\n";
    if (x1 - x0 > 40.0)
      svg << "<text x=\"" << Num(0.5 * (x0 + x1)) << "\" y=\"" << Num(top + 14) << "\" text-anchor=\"middle\" fill=\"#555\">"
          << io::XmlEscape(r.samples[i].state) << "</text>\n";
    i = j + 1;
  }
}

void Frame(std::ostringstream& svg, const Axis& x, const Axis& y, const std::string& label) {
  svg << "<rect x=\"" << Num(x.p0) << "\" y=\"" << Num(y.p1) << "\" width=\"" << Num(x.p1 - x.p0) << "\" height=\""
      << Num(y.p0 - y.p1) << "\" fill=\"none\" stroke=\"#333\"/>\n";
  const double ystep = TickStep(y.hi - y.lo, 6);
  for (const double v : Ticks(y.lo, y.hi, ystep)) {
    svg << "<line x1=\"" << Num(x.p0 - 4) << "\" y1=\"" << Num(y(v)) << "\" x2=\"" << Num(x.p0) << "\" y2=\"" << Num(y(v))
        << "\" stroke=\"#333\"/><text x=\"" << Num(x.p0 - 7) << "\" y=\"" << Num(y(v) + 4)
        << "\" text-anchor=\"end\">" << Num(std::abs(v) < 1e-9 ? 0.0 : v) << "</text>\n";
  }
  for (const double v : Ticks(0.0, x.hi, TickStep(x.hi - x.lo, 10)))
    svg << "<line x1=\"" << Num(x(v)) << "\" y1=\"" << Num(y.p0) << "\" x2=\"" << Num(x(v)) << "\" y2=\"" << Num(y.p0 + 4)
        << "\" stroke=\"#333\"/><text x=\"" << Num(x(v)) << "\" y=\"" << Num(y.p0 + 17) << "\" text-anchor=\"middle\">"
        << Num(v) << "</text>\n";
  svg << "<text x=\"" << Num(x.p0 - 52) << "\" y=\"" << Num(0.5 * (y.p0 + y.p1)) << "\" text-anchor=\"middle\" transform=\"rotate(-90 "
      << Num(x.p0 - 52) << ' ' << Num(0.5 * (y.p0 + y.p1)) << ")\">" << label << "</text>\n";
}

void Legend(std::ostringstream& svg, double x, double y, const std::vector<std::pair<std::string, std::string>>& items) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    // The line styles of the plot: set points and predictions dashed, the limit dotted.
    const bool limit = items[i].first.find("limit") != std::string::npos;
    const bool dashed = items[i].first.find("set") != std::string::npos || items[i].first.find("pred") != std::string::npos;
    const char* dash = limit ? " stroke-dasharray=\"2 3\"" : dashed ? " stroke-dasharray=\"6 4\"" : "";
    const double yy = y + 18.0 * static_cast<double>(i);
    svg << "<line x1=\"" << Num(x) << "\" y1=\"" << Num(yy) << "\" x2=\"" << Num(x + 24) << "\" y2=\"" << Num(yy)
        << "\" stroke=\"" << items[i].second << "\" stroke-width=\"1.6\"" << dash
        << "/><text x=\"" << Num(x + 30) << "\" y=\"" << Num(yy + 4) << "\">" << items[i].first << "</text>\n";
  }
}

}  // namespace

std::string ExecutionPlotSvg(const ExecutionRecord& r, const std::string& title) {
  const double height = kTop + 2 * kPanel + kGap + kBottom;
  // The time axis ends at the latest finite time (samples at a non-finite one are drawn at an end).
  double t_end = r.samples.empty() ? 1.0 : 1e-3;
  for (const ExecutionSample& s : r.samples)
    if (std::isfinite(s.t)) t_end = std::max(t_end, s.t);
  const Axis x{0.0, t_end, kLeft, kWidth - kRight};
  const auto [alo, ahi] = Range(r, [](const ExecutionSample& s) {
    return std::vector<double>{s.q_set.x(), s.q_set.y(), s.q_measured.x(), s.q_measured.y()};
  }, 0.1);
  const double limit = std::isfinite(r.torque_limit) ? r.torque_limit : 0.5;
  const auto [tlo, thi] = Range(r, [limit](const ExecutionSample& s) {
    return std::vector<double>{s.tau_measured.x(), s.tau_measured.y(), s.tau_predicted.x(), s.tau_predicted.y(), limit, -limit};
  }, 0.05);
  const Axis angle{alo, ahi, kTop + kPanel, kTop};
  const double top2 = kTop + kPanel + kGap;
  const Axis torque{tlo, thi, top2 + kPanel, top2};

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Num(kWidth) << "\" height=\"" << Num(height)
      << "\" viewBox=\"0 0 " << Num(kWidth) << ' ' << Num(height) << "\" font-family=\"" << kFont << "\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << Num(kLeft) << "\" y=\"24\" font-size=\"15\">" << io::XmlEscape(title) << "</text>\n"
      << "<text x=\"" << Num(kLeft) << "\" y=\"40\" fill=\"#555\">" << ToString(r.outcome)
      << (r.reason.empty() ? "" : ": ") << io::XmlEscape(r.reason) << "</text>\n";
  StateBands(svg, r, x, kTop, kPanel);
  StateBands(svg, r, x, top2, kPanel);
  Polyline(svg, r, x, angle, [](const ExecutionSample& s) { return s.q_set.x(); }, "#1565c0", true);
  Polyline(svg, r, x, angle, [](const ExecutionSample& s) { return s.q_measured.x(); }, "#1565c0", false);
  Polyline(svg, r, x, angle, [](const ExecutionSample& s) { return s.q_set.y(); }, "#c62828", true);
  Polyline(svg, r, x, angle, [](const ExecutionSample& s) { return s.q_measured.y(); }, "#c62828", false);
  Frame(svg, x, angle, "motor angle (rad)");
  for (double v : {limit, -limit})
    if (v >= tlo && v <= thi)
      svg << "<line x1=\"" << Num(x.p0) << "\" y1=\"" << Num(torque(v)) << "\" x2=\"" << Num(x.p1) << "\" y2=\"" << Num(torque(v))
          << "\" stroke=\"#000\" stroke-dasharray=\"2 3\"/>\n";
  Polyline(svg, r, x, torque, [](const ExecutionSample& s) { return s.tau_predicted.x(); }, "#1565c0", true);
  Polyline(svg, r, x, torque, [](const ExecutionSample& s) { return s.tau_measured.x(); }, "#1565c0", false);
  Polyline(svg, r, x, torque, [](const ExecutionSample& s) { return s.tau_predicted.y(); }, "#c62828", true);
  Polyline(svg, r, x, torque, [](const ExecutionSample& s) { return s.tau_measured.y(); }, "#c62828", false);
  Frame(svg, x, torque, "motor torque (N m)");
  svg << "<text x=\"" << Num(0.5 * (x.p0 + x.p1)) << "\" y=\"" << Num(height - 8) << "\" text-anchor=\"middle\">time (s)</text>\n";
  Legend(svg, kWidth - kRight + 14, kTop + 20,
         {{"M1 set point", "#1565c0"}, {"M1 measured", "#1565c0"}, {"M2 set point", "#c62828"}, {"M2 measured", "#c62828"}});
  Legend(svg, kWidth - kRight + 14, top2 + 20,
         {{"M1 predicted", "#1565c0"}, {"M1 measured", "#1565c0"}, {"M2 predicted", "#c62828"}, {"M2 measured", "#c62828"},
          {"torque limit", "#000"}});
  svg << "</svg>\n";
  return svg.str();
}

std::string ExecutionLogCsv(const ExecutionRecord& r) {
  std::ostringstream csv;
  csv << "time_s,state,step,theta1_set_rad,theta2_set_rad,theta1_rad,theta2_rad,theta1_rad_s,theta2_rad_s,"
         "tau1_nm,tau2_nm,tau1_predicted_nm,tau2_predicted_nm,clamped\n";
  char buf[512];
  for (const ExecutionSample& s : r.samples) {
    std::snprintf(buf, sizeof buf, "%.6f,%s,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.5f,%d\n", s.t,
                  s.state.c_str(), s.step, s.q_set.x(), s.q_set.y(), s.q_measured.x(), s.q_measured.y(),
                  s.omega_measured.x(), s.omega_measured.y(), s.tau_measured.x(), s.tau_measured.y(),
                  s.tau_predicted.x(), s.tau_predicted.y(), s.clamped ? 1 : 0);
    csv << buf;
  }
  return csv.str();
}

}  // namespace tippick
