#pragma once
// What the mesh readers share (mesh_off.cc, mesh_obj.cc, mesh_stl.cc, mesh_ply.cc;
// mesh_reader.cc picks one by format): error locations, numbers as whole tokens, text
// scanning and the builder that enforces the limits. Private to src/geometry.
//
// Mesh files are untrusted input: every count is checked against the limits and
// against the bytes that are actually there before anything is reserved, every index
// is range-checked, every coordinate must be finite, and every loop advances through
// the input, so no file can make a reader allocate without bound, hang or crash.
// Anything unexpected becomes an InputError that names the file and the line (text)
// or the byte offset (binary).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tippick/errors.h"
#include "tippick/geometry/mesh.h"

namespace tippick::mesh_detail {

// Coordinates larger than this are rejected: real objects are nowhere near it, and it
// keeps the volume integrals (products of three coordinates) far from overflow.
inline constexpr double kMaxCoordinateMagnitude = 1e12;

// ---------------------------------------------------------------------------------
// Error reporting

// Where in the file a problem is: a line for text formats, a byte offset for binary.
struct Location {
  enum class Kind { kFile, kLine, kByteOffset };
  Kind kind = Kind::kFile;
  std::size_t value = 0;

  static Location Line(std::size_t line) { return {Kind::kLine, line}; }
  static Location Offset(std::size_t offset) { return {Kind::kByteOffset, offset}; }
};

// Quotes a piece of the file for an error message: short, one line, printable.
std::string Quote(std::string_view text);

// Formats doubles compactly for messages.
std::string Num(double value);

// The file name and limits of one parse; all errors go through Fail.
class Context {
 public:
  Context(const std::string& name, const MeshLimits& limits) : name_(name), limits_(limits) {
    // Vertex indices are 32-bit, whatever the caller allows.
    limits_.max_vertices = std::min<std::size_t>(limits_.max_vertices, UINT32_MAX);
  }

  const MeshLimits& limits() const { return limits_; }

  [[noreturn]] void Fail(Location where, const std::string& what) const {
    switch (where.kind) {
      case Location::Kind::kLine:
        ThrowInvalidData(name_ + ": line " + std::to_string(where.value) + ": " + what);
      case Location::Kind::kByteOffset:
        ThrowInvalidData(name_ + ": byte offset " + std::to_string(where.value) + ": " + what);
      case Location::Kind::kFile:
        break;
    }
    ThrowInvalidData(name_ + ": " + what);
  }

 private:
  const std::string& name_;
  MeshLimits limits_;
};

// ---------------------------------------------------------------------------------
// Numbers: whole tokens only, so "1.0abc" or "1e5x" is an error, not 1.0.

// Parses a number token or fails with a message naming what was expected.
double RequireDouble(const Context& ctx, Location where, std::string_view token, const char* what);

std::int64_t RequireInt(const Context& ctx, Location where, std::string_view token,
                        const char* what);

// A non-negative count declared by the file; the caller compares it with the limits.
std::uint64_t RequireCount(const Context& ctx, Location where, std::string_view token,
                           const char* what);

bool EqualsIgnoreCase(std::string_view a, std::string_view b);

// ---------------------------------------------------------------------------------
// Text scanning

// Blanks within a line; '\n' ends a line and is handled by the scanners.
inline bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits a text into lines, counting them from 1.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}

  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    *line = text_.substr(pos_, stop - pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++line_;
    return true;
  }

  std::size_t line() const { return line_; }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

// Whitespace-separated tokens of one line.
class LineTokens {
 public:
  LineTokens() = default;
  explicit LineTokens(std::string_view line) : rest_(line) {}

  bool Next(std::string_view* token) {
    std::size_t i = 0;
    while (i < rest_.size() && IsBlank(rest_[i])) ++i;
    if (i == rest_.size()) {
      rest_ = {};
      return false;
    }
    std::size_t j = i;
    while (j < rest_.size() && !IsBlank(rest_[j])) ++j;
    *token = rest_.substr(i, j - i);
    rest_.remove_prefix(j);
    return true;
  }

  bool Empty() {
    LineTokens copy = *this;
    std::string_view unused;
    return !copy.Next(&unused);
  }

 private:
  std::string_view rest_;
};

// Editors on Windows may start a text file with a UTF-8 byte order mark.
std::string_view StripByteOrderMark(std::string_view text);

// Next line that holds anything besides blanks and a '#' comment.
bool NextContentLine(LineCursor& lines, LineTokens* tokens);

// Whitespace-separated tokens across lines, remembering the line of each token.
class TokenStream {
 public:
  explicit TokenStream(std::string_view text, std::size_t first_line = 1)
      : text_(text), line_(first_line) {}

