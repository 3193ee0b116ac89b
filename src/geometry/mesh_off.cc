// The OFF reader (see mesh_text.h for the rules every reader keeps).

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/mesh_text.h"

namespace tippick::mesh_detail {
namespace {

// Extra values on a line (colours, say) are ignored, but they must be numbers.
void RequireOnlyNumbers(const Context& ctx, Location where, LineTokens& tokens) {
  std::string_view token;
  while (tokens.Next(&token)) RequireDouble(ctx, where, token, "a number");
}

}  // namespace

// One record per line, as every common writer does; extra numbers after a vertex
// (colour, normal) or a face (colour) are ignored.
TriangleMesh ParseOff(std::string_view bytes, const Context& ctx) {
  LineCursor lines(bytes);
  LineTokens tokens;
  if (!NextContentLine(lines, &tokens)) ctx.Fail(Location{}, "no OFF header");
  std::string_view keyword;
  tokens.Next(&keyword);
  Location where = Location::Line(lines.line());
  // Optional prefixes add per-vertex data after x y z (ST texture, C colour, N
  // normal), which the line-based reading below ignores; 4D and nD OFF are different.
  std::string_view variant = keyword;
  if (variant.size() >= 3 && variant.substr(variant.size() - 3) == "OFF") {
    variant.remove_suffix(3);
  } else {
    ctx.Fail(where, "expected the OFF header, found " + Quote(keyword));
  }
  if (variant.substr(0, std::min<std::size_t>(2, variant.size())) == "ST") variant.remove_prefix(2);
  if (!variant.empty() && variant.front() == 'C') variant.remove_prefix(1);
  if (!variant.empty() && variant.front() == 'N') variant.remove_prefix(1);
  if (!variant.empty()) ctx.Fail(where, "unsupported OFF variant " + Quote(keyword));

  // The counts may follow the keyword on the same line or come on the next one.
  std::string_view token;
  LineTokens counts = tokens;
  if (counts.Empty()) {
    if (!NextContentLine(lines, &counts)) ctx.Fail(where, "missing vertex and face counts");
    where = Location::Line(lines.line());
  }
  std::string_view count_tokens[3];
  int found = 0;
  while (counts.Next(&token)) {
    if (found == 3) ctx.Fail(where, "unexpected " + Quote(token) + " after the counts");
    count_tokens[found++] = token;
  }
  if (found == 1 && EqualsIgnoreCase(count_tokens[0], "BINARY")) {
    ctx.Fail(where, "binary OFF is not supported");
  }
  if (found < 2) ctx.Fail(where, "expected vertex and face counts");
  const std::uint64_t vertex_count = RequireCount(ctx, where, count_tokens[0], "vertex count");
  const std::uint64_t face_count = RequireCount(ctx, where, count_tokens[1], "face count");
  if (found == 3) RequireCount(ctx, where, count_tokens[2], "edge count");
  RequireCountWithin(ctx, where, vertex_count, ctx.limits().max_vertices, "vertices");
  RequireCountWithin(ctx, where, face_count, ctx.limits().max_faces, "faces");
  // The shortest vertex line is "0 0 0\n" (6 bytes), the shortest face "3 0 1 2\n" (8);
  // the last line may lack its newline.
  const std::uint64_t available = lines.remaining() + 1;
  if (vertex_count > available / 6 || face_count > available / 8 ||
      6 * vertex_count + 8 * face_count > available) {
    ctx.Fail(where, "declares " + std::to_string(vertex_count) + " vertices and " +
                        std::to_string(face_count) + " faces but only " +
                        std::to_string(lines.remaining()) + " bytes follow");
  }

  MeshBuilder builder(ctx);
  builder.Reserve(vertex_count, face_count);
  for (std::uint64_t i = 0; i < vertex_count; ++i) {
    if (!NextContentLine(lines, &tokens)) {
      ctx.Fail(Location::Line(lines.line()), "file ends after " + std::to_string(i) + " of " +
                                                 std::to_string(vertex_count) + " vertices");
    }
    where = Location::Line(lines.line());
    builder.AddVertex(ReadCoordinates(ctx, where, tokens), where);
    RequireOnlyNumbers(ctx, where, tokens);
  }
  std::vector<std::uint32_t> corners;
  for (std::uint64_t i = 0; i < face_count; ++i) {
    if (!NextContentLine(lines, &tokens)) {
      ctx.Fail(Location::Line(lines.line()), "file ends after " + std::to_string(i) + " of " +
                                                 std::to_string(face_count) + " faces");
    }
    where = Location::Line(lines.line());
    tokens.Next(&token);
    const std::uint64_t n = RequireCount(ctx, where, token, "corner count");
    builder.CheckCorners(n, where);
    corners.clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      if (!tokens.Next(&token)) {
        ctx.Fail(where,
                 "face has " + std::to_string(k) + " of " + std::to_string(n) + " vertex indices");
      }
      const std::int64_t index = RequireInt(ctx, where, token, "a vertex index");
      if (index < 0 || static_cast<std::uint64_t>(index) >= vertex_count) {
        ctx.Fail(where, "vertex index " + std::to_string(index) + " out of range [0, " +
                            std::to_string(vertex_count) + ")");
      }
      corners.push_back(static_cast<std::uint32_t>(index));
    }
    RequireOnlyNumbers(ctx, where, tokens);  // an optional face colour
    builder.AddFace(corners, where);
  }
  if (NextContentLine(lines, &tokens)) {
    ctx.Fail(Location::Line(lines.line()), "unexpected data after the last face");
  }
  return builder.Finish();
}

}  // namespace tippick::mesh_detail
