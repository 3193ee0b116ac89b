// The OBJ reader (see mesh_text.h for the rules every reader keeps).

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/mesh_text.h"

namespace tippick::mesh_detail {
namespace {

// Resolves one "v", "v/t", "v/t/n" or "v//n" corner to a 0-based vertex index.
std::uint32_t ResolveObjCorner(const Context& ctx, Location where, std::string_view token,
                               std::size_t vertex_count) {
  std::string_view parts[3];
  std::size_t part_count = 0;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = token.find('/', start);
    if (part_count == 3) ctx.Fail(where, "malformed face corner " + Quote(token));
    parts[part_count++] =
        token.substr(start, slash == std::string_view::npos ? token.npos : slash - start);
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  // Texture and normal indices are not used, but must be well-formed when present.
  for (std::size_t i = 1; i < part_count; ++i) {
    if (parts[i].empty() && i == 1 && part_count == 3) continue;  // "v//n"
    if (RequireInt(ctx, where, parts[i], "a texture or normal index") == 0) {
      ctx.Fail(where, "index 0 in face corner " + Quote(token) + " (OBJ counts from 1)");
    }
  }
  const std::int64_t index = RequireInt(ctx, where, parts[0], "a vertex index");
  const auto count = static_cast<std::int64_t>(vertex_count);
  // Positive indices count from 1; negative ones back from the last vertex so far.
  std::int64_t resolved = -1;
  if (index > 0 && index <= count) resolved = index - 1;
  if (index < 0 && index >= -count) resolved = count + index;
  if (resolved < 0) {
    if (index == 0) ctx.Fail(where, "vertex index 0 is invalid (OBJ counts from 1)");
    ctx.Fail(where, "vertex index " + std::to_string(index) + " out of range (" +
                        std::to_string(vertex_count) + " vertices so far)");
  }
  return static_cast<std::uint32_t>(resolved);
}

bool IsIgnoredObjStatement(std::string_view keyword) {
  // Texture coordinates, normals, grouping, materials, display attributes, and the
  // point and line elements carry nothing a solid outline needs.
  static constexpr std::string_view kIgnored[] = {
      "vt",     "vn",       "vp",       "o",          "g",        "s",      "usemtl",
      "mtllib", "l",        "p",        "mg",         "usemap",   "maplib", "lod",
      "bevel",  "c_interp", "d_interp", "shadow_obj", "trace_obj"};
  return std::find(std::begin(kIgnored), std::end(kIgnored), keyword) != std::end(kIgnored);
}

bool IsFreeFormObjStatement(std::string_view keyword) {
  static constexpr std::string_view kFreeForm[] = {
      "cstype", "deg",  "bmat", "step", "curv", "curv2", "surf",  "parm",
      "trim",   "hole", "scrv", "sp",   "end",  "con",   "ctech", "stech"};
  return std::find(std::begin(kFreeForm), std::end(kFreeForm), keyword) != std::end(kFreeForm);
}

}  // namespace

TriangleMesh ParseObj(std::string_view bytes, const Context& ctx) {
  LineCursor lines(bytes);
  MeshBuilder builder(ctx);
  std::vector<std::uint32_t> corners;
  LineTokens tokens;
  while (NextContentLine(lines, &tokens)) {
    const Location where = Location::Line(lines.line());
    std::string_view keyword;
    tokens.Next(&keyword);
    if (keyword == "v") {
      builder.AddVertex(ReadCoordinates(ctx, where, tokens), where);
      // An optional w, or r g b of the common vertex-colour extension.
      std::string_view token;
      int extras = 0;
      while (tokens.Next(&token)) {
        if (++extras > 4) ctx.Fail(where, "too many values on a vertex line");
        RequireDouble(ctx, where, token, "a number");
      }
    } else if (keyword == "f") {
      corners.clear();
      std::string_view token;
      while (tokens.Next(&token)) {
        if (corners.size() >= ctx.limits().max_face_corners) {
          builder.CheckCorners(corners.size() + 1, where);
        }
        corners.push_back(ResolveObjCorner(ctx, where, token, builder.vertex_count()));
      }
      builder.AddFace(corners, where);
    } else if (IsFreeFormObjStatement(keyword)) {
      ctx.Fail(where, "free-form geometry (" + Quote(keyword) + ") is not supported");
    } else if (!IsIgnoredObjStatement(keyword)) {
      ctx.Fail(where, "unknown OBJ statement " + Quote(keyword));
    }
  }
  return builder.Finish();
}

}  // namespace tippick::mesh_detail