  bool Next(std::string_view* token) {
    SkipSpace();
    if (pos_ == text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !IsBlank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    *token = text_.substr(start, pos_ - start);
    token_line_ = line_;
    return true;
  }

  // Skips to the start of the next line (a free-form name after "solid", say).
  void SkipRestOfLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  // Line of the last token returned, or of the end of the text after a failed Next.
  std::size_t line() const { return token_line_; }
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  void SkipSpace() {
    while (pos_ < text_.size() && (IsBlank(text_[pos_]) || text_[pos_] == '\n')) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    token_line_ = line_;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_;
  std::size_t token_line_ = 1;
};

// ---------------------------------------------------------------------------------
// Building the mesh

// Collects vertices and fan-triangulated faces, enforcing the limits as it goes.
class MeshBuilder {
 public:
  explicit MeshBuilder(const Context& ctx) : ctx_(ctx) {}

  // Reserves only after the caller has checked the counts against limits and bytes.
  void Reserve(std::size_t vertices, std::size_t triangles) {
    mesh_.vertices.reserve(std::min(vertices, ctx_.limits().max_vertices));
    mesh_.triangles.reserve(std::min(triangles, ctx_.limits().max_faces));
  }

  std::size_t vertex_count() const { return mesh_.vertices.size(); }

  void AddVertex(const Vec3& p, Location where) {
    for (int axis = 0; axis < 3; ++axis) {
      if (!std::isfinite(p[axis])) {
        ctx_.Fail(where, "vertex coordinate " + Num(p[axis]) + " is not finite");
      }
      if (std::abs(p[axis]) > kMaxCoordinateMagnitude) {
        ctx_.Fail(where, "vertex coordinate " + Num(p[axis]) + " exceeds the limit of " +
                             Num(kMaxCoordinateMagnitude));
      }
    }
    if (mesh_.vertices.size() >= ctx_.limits().max_vertices) {
      ctx_.Fail(where, "more than the limit of " + std::to_string(ctx_.limits().max_vertices) +
                           " vertices");
    }
    mesh_.vertices.push_back(p);
  }

  // Checks a face's corner count before its indices are read.
  void CheckCorners(std::uint64_t corners, Location where) const {
    if (corners < 3) {
      ctx_.Fail(where, "face has " + std::to_string(corners) + " corners, at least 3 needed");
    }
    if (corners > ctx_.limits().max_face_corners) {
      ctx_.Fail(where, "face has " + std::to_string(corners) + " corners, more than the limit of " +
                           std::to_string(ctx_.limits().max_face_corners));
    }
  }

  // Adds a polygon of range-checked indices as a fan; triangles that repeat an index
  // have no area and are dropped.
  void AddFace(const std::vector<std::uint32_t>& corners, Location where) {
    CheckCorners(corners.size(), where);
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
      const std::uint32_t a = corners[0], b = corners[k], c = corners[k + 1];
      if (a == b || b == c || c == a) continue;
      if (mesh_.triangles.size() >= ctx_.limits().max_faces) {
        ctx_.Fail(where, "more than the limit of " + std::to_string(ctx_.limits().max_faces) +
                             " triangles");
      }
      mesh_.triangles.push_back({a, b, c});
    }
  }

  TriangleMesh Finish() {
    if (mesh_.triangles.empty()) {
      ctx_.Fail(Location{}, "no faces with three distinct vertices");
    }
    return std::move(mesh_);
  }

 private:
  const Context& ctx_;
  TriangleMesh mesh_;
};

// Reads the three coordinates of a vertex from tokens of one line.
Vec3 ReadCoordinates(const Context& ctx, Location where, LineTokens& tokens);

// Checks that `count` records of at least `min_bytes` each fit in `available` bytes.
void RequireBytesFor(const Context& ctx, Location where, std::uint64_t count,
                     std::uint64_t min_bytes, std::uint64_t available, const char* what);

void RequireCountWithin(const Context& ctx, Location where, std::uint64_t count, std::size_t limit,
                        const char* what);

static_assert(std::numeric_limits<float>::is_iec559 && std::numeric_limits<double>::is_iec559,
              "binary PLY and STL readers assume IEEE 754 floats");

// ---------------------------------------------------------------------------------
// The readers, one file each. ParseMesh (mesh_reader.cc) has already refused an empty
// or oversized file, and stripped a byte order mark from OFF and OBJ.

TriangleMesh ParseOff(std::string_view bytes, const Context& ctx);
TriangleMesh ParseObj(std::string_view bytes, const Context& ctx);
TriangleMesh ParseStl(std::string_view bytes, const Context& ctx);
TriangleMesh ParsePly(std::string_view bytes, const Context& ctx);

}  // namespace tippick::mesh_detail
