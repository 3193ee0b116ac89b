#include "tippick/io/plan_file.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/input_file.h"
#include "tippick/errors.h"
#include "tippick/io/output_file.h"
#include "tippick/planning/limits.h"
#include "tippick/planning/printable.h"

namespace tippick {
namespace {

using Json = nlohmann::ordered_json;

std::string NumberText(double v, int digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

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

// Where a value sits in the document, for messages: "waypoints[3].t".
struct Frame {
  bool object = false;
  std::string key;        // object: the key of the value being read
  std::size_t index = 0;  // array: the index of the value being read
  std::set<std::string> keys;
};

std::string PathOf(const std::vector<Frame>& stack) {
  std::string path;
  for (const Frame& f : stack) {
    if (f.object) {
      path += (path.empty() ? "" : ".") + PrintableText(f.key);
    } else {
      path += "[" + std::to_string(f.index) + "]";
    }
  }
  return path.empty() ? "plan" : path;
}

// Builds the document through nlohmann's DOM builder, refusing before it grows:
// nesting deeper than kMaxJsonDepth, more than kMaxJsonValues values or kMaxWaypoints
// elements in one array, duplicate keys, strings that are not UTF-8 or too long, and
// numbers outside the range of a double. The first refusal is kept for the message.
class LimitedSax {
 public:
  explicit LimitedSax(Json& root) : dom_(root, false) {}

  const std::string& error() const { return error_; }

  bool null() { return Value() && Done(dom_.null()); }
  bool boolean(bool v) { return Value() && Done(dom_.boolean(v)); }
  bool number_integer(Json::number_integer_t v) { return Value() && Done(dom_.number_integer(v)); }
  bool number_unsigned(Json::number_unsigned_t v) { return Value() && Done(dom_.number_unsigned(v)); }
  bool number_float(Json::number_float_t v, const std::string& s) {
    if (!std::isfinite(v)) return Fail(PathOf(stack_), "the number " + s + " is outside the range of a double");
    return Value() && Done(dom_.number_float(v, s));
  }
  bool string(std::string& v) { return Value() && Text(v) && Done(dom_.string(v)); }
  bool binary(Json::binary_t& v) { return Value() && Done(dom_.binary(v)); }
  bool start_object(std::size_t n) { return Open(true) && dom_.start_object(n); }
  bool start_array(std::size_t n) { return Open(false) && dom_.start_array(n); }
  bool key(std::string& k) {
    Frame& f = stack_.back();
    if (!Text(k)) return false;
    if (!f.keys.insert(k).second) {
      f.key = k;
      return Fail(PathOf(stack_), "duplicate key (each field may appear once)");
    }
    f.key = k;
    return dom_.key(k);
  }
  bool end_object() { return Close() && Done(dom_.end_object()); }
  bool end_array() { return Close() && Done(dom_.end_array()); }
  bool parse_error(std::size_t, const std::string& token, const nlohmann::detail::exception& e) {
    if (!error_.empty()) return false;
    if (e.id == 406) return Fail(PathOf(stack_), "the number " + PrintableText(token) + " is outside the range of a double");
    error_ = PathOf(stack_) + ": not valid JSON: " + PrintableText(e.what());
    return false;
  }

 private:
  bool Fail(const std::string& path, const std::string& what) {
    if (error_.empty()) error_ = path + ": " + what;
    return false;
  }

  // Every value counts against the budget; an array's element against its length.
  bool Value() {
    if (++values_ > limits::kMaxJsonValues) {
      return Fail(PathOf(stack_), "more than " + std::to_string(limits::kMaxJsonValues) + " JSON values in one plan");
    }
    if (!stack_.empty() && !stack_.back().object && stack_.back().index >= limits::kMaxWaypoints) {
      return Fail(PathOf(stack_), "more than " + std::to_string(limits::kMaxWaypoints) + " elements in one array");
    }
    return true;
  }

  bool Text(const std::string& v) {
    if (v.size() > limits::kMaxTextBytes) {
      return Fail(PathOf(stack_), "a string longer than " + std::to_string(limits::kMaxTextBytes) + " bytes");
    }
    if (!IsValidUtf8(v)) return Fail(PathOf(stack_), "not UTF-8 text: '" + PrintableText(v) + "'");
    return true;
  }

  bool Open(bool object) {
    if (!Value()) return false;
    if (static_cast<int>(stack_.size()) >= limits::kMaxJsonDepth) {
      return Fail(PathOf(stack_), "nested deeper than " + std::to_string(limits::kMaxJsonDepth) + " levels");
    }
    stack_.push_back(Frame{object, {}, 0, {}});
    return true;
  }

  bool Close() {
    stack_.pop_back();
    return true;
  }

  // After a whole value: the enclosing array moves on to its next element.
  bool Done(bool ok) {
    if (ok && !stack_.empty() && !stack_.back().object) ++stack_.back().index;
    return ok;
  }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::vector<Frame> stack_;
  std::size_t values_ = 0;
  std::string error_;
};

std::string RangeText(const limits::Range& r) {
  const std::string unit = *r.unit ? std::string(" ") + r.unit : std::string();
  return "[" + NumberText(r.lo, 6) + ", " + NumberText(r.hi, 6) + "]" + unit + " (" + r.why + ")";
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

  void OnlyKeys(const std::set<std::string>& allowed) const {
    if (!node_.is_object()) Fail("expected an object");
    for (const auto& item : node_.items()) {
      if (!allowed.count(item.key())) Fail("unknown field '" + PrintableText(item.key()) + "'");
    }
  }

  /// A number in `range` (finite: the range is).
  double Number(const limits::Range& range) const {
    if (!node_.is_number()) Fail("expected a number");
    const double v = node_.get<double>();
    if (!std::isfinite(v)) Fail("not a finite number");
    if (!range.Contains(v)) Fail(NumberText(v, 9) + " is outside " + RangeText(range));
    return v;
  }

  long long Integer() const {
    if (!node_.is_number_integer()) Fail("expected an integer");
    if (node_.is_number_unsigned() && node_.get<std::uint64_t>() > 1'000'000'000u) Fail("integer out of range");
    return node_.get<long long>();
  }

  /// Any integer from 0 to 2^64 - 1 (a seed).
  std::uint64_t Unsigned() const {
    if (node_.is_number_unsigned()) return node_.get<std::uint64_t>();
    if (node_.is_number_integer()) Fail("must be >= 0");
    Fail("expected an integer from 0 to 18446744073709551615");
  }

  std::string Text() const {
    if (!node_.is_string()) Fail("expected a string");
    return node_.get<std::string>();
  }

  std::size_t ArraySize(std::size_t max, const char* what) const {
    if (!node_.is_array()) Fail("expected an array");
    if (node_.size() > max) Fail("more than " + std::to_string(max) + " " + what);
    return node_.size();
  }

  Vec2 Point2(const limits::Range& range = limits::kCoordinate) const {
    if (ArraySize(2, "numbers") != 2) Fail("expected [x, y]");
    return Vec2((*this)[0].Number(range), (*this)[1].Number(range));
  }

  /// The one of `values` whose plan-file word (ToString) is the text.
  template <typename Enum>
  Enum OneOf(std::initializer_list<Enum> values) const {
    const std::string v = Text();
    for (const Enum e : values) {
      if (v == ToString(e)) return e;
    }
    Fail("unexpected value '" + PrintableText(v) + "'");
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
  w.t = r["t"].Number(limits::kTime);
  w.step = SmallIndex(r["step"]);
  const Reader pose = r["object_pose"];
  if (pose.ArraySize(3, "numbers") != 3) pose.Fail("expected [x, y, theta]");
  w.object_pose = Vec3(pose[0].Number(limits::kCoordinate), pose[1].Number(limits::kCoordinate),
                       pose[2].Number(limits::kAngle));
  const Reader fingers = r["fingers"];
  if (fingers.ArraySize(2, "fingers") != 2) fingers.Fail("expected two finger positions");
  w.fingers = {fingers[0].Point2(), fingers[1].Point2()};
  const Reader contacts = r["contacts"];
  const std::size_t n = contacts.ArraySize(limits::kMaxContacts, "contacts");
  for (std::size_t i = 0; i < n; ++i) {
    const Reader c = contacts[i];
    c.OnlyKeys({"with", "point", "normal", "mu"});
    w.contacts.push_back(PlanContact{c["with"].OneOf({Body::kGround, Body::kFinger1, Body::kFinger2}),
                                     c["point"].Point2(), c["normal"].Point2(), c["mu"].Number(limits::kFriction)});
  }
  return w;
}

void ReadObject(const Reader& object, Plan& plan) {
  object.OnlyKeys({"name", "polygon", "com", "mass"});
  plan.object_name = object["name"].Text();
  const Reader polygon = object["polygon"];
  const std::size_t n = polygon.ArraySize(limits::kMaxVertices, "vertices");
  for (std::size_t i = 0; i < n; ++i) plan.polygon.push_back(polygon[i].Point2());
  plan.com = object["com"].Point2();
  plan.mass = object["mass"].Number(limits::kMass);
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
  plan.seed = r["seed"].Unsigned();
  plan.planning_time_s = r["planning_time_s"].Number(limits::kPlanningTime);
  ReadObject(r["object"], plan);
  const Reader gripper = r["gripper"];
  gripper.OnlyKeys({"delta", "finger_radius"});
  plan.delta = gripper["delta"].Number(limits::kDelta);
  plan.finger_radius = gripper["finger_radius"].Number(limits::kFingerRadius);
  const Reader friction = r["friction"];
  friction.OnlyKeys({"ground", "finger"});
  plan.mu_ground = friction["ground"].Number(limits::kFriction);
  plan.mu_finger = friction["finger"].Number(limits::kFriction);
  plan.gravity = r["gravity"].Number(limits::kGravity);
  const Reader steps = r["steps"];
  const std::size_t m = steps.ArraySize(limits::kMaxSteps, "steps");
  for (std::size_t i = 0; i < m; ++i) plan.steps.push_back(ReadStep(steps[i]));
  const Reader waypoints = r["waypoints"];
  const std::size_t count = waypoints.ArraySize(limits::kMaxWaypoints, "waypoints");
  plan.waypoints.reserve(count);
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
  if (text.size() > limits::kMaxPlanBytes) {
    ThrowInvalidData(name + ": plan file larger than " + std::to_string(limits::kMaxPlanBytes >> 20) + " MiB");
  }
  // nlohmann's lexer ends the document at a NUL byte; a plan is text and has none.
  const std::size_t nul = text.find('\0');
  if (nul != std::string::npos) ThrowInvalidData(name + ": a NUL byte at offset " + std::to_string(nul));
  Json root;
  LimitedSax sax(root);
  if (!Json::sax_parse(text, &sax) || !sax.error().empty()) {
    ThrowInvalidData(name + ": " + (sax.error().empty() ? std::string("not valid JSON") : sax.error()));
  }
  try {
    return ReadPlan(Reader(name, root, ""));
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    ThrowInvalidData(name + ": not a valid plan: " + PrintableText(e.what()));
  }
}

Plan ReadPlanFile(const std::string& path) {
  return ParsePlanJson(ReadInputFile(path, limits::kMaxPlanBytes, "a plan file"), path);
}

}  // namespace tippick
