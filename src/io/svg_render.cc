#include "tippick/io/svg_render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io/xml_text.h"
#include "tippick/errors.h"
#include "tippick/io/output_file.h"

namespace tippick {
namespace {

using io::XmlEscape;

// Page layout, px. Fixed so every rendering of one plan is laid out the same way.
constexpr double kPad = 18.0;                 // drawing to panel border
constexpr double kGroundBandPx = 14.0;        // ground visible below the lowest drawn point
constexpr double kCaptionLinePx = 16.0;       // caption lines under the drawing
constexpr double kGapPx = 12.0;               // between panels
constexpr double kMarginPx = 16.0;            // page border
constexpr double kTitlePx = 52.0;             // title and subtitle above the panels
constexpr double kLegendPx = 30.0;            // legend below the panels
constexpr double kMinCaptionWidthPx = 250.0;  // so the longest step caption fits
constexpr double kFontPx = 12.0;
constexpr const char* kFont = "DejaVu Sans, Helvetica, Arial, sans-serif";

// Colours: gravity red and contact blue as in the paper's Fig. 3.
constexpr const char* kObjectFill = "#e6e6e6";
constexpr const char* kObjectStroke = "#333333";
constexpr const char* kGravity = "#c62828";
constexpr const char* kFingerCone = "#1565c0";
constexpr const char* kGroundCone = "#e69100";
constexpr const char* kFinger = "#222222";

// Fixed decimals so output does not depend on the value's magnitude, trailing zeros
// trimmed for size; "-0" folded so a sign never flips between runs.
std::string Num(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

// Breaks text at spaces into lines of at most `width` characters (longer words stay whole).
std::vector<std::string> Wrap(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// Rough rendered width of a line of text, px: DejaVu Sans averages about 0.6 em per
// character; UTF-8 continuation bytes are not characters.
double TextWidth(const std::string& text, double size) {
  std::size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0) != 0x80;
  return 0.6 * size * static_cast<double>(chars);
}

// Lengths of the drawn cones and gravity arrow, m: a fixed fraction of the object's
// size so they read the same on a bottle and on a DVD.
struct Glyphs {
  double cone = 0.0;
  double gravity = 0.0;
};

Glyphs GlyphsFor(const Plan& plan) {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec2& p : plan.polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  double size = plan.polygon.empty() ? 0.05 : (hi - lo).maxCoeff();
  if (!(size > 1e-6)) size = 0.05;
  return Glyphs{0.22 * size, 0.3 * size};
}

// Axis-aligned world box, grown point by point.
struct Box {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = Vec2::Constant(-std::numeric_limits<double>::infinity());
  void Add(const Vec2& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void Add(const Vec2& p, double r) {
    Add(p - Vec2(r, r));
    Add(p + Vec2(r, r));
  }
  bool Empty() const { return !(lo.x() <= hi.x() && lo.y() <= hi.y()); }
};

// The object's pose when a plan has no waypoints: body frame, lowest vertex on the ground.
Vec3 RestPose(const Plan& plan) {
  double min_y = 0.0;
  for (std::size_t i = 0; i < plan.polygon.size(); ++i) {
    min_y = i == 0 ? plan.polygon[i].y() : std::min(min_y, plan.polygon[i].y());
  }
  return Vec3(0.0, -min_y, 0.0);
}

// What one panel shows: a waypoint, or the object alone at a pose.
struct Scene {
  Vec3 pose = Vec3::Zero();
  const Waypoint* waypoint = nullptr;  // null: no fingers, contacts or caption
};

// Everything a scene draws, so the shared scale fits them all.
void AddScene(const Plan& plan, const Scene& scene, const Glyphs& glyphs, Box& box) {
  for (const Vec2& p : plan.polygon) box.Add(ToWorld(scene.pose, p));
  const Vec2 com = ToWorld(scene.pose, plan.com);
  box.Add(com);
  box.Add(com - Vec2(0.0, glyphs.gravity));
  if (scene.waypoint == nullptr) return;
  for (const Vec2& f : scene.waypoint->fingers) box.Add(f, plan.finger_radius);
  for (const PlanContact& c : scene.waypoint->contacts) {
    const double half = std::atan(std::max(c.mu, 0.0));
    box.Add(c.point);
    box.Add(c.point + glyphs.cone * Rotate(half, c.normal));
    box.Add(c.point + glyphs.cone * Rotate(-half, c.normal));
  }
}

// World (y up) to panel pixels (y down); one per rendering, shared by every panel.
struct View {
  double scale = 1.0;  // px per m
  Vec2 world_lo = Vec2::Zero();
  double world_hi_y = 0.0;
  double offset_x = 0.0;              // centres the drawing when captions make the panel wider
  double draw_w = 0.0, draw_h = 0.0;  // px, ground band included
  double panel_w = 0.0;

  Vec2 Px(const Vec2& p_W) const {
    return Vec2(kPad + offset_x + (p_W.x() - world_lo.x()) * scale,
                kPad + (world_hi_y - p_W.y()) * scale);
  }
};

View FitView(Box box, double panel_px, double min_width_px) {
  box.Add(Vec2(box.Empty() ? 0.0 : box.lo.x(), 0.0));  // the ground line is always in view
  if (box.Empty()) box.Add(Vec2(0.0, 0.0), 0.05);
  Vec2 size = box.hi - box.lo;
  // A small margin in world units keeps strokes and finger labels inside the panel.
  const double margin = std::max(0.04 * size.maxCoeff(), 0.002);
  box.Add(box.lo - Vec2(margin, 0.0));
  box.Add(box.hi + Vec2(margin, margin));
  size = box.hi - box.lo;
  View v;
  v.scale = panel_px / std::max({size.x(), size.y(), 0.01});  // a degenerate plan stays sane
  v.world_lo = box.lo;
  v.world_hi_y = box.hi.y();
  const double world_w = size.x() * v.scale;
  v.draw_w = std::max(world_w, min_width_px);
  v.offset_x = 0.5 * (v.draw_w - world_w);
  v.draw_h = size.y() * v.scale + kGroundBandPx;
  v.panel_w = v.draw_w + 2.0 * kPad;
  return v;
}

std::string Pt(const Vec2& p) { return Num(p.x()) + "," + Num(p.y()); }

std::string StepCaption(const Plan& plan, int step) {
  std::string s = "step " + std::to_string(step);
  if (step < 0 || step >= static_cast<int>(plan.steps.size())) return s;
  const PlanStep& k = plan.steps[step];
  s += std::string(": ") + ToString(k.kind);
  if (k.kind == StepKind::kTip) {
    s += std::string(" (Type ") + ToString(k.type) + ", pivot " + std::to_string(k.pivot) + ", " + ToString(k.direction) + ")";
  } else if (k.kind == StepKind::kRegrasp) {
    s += std::string(" about ") + ToString(k.about) + " (edge " + std::to_string(k.from_edge) + " to " +
         std::to_string(k.to_edge) + ")";
  }
  return s;
}

void Text(std::ostringstream& out, const Vec2& at, const std::string& text, double size,
          const char* extra = "") {
  out << "<text x=\"" << Num(at.x()) << "\" y=\"" << Num(at.y()) << "\" font-size=\"" << Num(size)
      << "\"" << extra << ">" << XmlEscape(text) << "</text>\n";
}

// Arrow from a to b in px, head drawn as a polygon (markers render unevenly across viewers).
void Arrow(std::ostringstream& out, const Vec2& a, const Vec2& b, const char* colour,
           const char* cls) {
  const Vec2 d = b - a;
  const double len = d.norm();
  if (!(len > 1e-9)) return;
  const Vec2 u = d / len, n(-u.y(), u.x());
  const double head = std::min(8.0, 0.45 * len);
  const Vec2 base = b - head * u;
  out << "<g class=\"" << cls << "\"><line x1=\"" << Num(a.x()) << "\" y1=\"" << Num(a.y())
      << "\" x2=\"" << Num(base.x()) << "\" y2=\"" << Num(base.y()) << "\" stroke=\"" << colour
      << "\" stroke-width=\"2\"/>"
      << "<polygon points=\"" << Pt(b) << " " << Pt(base + 0.45 * head * n) << " "
      << Pt(base - 0.45 * head * n) << "\" fill=\"" << colour << "\"/></g>\n";
}

// A contact's friction cone: circular sector of half-angle atan(mu) about the inward normal.
void Cone(std::ostringstream& out, const View& view, const PlanContact& c, double length) {
  const bool ground = c.with == Body::kGround;
  const char* colour = ground ? kGroundCone : kFingerCone;
  const double half = std::atan(std::max(c.mu, 0.0));
  const Vec2 apex = view.Px(c.point);
  const Vec2 tip = view.Px(c.point + length * c.normal);
  out << "<g class=\"cone\" data-with=\"" << XmlEscape(ToString(c.with)) << "\">";
  if (half > 1e-6) {
    const Vec2 a = view.Px(c.point + length * Rotate(half, c.normal));
    const Vec2 b = view.Px(c.point + length * Rotate(-half, c.normal));
    const Vec2 va = a - apex, vb = b - apex;
    // SVG's sweep flag counts angles in page coordinates (y down).
    const int sweep = va.x() * vb.y() - va.y() * vb.x() > 0.0 ? 1 : 0;
    const double r = length * view.scale;
    out << "<path d=\"M" << Pt(apex) << " L" << Pt(a) << " A" << Num(r) << "," << Num(r) << " 0 0 "
        << sweep << " " << Pt(b) << " Z\" fill=\"" << colour << "\" fill-opacity=\"0.28\" stroke=\""
        << colour << "\" stroke-width=\"1\"/>";
  }
  out << "<line x1=\"" << Num(apex.x()) << "\" y1=\"" << Num(apex.y()) << "\" x2=\"" << Num(tip.x())
      << "\" y2=\"" << Num(tip.y()) << "\" stroke=\"" << colour
      << "\" stroke-width=\"1\" stroke-dasharray=\"3,2\"/></g>\n";
}

// Ground: a hatched band below y = 0 and the line itself, across the whole panel.
void Ground(std::ostringstream& out, const View& view) {
  const double y0 = view.Px(Vec2(0.0, 0.0)).y();
  const double bottom = kPad + view.draw_h;
  out << "<rect class=\"ground-band\" x=\"1\" y=\"" << Num(y0) << "\" width=\""
      << Num(view.panel_w - 2.0) << "\" height=\"" << Num(bottom - y0)
      << "\" fill=\"url(#hatch)\"/>\n"
      << "<line class=\"ground\" x1=\"1\" y1=\"" << Num(y0) << "\" x2=\"" << Num(view.panel_w - 1.0)
      << "\" y2=\"" << Num(y0) << "\" stroke=\"#555555\" stroke-width=\"1.5\"/>\n";
}

// The object, its contacts, fingers and gravity at one scene; panel-local pixels.
void DrawScene(std::ostringstream& out, const Plan& plan, const Scene& scene, const View& view,
               const Glyphs& glyphs, const RenderOptions& options) {
  out << "<polygon class=\"object\" points=\"";
  for (std::size_t i = 0; i < plan.polygon.size(); ++i) {
    out << (i ? " " : "") << Pt(view.Px(ToWorld(scene.pose, plan.polygon[i])));
  }
  out << "\" fill=\"" << kObjectFill << "\" stroke=\"" << kObjectStroke
      << "\" stroke-width=\"1.5\" stroke-linejoin=\"round\"/>\n";

  const Waypoint* w = scene.waypoint;
  if (w != nullptr && options.cones) {
    for (const PlanContact& c : w->contacts) Cone(out, view, c, glyphs.cone);
  }

  const Vec2 com = view.Px(ToWorld(scene.pose, plan.com));
  Arrow(out, com, view.Px(ToWorld(scene.pose, plan.com) - Vec2(0.0, glyphs.gravity)), kGravity,
        "gravity");
  out << "<circle class=\"com\" cx=\"" << Num(com.x()) << "\" cy=\"" << Num(com.y())
      << "\" r=\"3.5\" fill=\"" << kGravity << "\" stroke=\"white\" stroke-width=\"1\"/>\n";

  if (w == nullptr) return;
  const Vec2 f1 = view.Px(w->fingers[0]), f2 = view.Px(w->fingers[1]);
  // The rigid end-effector between the fingers: delta never changes.
  out << "<line class=\"effector\" x1=\"" << Num(f1.x()) << "\" y1=\"" << Num(f1.y()) << "\" x2=\""
      << Num(f2.x()) << "\" y2=\"" << Num(f2.y())
      << "\" stroke=\"#777777\" stroke-width=\"1\" stroke-dasharray=\"4,3\"/>\n";
  const double r = std::max(plan.finger_radius * view.scale, 2.5);
  // Labels sit outside the object: pushed away from the object's CoM.
  for (int i = 0; i < 2; ++i) {
    const Vec2 f = i == 0 ? f1 : f2;
    out << "<circle class=\"finger\" cx=\"" << Num(f.x()) << "\" cy=\"" << Num(f.y()) << "\" r=\""
        << Num(r) << "\" fill=\"" << kFinger
        << "\" fill-opacity=\"0.85\" stroke=\"white\" stroke-width=\"0.8\"/>\n";
    Vec2 away = f - com;
    away = away.norm() > 1e-9 ? Vec2(away / away.norm()) : Vec2(0.0, -1.0);
    const Vec2 at = f + (r + 8.0) * away + Vec2(0.0, 4.0);
    Text(out, at, std::to_string(i + 1), 12.0,
         " font-weight=\"bold\" text-anchor=\"middle\" fill=\"#333333\"");
  }
}

// Caption lines under a waypoint's drawing.
std::vector<std::string> WaypointCaption(const Plan& plan, int index) {
  const Waypoint& w = plan.waypoints[index];
  char t[96];
  std::snprintf(t, sizeof t, "t = %.2f s, waypoint %d of %zu", w.t, index + 1,
                plan.waypoints.size());
  return {StepCaption(plan, w.step), t};
}

void Caption(std::ostringstream& out, const View& view, const std::vector<std::string>& lines) {
  double y = kPad + view.draw_h + kCaptionLinePx;
  for (std::size_t i = 0; i < lines.size(); ++i, y += kCaptionLinePx) {
    Text(out, Vec2(kPad, y), lines[i], kFontPx,
         i == 0 ? " font-weight=\"bold\" fill=\"#222222\"" : " fill=\"#444444\"");
  }
}

double PanelHeight(const View& view, std::size_t caption_lines) {
  return kPad + view.draw_h + caption_lines * kCaptionLinePx + 0.6 * kPad;
}

void Defs(std::ostringstream& out) {
  out << "<defs><pattern id=\"hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" "
         "patternTransform=\"rotate(45)\"><rect width=\"6\" height=\"6\" fill=\"#e4e4e4\"/>"
         "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#9a9a9a\" stroke-width=\"1.2\"/>"
         "</pattern></defs>\n";
}

void Header(std::ostringstream& out, double width, double height) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << Num(width)
      << "\" height=\"" << Num(height) << "\" viewBox=\"0 0 " << Num(width) << " " << Num(height)
      << "\" font-family=\"" << kFont << "\">\n";
  Defs(out);
  out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
}

std::string TitleLine(const Plan& plan) {
  const std::string name = plan.object_name.empty() ? "object" : plan.object_name;
  return name + ": " + ToString(plan.task) + ", planner " + plan.planner + ", " + ToString(plan.status);
}

std::string SubtitleLine(const Plan& plan) {
  char sub[256];
  const double duration = plan.waypoints.empty() ? 0.0 : plan.waypoints.back().t;
  // \u03b4 is delta, \u03bc mu, as in the paper.
  std::snprintf(sub, sizeof sub,
                "\u03b4 = %.4g m, finger radius %.3g mm, \u03bc ground %.3g, \u03bc finger %.3g, "
                "mass %.4g kg; %zu steps, %zu waypoints, %.2f s",
                plan.delta, 1000.0 * plan.finger_radius, plan.mu_ground, plan.mu_finger, plan.mass,
                plan.steps.size(), plan.waypoints.size(), duration);
  return sub;
}

// Title and subtitle; returns the width they need, px.
double Title(std::ostringstream& out, const Plan& plan) {
  const std::string title = TitleLine(plan), sub = SubtitleLine(plan);
  Text(out, Vec2(kMarginPx, kMarginPx + 16.0), title, 17.0,
       " class=\"title\" font-weight=\"bold\" fill=\"#111111\"");
  Text(out, Vec2(kMarginPx, kMarginPx + 36.0), sub, kFontPx, " fill=\"#444444\"");
  return 2.0 * kMarginPx + std::max(TextWidth(title, 17.0), TextWidth(sub, kFontPx));
}

// One row of swatches naming what the colours mean; returns the width it needs, px.
double Legend(std::ostringstream& out, double y) {
  double x = kMarginPx;
  auto label = [&](const std::string& text) {
    Text(out, Vec2(x, y + 4.0), text, 11.0, " fill=\"#333333\"");
    x += TextWidth(text, 11.0) + 22.0;
  };
  out << "<g class=\"legend\">\n";
  out << "<rect x=\"" << Num(x) << "\" y=\"" << Num(y - 6)
      << "\" width=\"16\" height=\"12\" fill=\"" << kObjectFill << "\" stroke=\"" << kObjectStroke
      << "\"/>\n";
  x += 22.0;
  label("object");
  out << "<circle cx=\"" << Num(x + 6) << "\" cy=\"" << Num(y) << "\" r=\"3.5\" fill=\"" << kGravity
      << "\"/>\n";
  x += 16.0;
  label("CoM and gravity");
  out << "<circle cx=\"" << Num(x + 6) << "\" cy=\"" << Num(y) << "\" r=\"5\" fill=\"" << kFinger
      << "\"/>\n";
  x += 16.0;
  label("fingers 1, 2 (rigid, \u03b4 apart)");
  for (int k = 0; k < 2; ++k) {
    const char* colour = k == 0 ? kFingerCone : kGroundCone;
    out << "<path d=\"M" << Num(x + 8) << "," << Num(y + 6) << " L" << Num(x) << "," << Num(y - 7)
        << " L" << Num(x + 16) << "," << Num(y - 7) << " Z\" fill=\"" << colour
        << "\" fill-opacity=\"0.28\" stroke=\"" << colour << "\"/>\n";
    x += 22.0;
    label(k == 0 ? "finger friction cone" : "ground friction cone");
  }
  out << "</g>\n";
  return x + kMarginPx;
}

double LegendWidth() {
  std::ostringstream scratch;
  return Legend(scratch, 0.0);
}

double TitleWidth(const Plan& plan) {
  std::ostringstream scratch;
  return Title(scratch, plan);
}

// The single panel of a plan without a motion to show: the object and why.
std::string RenderUnsolved(const Plan& plan, const RenderOptions& options) {
  const Glyphs glyphs = GlyphsFor(plan);
  Scene scene;
  if (!plan.waypoints.empty()) {
    scene.waypoint = &plan.waypoints.front();
    scene.pose = scene.waypoint->object_pose;
  } else {
    scene.pose = RestPose(plan);
  }
  Box box;
  AddScene(plan, scene, glyphs, box);
  const View view = FitView(box, options.panel_px, 420.0);
  std::vector<std::string> caption{std::string("status: ") + ToString(plan.status)};
  std::string reason = plan.reason;
  if (reason.empty()) reason = plan.waypoints.empty() ? "the plan has no waypoints" : "";
  for (const std::string& line : Wrap(reason, static_cast<std::size_t>(view.draw_w / 6.6))) {
    caption.push_back(line);
  }
  if (!plan.waypoints.empty()) caption.push_back("(first waypoint shown)");

  const double panel_h = PanelHeight(view, caption.size());
  const double width = std::max(view.panel_w + 2.0 * kMarginPx, TitleWidth(plan));
  const double height = kTitlePx + kMarginPx + panel_h + kMarginPx;
  std::ostringstream out;
  Header(out, width, height);
  Title(out, plan);
  out << "<g class=\"frame\" transform=\"translate(" << Num(kMarginPx) << ","
      << Num(kMarginPx + kTitlePx) << ")\">\n"
      << "<rect class=\"panel\" x=\"0\" y=\"0\" width=\"" << Num(view.panel_w) << "\" height=\""
      << Num(panel_h) << "\" fill=\"none\" stroke=\"#bbbbbb\"/>\n";
  Ground(out, view);
  DrawScene(out, plan, scene, view, glyphs, options);
  Caption(out, view, caption);
  out << "</g>\n</svg>\n";
  return out.str();
}

bool ShowsMotion(const Plan& plan) { return plan.status == PlanStatus::kSolved && !plan.waypoints.empty(); }

// Fitting every waypoint, not just the drawn ones, keeps the scale independent of how
// many frames are asked for.
View FitWaypoints(const Plan& plan, const Glyphs& glyphs, const RenderOptions& options) {
  Box box;
  for (const Waypoint& w : plan.waypoints) AddScene(plan, Scene{w.object_pose, &w}, glyphs, box);
  return FitView(box, options.panel_px, kMinCaptionWidthPx);
}

}  // namespace

std::vector<int> SelectFrames(const Plan& plan, int count) {
  const int n = static_cast<int>(plan.waypoints.size());
  count = std::max(count, 2);
  std::vector<int> all;
  if (n <= count) {
    for (int i = 0; i < n; ++i) all.push_back(i);
    return all;
  }
  std::vector<int> starts;  // first waypoint of each step after the first
  for (int i = 1; i + 1 < n; ++i) {
    if (plan.waypoints[i].step != plan.waypoints[i - 1].step) starts.push_back(i);
  }
  std::vector<int> chosen{0};
  const int inner = count - 2;
  if (static_cast<int>(starts.size()) > inner) {
    const int m = static_cast<int>(starts.size());
    for (int k = 0; k < inner; ++k) chosen.push_back(starts[(2 * k + 1) * m / (2 * inner)]);
  } else {
    chosen.insert(chosen.end(), starts.begin(), starts.end());
  }
  chosen.push_back(n - 1);
  // Fill by halving the widest gap (in waypoints, which the verifier keeps to at most
  // 3 degrees or 3 mm each, so gaps measure motion); ties go to the earliest gap.
  while (static_cast<int>(chosen.size()) < count) {
    std::size_t widest = 0;
    for (std::size_t i = 1; i + 1 < chosen.size(); ++i) {
      if (chosen[i + 1] - chosen[i] > chosen[widest + 1] - chosen[widest]) widest = i;
    }
    if (chosen[widest + 1] - chosen[widest] < 2) break;
    chosen.insert(chosen.begin() + widest + 1, (chosen[widest] + chosen[widest + 1]) / 2);
  }
  return chosen;
}

std::string RenderStoryboardSvg(const Plan& plan, const RenderOptions& options) {
  if (!ShowsMotion(plan)) return RenderUnsolved(plan, options);
  const std::vector<int> frames = SelectFrames(plan, options.frames);
  const Glyphs glyphs = GlyphsFor(plan);
  const View view = FitWaypoints(plan, glyphs, options);

  const int count = static_cast<int>(frames.size());
  int columns = options.columns;
  if (columns <= 0) {
    const int rows = (count + 4) / 5;
    columns = (count + rows - 1) / rows;
  }
  columns = std::min(columns, count);
  const int rows = (count + columns - 1) / columns;
  const double panel_h = PanelHeight(view, 2);
  const double grid_w = columns * view.panel_w + (columns - 1) * kGapPx;
  const double width = std::max({grid_w + 2.0 * kMarginPx, TitleWidth(plan), LegendWidth()});
  const double height =
      kMarginPx + kTitlePx + rows * panel_h + (rows - 1) * kGapPx + kLegendPx + kMarginPx;

  std::ostringstream out;
  Header(out, width, height);
  Title(out, plan);
  for (int k = 0; k < count; ++k) {
    const double x = kMarginPx + (k % columns) * (view.panel_w + kGapPx);
    const double y = kMarginPx + kTitlePx + (k / columns) * (panel_h + kGapPx);
    const Waypoint& w = plan.waypoints[frames[k]];
    out << "<g class=\"frame\" data-waypoint=\"" << frames[k] << "\" transform=\"translate("
        << Num(x) << "," << Num(y) << ")\">\n"
        << "<rect class=\"panel\" x=\"0\" y=\"0\" width=\"" << Num(view.panel_w) << "\" height=\""
        << Num(panel_h) << "\" fill=\"none\" stroke=\"#bbbbbb\"/>\n";
    Ground(out, view);
    DrawScene(out, plan, Scene{w.object_pose, &w}, view, glyphs, options);
    Caption(out, view, WaypointCaption(plan, frames[k]));
    out << "</g>\n";
  }
  Legend(out, height - kMarginPx - 0.5 * kLegendPx + 4.0);
  out << "</svg>\n";
  return out.str();
}

std::string RenderAnimatedSvg(const Plan& plan, const RenderOptions& options) {
  if (!ShowsMotion(plan)) return RenderUnsolved(plan, options);
  std::vector<int> frames = SelectFrames(plan, std::max(options.max_animation_frames, 2));
  const Glyphs glyphs = GlyphsFor(plan);
  // One panel instead of a dozen: draw it larger.
  RenderOptions big = options;
  big.panel_px = 1.6 * options.panel_px;
  const View view = FitWaypoints(plan, glyphs, big);

  // Frame start times from the plan's clock, made non-decreasing; a frame that would
  // show for no time is dropped (the last one always stays).
  const double t0 = plan.waypoints[frames.front()].t;
  std::vector<double> start;
  std::vector<int> kept;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double s = kept.empty() ? 0.0 : std::max(plan.waypoints[frames[i]].t - t0, start.back());
    if (!kept.empty() && s <= start.back()) {
      if (i + 1 < frames.size()) continue;
      if (kept.size() > 1) {  // the last waypoint replaces a frame at the same instant
        kept.pop_back();
        start.pop_back();
      }
    }
    kept.push_back(frames[i]);
    start.push_back(s);
  }
  if (kept.size() > 1 && !(start.back() > 0.0)) {
    for (std::size_t i = 0; i < start.size(); ++i) start[i] = 0.1 * i;  // a plan without a clock
  }
  const double hold = std::max(options.hold_s, 0.05);
  const double duration = start.back() + hold;
  std::vector<std::string> key;
  for (double s : start) key.push_back(Num(s / duration, 6));

