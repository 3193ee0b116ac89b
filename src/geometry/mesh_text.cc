// The shared helpers of the mesh readers (mesh_text.h).

#include "geometry/mesh_text.h"

#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>

namespace tippick::mesh_detail {
namespace {

enum class NumberStatus { kOk, kMalformed, kOutOfRange };

// from_chars rejects a leading '+', which some writers emit; accept exactly one.
std::string_view StripPlus(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') {
    token.remove_prefix(1);
  }
  return token;
}

// T is double or std::int64_t.
template <typename T>
NumberStatus ParseNumber(std::string_view token, T* value) {
  token = StripPlus(token);
  if (token.empty()) return NumberStatus::kMalformed;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (ec != std::errc() || ptr != end) return NumberStatus::kMalformed;
  return NumberStatus::kOk;
}

// A number token of type T, or an error; `kind` follows `what` in the message for a
// token that is not a number at all.
template <typename T>
T RequireNumber(const Context& ctx, Location where, std::string_view token, const char* what,
                const char* kind) {
  T value = 0;
  switch (ParseNumber(token, &value)) {
    case NumberStatus::kOk:
      return value;
    case NumberStatus::kOutOfRange:
      ctx.Fail(where, std::string(what) + " " + Quote(token) + " is out of range");
    case NumberStatus::kMalformed:
      break;
  }
  ctx.Fail(where, std::string("expected ") + what + kind + ", found " + Quote(token));
}

// The part of a line before a '#' comment.
std::string_view StripComment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

}  // namespace

std::string Quote(std::string_view text) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kMaxShown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (text.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

double RequireDouble(const Context& ctx, Location where, std::string_view token, const char* what) {
  return RequireNumber<double>(ctx, where, token, what, "");
}

std::int64_t RequireInt(const Context& ctx, Location where, std::string_view token,
                        const char* what) {
  return RequireNumber<std::int64_t>(ctx, where, token, what, " (an integer)");
}

std::uint64_t RequireCount(const Context& ctx, Location where, std::string_view token,
                           const char* what) {
  const std::int64_t value = RequireInt(ctx, where, token, what);
  if (value < 0) ctx.Fail(where, std::string(what) + " " + Quote(token) + " is negative");
  return static_cast<std::uint64_t>(value);
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::string_view StripByteOrderMark(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

bool NextContentLine(LineCursor& lines, LineTokens* tokens) {
  std::string_view line;
  while (lines.Next(&line)) {
    *tokens = LineTokens(StripComment(line));
    if (!tokens->Empty()) return true;
  }
  return false;
}

Vec3 ReadCoordinates(const Context& ctx, Location where, LineTokens& tokens) {
  Vec3 p;
  for (int axis = 0; axis < 3; ++axis) {
    std::string_view token;
    if (!tokens.Next(&token)) ctx.Fail(where, "vertex has fewer than 3 coordinates");
    p[axis] = RequireDouble(ctx, where, token, "a coordinate");
  }
  return p;
}

void RequireBytesFor(const Context& ctx, Location where, std::uint64_t count,
                     std::uint64_t min_bytes, std::uint64_t available, const char* what) {
  if (min_bytes > 0 && count > available / min_bytes) {
    ctx.Fail(where, "declares " + std::to_string(count) + " " + what + " but only " +
                        std::to_string(available) + " bytes remain for them");
  }
}

void RequireCountWithin(const Context& ctx, Location where, std::uint64_t count, std::size_t limit,
                        const char* what) {
  if (count > limit) {
    ctx.Fail(where, "declares " + std::to_string(count) + " " + what + ", more than the limit of " +
                        std::to_string(limit));
  }
}

}  // namespace tippick::mesh_detail
