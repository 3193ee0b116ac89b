#pragma once
// Strict reading of small YAML files (object, surface and arm files): every error is
// one InputError line "FILE: line N: field.path: what is wrong". Private to src/io.

#include <cstdint>
#include <exception>
#include <new>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tippick/errors.h"
#include "tippick/types.h"

namespace tippick::io {

/// Parses YAML text; syntax errors become InputError with the line. The document is
/// then walked once: a mapping with a key twice (yaml-cpp would keep one silently), a
/// scalar that is not valid UTF-8, or more than kMaxYamlNodes nodes (aliases
/// included) is an InputError naming the line and the field path.
YAML::Node ParseYamlText(const std::string& text, const std::string& name);

/// Nodes a document may hold, counting each use of an alias: a 4 MB file of plain
/// data has fewer; an alias bomb has many more.
inline constexpr std::size_t kMaxYamlNodes = 2'000'000;

/// Runs parse(); whatever yaml-cpp or the standard library throws on hostile input
/// becomes one InputError line "NAME: not a valid WHAT: ..."; our own InputErrors
/// (which carry field names) pass through.
template <typename Parse>
auto GuardedParse(const std::string& name, const char* what, Parse&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const InputError&) {
    throw;
  } catch (const YAML::Exception& e) {
    ThrowInvalidData(name + ": not a valid " + what + ": " + e.msg);
  } catch (const std::bad_alloc&) {
    ThrowInvalidData(name + ": " + what + " too large to load");
  } catch (const std::exception& e) {
    ThrowInvalidData(name + ": not a valid " + what + ": " + e.what());
  }
}

/// A node with its file and dotted field name, and typed, validating accessors.
class YamlField {
 public:
  YamlField(std::string file, const YAML::Node& node, std::string name)
      : file_(std::move(file)), node_(node), name_(std::move(name)) {}

  /// Throws InputError(kInvalidData) naming the file, the line and the field.
  [[noreturn]] void Fail(const std::string& what) const;

  bool Has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }
  YamlField Child(const std::string& key) const;
  /// Child that must be present.
  YamlField Required(const std::string& key) const;
  YamlField Item(std::size_t i) const;
  /// Rejects keys outside `allowed`, so a typo is an error, not a silent default.
  void OnlyKeys(const std::set<std::string>& allowed) const;

  double Number() const;          ///< finite
  double Positive(const char* unit) const;  ///< finite and > 0
  int Integer() const;            ///< 0 .. 1,000,000
  std::string Text() const;       ///< valid UTF-8, no control characters
  std::vector<double> Numbers(std::size_t count) const;  ///< a list of exactly `count`
  Vec2 Point() const;             ///< [x, y]

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  YAML::Node node_;
  std::string name_;
};

}  // namespace tippick::io
