#include "tippick/io/plan_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tippick/errors.h"
#include "tippick/io/output_file.h"

namespace tippick {
namespace {

using Json = nlohmann::ordered_json;

Json Point(const Vec2& p) { return Json::array({p.x(), p.y()}); }

Json StepToJson(const PlanStep& step) {
  Json j;
  j["kind"] = ToString(step.kind);
  if (step.kind == StepKind::kTip) {
    j["type"] = ToString(step.type);
    j["pivot"] = step.pivot;
    j["direction"] = ToString(step.direction);
    j["pole"] = Point(step.pole);
  } else if (step.kind == StepKind::kRegrasp) {
    j["about"] = ToString(step.about);
    j["from_edge"] = step.from_edge;
    j["to_edge"] = step.to_edge;
  }
  return j;
}

Json WaypointToJson(const Waypoint& w) {
  Json j;
  j["t"] = w.t;
  j["step"] = w.step;
  j["object_pose"] = Json::array({w.object_pose.x(), w.object_pose.y(), w.object_pose.z()});
  j["fingers"] = Json::array({Point(w.fingers[0]), Point(w.fingers[1])});
  j["contacts"] = Json::array();
  for (const PlanContact& c : w.contacts) {
    j["contacts"].push_back(
        Json{{"with", ToString(c.with)}, {"point", Point(c.point)}, {"normal", Point(c.normal)}, {"mu", c.mu}});
  }
  return j;
}

// Strict reader: a path for messages, type checks, no unknown keys.
class Reader {
 public:
  Reader(const std::string& file, const Json& node, std::string path)
      : file_(file), node_(node), path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& what) const {
    ThrowInvalidData(file_ + ": " + (path_.empty() ? std::string("plan") : path_) + ": " + what);
  }

  Reader operator[](const std::string& key) const {
    if (!node_.is_object()) Fail("expected an object");
    const auto it = node_.find(key);
    const std::string path = path_.empty() ? key : path_ + "." + key;
    if (it == node_.end()) ThrowInvalidData(file_ + ": " + path + ": missing");
    return Reader(file_, *it, path);
  }

  Reader operator[](std::size_t i) const {
    return Reader(file_, node_.at(i), path_ + "[" + std::to_string(i) + "]");
  }

  bool Has(const std::string& key) const { return node_.is_object() && node_.contains(key); }

  void OnlyKeys(const std::set<std::string>& allowed) const {
    if (!node_.is_object()) Fail("expected an object");
    for (const auto& item : node_.items()) {
      if (!allowed.count(item.key())) Fail("unknown field '" + item.key() + "'");
    }
  }

  double Number() const {
    if (!node_.is_number()) Fail("expected a number");
    const double v = node_.get<double>();
    if (!std::isfinite(v)) Fail("not a finite number");
    return v;
  }

  long long Integer() const {
    if (!node_.is_number_integer()) Fail("expected an integer");
    return node_.get<long long>();
  }

  std::string Text() const {
    if (!node_.is_string()) Fail("expected a string");
    return node_.get<std::string>();
  }

  std::size_t ArraySize() const {
    if (!node_.is_array()) Fail("expected an array");
    return node_.size();
  }

  Vec2 Point2() const {
    if (ArraySize() != 2) Fail("expected [x, y]");
    return Vec2((*this)[0].Number(), (*this)[1].Number());
  }

  std::string OneOf(const std::set<std::string>& values) const {
    const std::string v = Text();
    if (!values.count(v)) Fail("unexpected value '" + v + "'");
    return v;
  }

  /// The one of `values` whose plan-file word (ToString) is the text.
  template <typename Enum>
  Enum OneOf(std::initializer_list<Enum> values) const {
    const std::string v = Text();
    for (const Enum e : values) {
      if (v == ToString(e)) return e;
    }
    Fail("unexpected value '" + v + "'");
  }