  const double panel_h = PanelHeight(view, 2);
  const double width = std::max({view.panel_w + 2.0 * kMarginPx, TitleWidth(plan), LegendWidth()});
  const double height = kMarginPx + kTitlePx + panel_h + kLegendPx + kMarginPx;
  std::ostringstream out;
  Header(out, width, height);
  Title(out, plan);
  out << "<g transform=\"translate(" << Num(kMarginPx) << "," << Num(kMarginPx + kTitlePx)
      << ")\">\n"
      << "<rect class=\"panel\" x=\"0\" y=\"0\" width=\"" << Num(view.panel_w) << "\" height=\""
      << Num(panel_h) << "\" fill=\"none\" stroke=\"#bbbbbb\"/>\n";
  Ground(out, view);
  const std::string timing =
      "\" dur=\"" + Num(duration, 3) + "s\" repeatCount=\"indefinite\" calcMode=\"discrete\"/>\n";
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Waypoint& w = plan.waypoints[kept[i]];
    // Static visibility shows the first frame wherever SMIL is not supported.
    out << "<g class=\"frame\" data-waypoint=\"" << kept[i] << "\" visibility=\""
        << (i == 0 ? "visible" : "hidden") << "\">\n";
    if (kept.size() > 1) {
      out << "<animate attributeName=\"visibility\" ";
      if (i == 0) {
        out << "values=\"visible;hidden\" keyTimes=\"0;" << key[1];
      } else if (i + 1 == kept.size()) {
        out << "values=\"hidden;visible\" keyTimes=\"0;" << key[i];
      } else {
        out << "values=\"hidden;visible;hidden\" keyTimes=\"0;" << key[i] << ";" << key[i + 1];
      }
      out << timing;
    }
    DrawScene(out, plan, Scene{w.object_pose, &w}, view, glyphs, options);
    Caption(out, view, WaypointCaption(plan, kept[i]));
    out << "</g>\n";
  }
  out << "</g>\n";
  Legend(out, height - kMarginPx - 0.5 * kLegendPx + 4.0);
  out << "</svg>\n";
  return out.str();
}

void WriteSvgFile(const std::string& svg, const std::string& path) { WriteFileAtomically(path, svg); }

}  // namespace tippick
