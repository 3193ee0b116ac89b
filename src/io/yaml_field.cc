#include "io/yaml_field.h"

#include <cmath>
#include <sstream>

#include "tippick/errors.h"
#include "tippick/planning/printable.h"

namespace tippick::io {

namespace {

// The checks of the whole document (ParseYamlText): duplicate keys, UTF-8, size.
class DocumentCheck {
 public:
  explicit DocumentCheck(const std::string& name) : name_(name) {}

  void Walk(const YAML::Node& node, const std::string& path, int depth) {
    if (++nodes_ > kMaxYamlNodes) Fail(node, path, "more than " + std::to_string(kMaxYamlNodes) + " YAML nodes");
    if (depth > 100) Fail(node, path, "nested more than 100 levels deep");
    if (node.IsScalar()) {
      if (!IsValidUtf8(node.Scalar())) Fail(node, path, "text is not valid UTF-8");
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) Walk(node[i], path + "[" + std::to_string(i) + "]", depth + 1);
    } else if (node.IsMap()) {
      std::set<std::string> keys;
      for (const auto& entry : node) {
        const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
        const std::string child = path.empty() ? key : path + "." + key;
        if (!IsValidUtf8(key)) Fail(entry.first, path, "a key is not valid UTF-8");
        if (entry.first.IsScalar() && !keys.insert(key).second) Fail(entry.first, child, "duplicate key");
        Walk(entry.second, child, depth + 1);
      }
    }
  }

 private:
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& path, const std::string& what) const {
    std::ostringstream msg;
    msg << name_ << ": ";
    if (node.Mark().line >= 0) msg << "line " << node.Mark().line + 1 << ": ";
    msg << (path.empty() ? "(top)" : path) << ": " << what;
    ThrowInvalidData(msg.str());
  }

  const std::string& name_;
  std::size_t nodes_ = 0;
};

}  // namespace

YAML::Node ParseYamlText(const std::string& text, const std::string& name) {
  try {
    YAML::Node root = YAML::Load(text);
    DocumentCheck(name).Walk(root, "", 0);
    return root;
  } catch (const YAML::Exception& e) {
    std::ostringstream msg;
    msg << name << ": ";
    if (e.mark.line >= 0) msg << "line " << e.mark.line + 1 << ": ";
    msg << "not valid YAML: " << e.msg;
    ThrowInvalidData(msg.str());
  }
}

void YamlField::Fail(const std::string& what) const {
  std::ostringstream msg;
  msg << file_ << ": ";
  if (node_.IsDefined() && node_.Mark().line >= 0) msg << "line " << node_.Mark().line + 1 << ": ";
  if (!name_.empty()) msg << name_ << ": ";
  msg << what;
  ThrowInvalidData(msg.str());
}

YamlField YamlField::Child(const std::string& key) const {
  return YamlField(file_, node_.IsMap() ? node_[key] : YAML::Node(), name_.empty() ? key : name_ + "." + key);
}

YamlField YamlField::Required(const std::string& key) const {
  if (!Has(key)) Fail("missing required field '" + key + "'");
  return Child(key);
}

YamlField YamlField::Item(std::size_t i) const {
  return YamlField(file_, node_[i], name_ + "[" + std::to_string(i) + "]");
}

void YamlField::OnlyKeys(const std::set<std::string>& allowed) const {
  if (!node_.IsMap()) Fail("expected a mapping");
  for (const auto& entry : node_) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    if (!allowed.count(key)) {
      YamlField(file_, entry.first, name_.empty() ? key : name_ + "." + key).Fail("unknown field");
    }
  }
}

double YamlField::Number() const {
  if (!node_.IsScalar()) Fail("expected a number");
  double value = 0.0;
  if (!YAML::convert<double>::decode(node_, value)) Fail("'" + node_.Scalar() + "' is not a number");
  if (!std::isfinite(value)) Fail("must be a finite number, got '" + node_.Scalar() + "'");
  return value;
}

double YamlField::Positive(const char* unit) const {
  const double value = Number();
  if (!(value > 0.0)) Fail(std::string("must be > 0 ") + unit + ", got " + node_.Scalar());
  return value;
}

int YamlField::Integer() const {
  if (!node_.IsScalar()) Fail("expected an integer");
  long long value = 0;
  if (!YAML::convert<long long>::decode(node_, value)) Fail("'" + node_.Scalar() + "' is not an integer");
  if (value < 0 || value > 1'000'000) Fail("integer out of range: " + node_.Scalar());
  return static_cast<int>(value);
}

std::string YamlField::Text() const {
  if (!node_.IsScalar()) Fail("expected a string");
  const std::string& text = node_.Scalar();
  if (!IsValidUtf8(text)) Fail("text is not valid UTF-8");
  for (char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) Fail("must not contain control characters (newlines, tabs)");
  }
  return text;
}

std::vector<double> YamlField::Numbers(std::size_t count) const {
  if (!node_.IsSequence() || node_.size() != count) {
    Fail("expected a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < count; ++i) values.push_back(Item(i).Number());
  return values;
}

Vec2 YamlField::Point() const {
  if (!node_.IsSequence() || node_.size() != 2) Fail("expected [x, y] in metres");
  return Vec2(Item(0).Number(), Item(1).Number());
}

}  // namespace tippick::io