 private:
  const std::string& file_;
  const Json& node_;
  std::string path_;
};

int SmallIndex(const Reader& r) {
  const long long v = r.Integer();
  if (v < -1 || v > 1'000'000) r.Fail("index out of range");
  return static_cast<int>(v);
}

PlanStep ReadStep(const Reader& r) {
  PlanStep step;
  step.kind = r["kind"].OneOf({StepKind::kApproach, StepKind::kTip, StepKind::kRegrasp, StepKind::kLift,
                                StepKind::kTouchdown, StepKind::kRelease});
  if (step.kind == StepKind::kTip) {
    r.OnlyKeys({"kind", "type", "pivot", "direction", "pole"});
    step.type = r["type"].OneOf({TipType::kI, TipType::kII});
    step.pivot = SmallIndex(r["pivot"]);
    step.direction = r["direction"].OneOf({TurnDirection::kCcw, TurnDirection::kCw});
    step.pole = r["pole"].Point2();
  } else if (step.kind == StepKind::kRegrasp) {
    r.OnlyKeys({"kind", "about", "from_edge", "to_edge"});
    step.about = r["about"].OneOf({Body::kFinger1, Body::kFinger2});
    step.from_edge = SmallIndex(r["from_edge"]);
    step.to_edge = SmallIndex(r["to_edge"]);
  } else {
    r.OnlyKeys({"kind"});
  }
  return step;
}

Waypoint ReadWaypoint(const Reader& r) {
  r.OnlyKeys({"t", "step", "object_pose", "fingers", "contacts"});
  Waypoint w;
  w.t = r["t"].Number();
  w.step = SmallIndex(r["step"]);
  const Reader pose = r["object_pose"];
  if (pose.ArraySize() != 3) pose.Fail("expected [x, y, theta]");
  w.object_pose = Vec3(pose[0].Number(), pose[1].Number(), pose[2].Number());
  const Reader fingers = r["fingers"];
  if (fingers.ArraySize() != 2) fingers.Fail("expected two finger positions");
  w.fingers = {fingers[0].Point2(), fingers[1].Point2()};
  const Reader contacts = r["contacts"];
  const std::size_t n = contacts.ArraySize();
  if (n > 16) contacts.Fail("too many contacts");
  for (std::size_t i = 0; i < n; ++i) {
    const Reader c = contacts[i];
    c.OnlyKeys({"with", "point", "normal", "mu"});
    w.contacts.push_back(PlanContact{c["with"].OneOf({Body::kGround, Body::kFinger1, Body::kFinger2}),
                                     c["point"].Point2(), c["normal"].Point2(), c["mu"].Number()});
  }
  return w;
}

Plan ReadPlan(const Reader& r) {
  r.OnlyKeys({"format", "version", "task", "status", "reason", "planner", "seed",
              "planning_time_s", "object", "gripper", "friction", "gravity", "steps", "waypoints"});
  if (r["format"].Text() != "tippick-plan") r["format"].Fail("not a tippick-plan file");
  if (r["version"].Integer() != 1) r["version"].Fail("unsupported version");
  Plan plan;
  plan.task = r["task"].OneOf({Task::kPick, Task::kPlace});
  plan.status = r["status"].OneOf({PlanStatus::kSolved, PlanStatus::kInfeasible, PlanStatus::kTimeout});
  plan.reason = r["reason"].Text();
  plan.planner = r["planner"].Text();
  const long long seed = r["seed"].Integer();
  if (seed < 0) r["seed"].Fail("must be >= 0");
  plan.seed = static_cast<std::uint64_t>(seed);
  plan.planning_time_s = r["planning_time_s"].Number();
  const Reader object = r["object"];
  object.OnlyKeys({"name", "polygon", "com", "mass"});
  plan.object_name = object["name"].Text();
  const Reader polygon = object["polygon"];
  const std::size_t n = polygon.ArraySize();
  if (n > 100'000) polygon.Fail("too many vertices");
  for (std::size_t i = 0; i < n; ++i) plan.polygon.push_back(polygon[i].Point2());
  plan.com = object["com"].Point2();
  plan.mass = object["mass"].Number();
  const Reader gripper = r["gripper"];
  gripper.OnlyKeys({"delta", "finger_radius"});
  plan.delta = gripper["delta"].Number();
  plan.finger_radius = gripper["finger_radius"].Number();
  const Reader friction = r["friction"];
  friction.OnlyKeys({"ground", "finger"});
  plan.mu_ground = friction["ground"].Number();
  plan.mu_finger = friction["finger"].Number();
  plan.gravity = r["gravity"].Number();
  const Reader steps = r["steps"];
  for (std::size_t i = 0, m = steps.ArraySize(); i < m; ++i) plan.steps.push_back(ReadStep(steps[i]));
  const Reader waypoints = r["waypoints"];
  const std::size_t count = waypoints.ArraySize();
  if (count > 10'000'000) waypoints.Fail("too many waypoints");
  for (std::size_t i = 0; i < count; ++i) plan.waypoints.push_back(ReadWaypoint(waypoints[i]));
  return plan;
}

}  // namespace

std::string PlanToJson(const Plan& plan) {
  Json j;
  j["format"] = "tippick-plan";
  j["version"] = 1;
  j["task"] = ToString(plan.task);
  j["status"] = ToString(plan.status);
  j["reason"] = plan.reason;
  j["planner"] = plan.planner;
  j["seed"] = plan.seed;
  j["planning_time_s"] = plan.planning_time_s;
  Json polygon = Json::array();
  for (const Vec2& p : plan.polygon) polygon.push_back(Point(p));
  j["object"] = Json{{"name", plan.object_name}, {"polygon", polygon}, {"com", Point(plan.com)},
                     {"mass", plan.mass}};
  j["gripper"] = Json{{"delta", plan.delta}, {"finger_radius", plan.finger_radius}};
  j["friction"] = Json{{"ground", plan.mu_ground}, {"finger", plan.mu_finger}};
  j["gravity"] = plan.gravity;
  j["steps"] = Json::array();
  for (const PlanStep& s : plan.steps) j["steps"].push_back(StepToJson(s));
  j["waypoints"] = Json::array();
  for (const Waypoint& w : plan.waypoints) j["waypoints"].push_back(WaypointToJson(w));
  return j.dump(1) + "\n";
}

void WritePlanFile(const Plan& plan, const std::string& path) { WriteFileAtomically(path, PlanToJson(plan)); }

Plan ParsePlanJson(const std::string& text, const std::string& name) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    ThrowInvalidData(name + ": not valid JSON: " + e.what());
  }
  try {
    return ReadPlan(Reader(name, root, ""));
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    ThrowInvalidData(name + ": not a valid plan: " + e.what());
  }
}

Plan ReadPlanFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowUnreadable(path + ": no such file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) ThrowUnreadable(path + ": cannot read: " + ec.message());
  if (size > (1u << 30)) ThrowInvalidData(path + ": plan file larger than 1 GiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowUnreadable(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return ParsePlanJson(text.str(), path);
}

}  // namespace tippick
