#include "tippick/io/svg_render.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "io/xml_check.h"
#include "tippick/errors.h"

namespace tippick {
namespace {

using testing::Element;
using testing::ParseXml;

// A 10 cm x 5 cm box held at mid-height-ish on its two short sides, resting, then tipped
// CCW about its lower left corner (vertex 0, at the world origin) up to 10 degrees.
Plan TippedBoxPlan(int tip_waypoints = 10) {
  Plan plan;
  plan.object_name = "box";
  plan.polygon = {Vec2(0, 0), Vec2(0.1, 0), Vec2(0.1, 0.05), Vec2(0, 0.05)};
  plan.com = Vec2(0.05, 0.025);
  plan.mass = 0.2;
  plan.delta = 0.1;
  plan.finger_radius = 0.004;
  plan.mu_ground = 0.6;
  plan.mu_finger = 0.5;
  PlanStep approach;
  approach.kind = StepKind::kApproach;
  PlanStep tip;
  tip.kind = StepKind::kTip;
  tip.type = TipType::kI;
  tip.pivot = 0;
  tip.direction = TurnDirection::kCcw;
  plan.steps = {approach, tip};
  for (int i = 0; i <= tip_waypoints; ++i) {
    const double theta = (10.0 * kPi / 180.0) * i / tip_waypoints;
    Waypoint w;
    w.t = 0.1 * i;
    w.step = i == 0 ? 0 : 1;
    w.object_pose = Vec3(0, 0, theta);
    w.fingers = {ToWorld(w.object_pose, Vec2(0, 0.03)), ToWorld(w.object_pose, Vec2(0.1, 0.03))};
    const Vec2 inward_left(std::cos(theta), std::sin(theta));
    w.contacts.push_back({Body::kGround, Vec2(0, 0), Vec2(0, 1), plan.mu_ground});
    if (i == 0) w.contacts.push_back({Body::kGround, Vec2(0.1, 0), Vec2(0, 1), plan.mu_ground});
    w.contacts.push_back({Body::kFinger1, w.fingers[0], inward_left, plan.mu_finger});
    w.contacts.push_back({Body::kFinger2, w.fingers[1], -inward_left, plan.mu_finger});
    plan.waypoints.push_back(w);
  }
  return plan;
}

bool Inside(const std::vector<Element>& doc, int element, int ancestor) {
  for (int p = doc[element].parent; p >= 0; p = doc[p].parent) {
    if (p == ancestor) return true;
  }
  return false;
}

std::string Class(const Element& e) {
  const auto it = e.attrs.find("class");
  return it == e.attrs.end() ? "" : it->second;
}

std::vector<int> WithClass(const std::vector<Element>& doc, const std::string& cls,
                           int ancestor = -1) {
  std::vector<int> found;
  for (int i = 0; i < static_cast<int>(doc.size()); ++i) {
    if (Class(doc[i]) == cls && (ancestor < 0 || Inside(doc, i, ancestor))) found.push_back(i);
  }
  return found;
}

double Attr(const Element& e, const std::string& key) { return std::stod(e.attrs.at(key)); }

std::vector<Vec2> Points(const Element& e) {
  std::vector<Vec2> points;
  std::istringstream in(e.attrs.at("points"));
  double x = 0, y = 0;
  char comma = 0;
  while (in >> x >> comma >> y) points.emplace_back(x, y);
  return points;
}

// The children of `parent` named `name`, in document order.
std::vector<int> Children(const std::vector<Element>& doc, int parent, const std::string& name) {
  std::vector<int> found;
  for (int i = 0; i < static_cast<int>(doc.size()); ++i) {
    if (doc[i].parent == parent && doc[i].name == name) found.push_back(i);
  }
  return found;
}

TEST_CASE("Storyboard is well-formed XML with one object polygon per frame", "[render]") {
  const Plan plan = TippedBoxPlan();
  const std::vector<Element> doc = ParseXml(RenderStoryboardSvg(plan));
  REQUIRE(doc.front().name == "svg");
  const std::vector<int> frames = WithClass(doc, "frame");
  CHECK(frames.size() == 10);  // default 10 of the 11 waypoints
  for (int f : frames) {
    CHECK(WithClass(doc, "object", f).size() == 1);
    CHECK(WithClass(doc, "finger", f).size() == 2);
    CHECK(WithClass(doc, "com", f).size() == 1);
    CHECK(WithClass(doc, "ground", f).size() == 1);
    CHECK(WithClass(doc, "cone", f).size() >= 3);
  }
  CHECK(WithClass(doc, "object").size() == frames.size());

  RenderOptions few;
  few.frames = 4;
  CHECK(WithClass(ParseXml(RenderStoryboardSvg(plan, few)), "frame").size() == 4);
  RenderOptions many;
  many.frames = 50;
  CHECK(WithClass(ParseXml(RenderStoryboardSvg(plan, many)), "frame").size() == 11);
}

TEST_CASE("Rendering is deterministic", "[render]") {
  const Plan plan = TippedBoxPlan();
  const Plan copy = plan;
  CHECK(RenderStoryboardSvg(plan) == RenderStoryboardSvg(copy));
  CHECK(RenderAnimatedSvg(plan) == RenderAnimatedSvg(copy));
}

TEST_CASE("World coordinates map to the page with y up and one scale", "[render]") {
  const Plan plan = TippedBoxPlan();
  const std::vector<Element> doc = ParseXml(RenderStoryboardSvg(plan));
  const std::vector<int> frames = WithClass(doc, "frame");
  REQUIRE(frames.size() >= 2);
  const int first = frames.front(), last = frames.back();
  const Element& ground = doc[WithClass(doc, "ground", first).at(0)];
  const double ground_y = Attr(ground, "y1");
  CHECK(Attr(ground, "y2") == Approx(ground_y));

  // Resting box: body vertices 0 and 1 lie on the ground, 2 and 3 above it.
  const std::vector<Vec2> box = Points(doc[WithClass(doc, "object", first).at(0)]);
  REQUIRE(box.size() == 4);
  CHECK(box[0].y() == Approx(ground_y).margin(0.01));
  CHECK(box[1].y() == Approx(ground_y).margin(0.01));
  CHECK(box[3].y() < ground_y);  // up in the world is up on the page
  CHECK(box[1].x() > box[0].x());
  const double scale = (box[1].x() - box[0].x()) / 0.1;  // px per m
  CHECK((box[1].y() - box[2].y()) == Approx(0.05 * scale).margin(0.02));

  // Finger 1 sits on the left edge, 3 cm up.
  const Element& f1 = doc[WithClass(doc, "finger", first).at(0)];
  CHECK(Attr(f1, "cx") == Approx(box[0].x()).margin(0.01));
  CHECK(Attr(f1, "cy") == Approx(ground_y - 0.03 * scale).margin(0.02));
  CHECK(Attr(f1, "r") == Approx(0.004 * scale).margin(0.01));

  // The tipped box keeps its size: every panel has the same scale.
  const std::vector<Vec2> tipped = Points(doc[WithClass(doc, "object", last).at(0)]);
  REQUIRE(tipped.size() == 4);
  CHECK((tipped[1] - tipped[0]).norm() == Approx(0.1 * scale).margin(0.02));
  CHECK(tipped[1].y() < tipped[0].y());  // CCW tip lifts the right corner
}

TEST_CASE("Friction cones point along the inward normal, into the object", "[render]") {
  const Plan plan = TippedBoxPlan();
  const std::vector<Element> doc = ParseXml(RenderStoryboardSvg(plan));
  const int first = WithClass(doc, "frame").front();
  for (int cone : WithClass(doc, "cone", first)) {
    const std::vector<int> lines = Children(doc, cone, "line");
    REQUIRE(lines.size() == 1);
    const Element& axis = doc[lines[0]];
    const Vec2 from(Attr(axis, "x1"), Attr(axis, "y1")), to(Attr(axis, "x2"), Attr(axis, "y2"));
    const std::string with = doc[cone].attrs.at("data-with");
    if (with == "ground") {
      CHECK(to.y() < from.y());
      CHECK(to.x() == Approx(from.x()));
    } else if (with == "finger1") {
      CHECK(to.x() > from.x());  // from the left side, towards the right
    } else {
      CHECK(to.x() < from.x());
    }
    CHECK(Children(doc, cone, "path").size() == 1);  // mu > 0: a wedge
  }
}

TEST_CASE("Frame selection keeps the ends and every step start", "[render]") {
  Plan plan = TippedBoxPlan(60);
  for (Waypoint& w : plan.waypoints) w.step = w.step == 0 ? 0 : (w.t < 3.0 ? 1 : 2);
  const std::vector<int> frames = SelectFrames(plan, 8);
  CHECK(frames.size() == 8);
  CHECK(std::is_sorted(frames.begin(), frames.end()));
  CHECK(std::adjacent_find(frames.begin(), frames.end()) == frames.end());
  CHECK(frames.front() == 0);
  CHECK(frames.back() == 60);
  CHECK(std::count(frames.begin(), frames.end(), 1) == 1);   // step 1 starts
  CHECK(std::count(frames.begin(), frames.end(), 30) == 1);  // step 2 starts (t = 3.0)
  CHECK(SelectFrames(plan, 8) == frames);
  CHECK(SelectFrames(plan, 500).size() == 61);
}

TEST_CASE("Animated SVG: discrete visibility keyed to waypoint times", "[render]") {
  const Plan plan = TippedBoxPlan();
  const std::vector<Element> doc = ParseXml(RenderAnimatedSvg(plan));
  const std::vector<int> frames = WithClass(doc, "frame");
  CHECK(frames.size() == 11);
  int visible = 0;
  for (int f : frames) {
    visible += doc[f].attrs.at("visibility") == "visible";
    CHECK(WithClass(doc, "object", f).size() == 1);
    const std::vector<int> animate = Children(doc, f, "animate");
    REQUIRE(animate.size() == 1);
    CHECK(doc[animate[0]].attrs.at("calcMode") == "discrete");
    CHECK(doc[animate[0]].attrs.at("repeatCount") == "indefinite");
  }
  CHECK(visible == 1);
  // Waypoint 5 of 11 starts at t = 0.5 s of 1.0 s + 1.0 s hold.
  const Element& fifth = doc[Children(doc, frames[5], "animate").at(0)];
  CHECK(fifth.attrs.at("keyTimes") == "0;0.25;0.3");
  CHECK(fifth.attrs.at("dur") == "2s");
}

TEST_CASE("A long plan's animation is decimated and stays small", "[render]") {
  const Plan plan = TippedBoxPlan(500);
  const std::string svg = RenderAnimatedSvg(plan);
  CHECK(svg.size() < 2'000'000);
  const std::vector<Element> doc = ParseXml(svg);
  const std::size_t frames = WithClass(doc, "frame").size();
  CHECK(frames <= 200);
  CHECK(frames >= 150);
}

TEST_CASE("A plan that is not solved renders one panel with its reason", "[render]") {
  Plan plan = TippedBoxPlan();
  plan.status = PlanStatus::kInfeasible;
  plan.reason = "no antipodal pair at delta < 0.1 m & mu 0.5";
  plan.steps.clear();
  plan.waypoints.clear();
  for (const std::string& svg : {RenderStoryboardSvg(plan), RenderAnimatedSvg(plan)}) {
    CHECK(svg.find("no antipodal pair at delta &lt; 0.1 m &amp; mu 0.5") != std::string::npos);
    const std::vector<Element> doc = ParseXml(svg);
    const std::vector<int> frames = WithClass(doc, "frame");
    REQUIRE(frames.size() == 1);
    const std::vector<int> objects = WithClass(doc, "object", frames[0]);
    REQUIRE(objects.size() == 1);
    CHECK(WithClass(doc, "finger").empty());
    // At rest: the lowest vertices on the ground line.
    const double ground_y = Attr(doc[WithClass(doc, "ground").at(0)], "y1");
    const std::vector<Vec2> box = Points(doc[objects[0]]);
    CHECK(std::max(box[0].y(), box[1].y()) == Approx(ground_y).margin(0.01));
  }
}

TEST_CASE("Writing to an impossible path is an unreadable-file error", "[render]") {
  try {
    WriteSvgFile("<svg/>", "/nonexistent-dir/x.svg");
    FAIL("no exception");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kUnreadable);
  }
}

}  // namespace
}  // namespace tippick
