// The STL reader, ascii and binary (see mesh_text.h for the rules every reader keeps).

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "geometry/mesh_text.h"

namespace tippick::mesh_detail {
namespace {

constexpr std::size_t kStlHeaderBytes = 80;
constexpr std::size_t kStlBinaryPrefix = 84;
constexpr std::size_t kStlTriangleBytes = 50;

std::uint32_t LoadLittleEndian32(const char* data) {
  const auto* b = reinterpret_cast<const unsigned char*>(data);
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
         static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
}

float LoadLittleEndianFloat(const char* data) {
  const std::uint32_t bits = LoadLittleEndian32(data);
  float value = 0.0f;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// Turns a triangle soup with repeated positions (STL) into shared vertices, so that
// neighbouring triangles share indices; vertices keep their order of first appearance.
class VertexWelder {
 public:
  explicit VertexWelder(MeshBuilder& builder, std::size_t expected_vertices) : builder_(builder) {
    index_.reserve(expected_vertices);
  }

  std::uint32_t Add(const Vec3& p, Location where) {
    // +0.0 turns -0.0 into 0.0 so the two weld together.
    const Key key{Bits(p.x() + 0.0), Bits(p.y() + 0.0), Bits(p.z() + 0.0)};
    const auto found = index_.find(key);
    if (found != index_.end()) return found->second;
    builder_.AddVertex(p, where);
    const auto index = static_cast<std::uint32_t>(builder_.vertex_count() - 1);
    index_.emplace(key, index);
    return index;
  }

 private:
  using Key = std::array<std::uint64_t, 3>;
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const std::uint64_t part : key) {
        h ^= part + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      }
      return static_cast<std::size_t>(h);
    }
  };

  static std::uint64_t Bits(double value) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    return bits;
  }

  MeshBuilder& builder_;
  std::unordered_map<Key, std::uint32_t, KeyHash> index_;
};

TriangleMesh ParseBinaryStl(std::string_view bytes, const Context& ctx) {
  const std::uint64_t count = LoadLittleEndian32(bytes.data() + kStlHeaderBytes);
  RequireCountWithin(ctx, Location::Offset(kStlHeaderBytes), count, ctx.limits().max_faces,
                     "triangles");
  MeshBuilder builder(ctx);
  builder.Reserve(3 * count, count);
  VertexWelder welder(builder, std::min<std::size_t>(3 * count, ctx.limits().max_vertices));
  std::vector<std::uint32_t> corners(3);
  for (std::uint64_t i = 0; i < count; ++i) {
    // Each record: normal (ignored, often junk), three corners, attribute (ignored).
    const std::size_t record = kStlBinaryPrefix + kStlTriangleBytes * i;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t offset = record + 12 + 12 * k;
      Vec3 p;
      for (int axis = 0; axis < 3; ++axis) {
        p[axis] = LoadLittleEndianFloat(bytes.data() + offset + 4 * axis);
      }
      corners[k] = welder.Add(p, Location::Offset(offset));
    }
    builder.AddFace(corners, Location::Offset(record));
  }
  return builder.Finish();
}

// Consumes the next token and checks it is the keyword expected there.
void ExpectKeyword(const Context& ctx, TokenStream& tokens, std::string_view keyword) {
  std::string_view token;
  if (!tokens.Next(&token)) {
    ctx.Fail(Location::Line(tokens.line()), "file ends where " + Quote(keyword) + " was expected");
  }
  if (!EqualsIgnoreCase(token, keyword)) {
    ctx.Fail(Location::Line(tokens.line()),
             "expected " + Quote(keyword) + ", found " + Quote(token));
  }
}

double NextStlNumber(const Context& ctx, TokenStream& tokens, const char* what) {
  std::string_view token;
  if (!tokens.Next(&token)) ctx.Fail(Location::Line(tokens.line()), "file ends inside a facet");
  return RequireDouble(ctx, Location::Line(tokens.line()), token, what);
}

TriangleMesh ParseAsciiStl(std::string_view bytes, const Context& ctx) {
  TokenStream tokens(bytes);
  MeshBuilder builder(ctx);
  // An ascii facet takes well over 100 bytes; this bounds the welder's table.
  VertexWelder welder(builder, std::min<std::size_t>(bytes.size() / 32, ctx.limits().max_vertices));
  std::vector<std::uint32_t> corners;
  std::string_view token;
  // A file may hold several solids one after the other.
  while (tokens.Next(&token)) {
    if (!EqualsIgnoreCase(token, "solid")) {
      ctx.Fail(Location::Line(tokens.line()), "expected 'solid', found " + Quote(token));
    }
    tokens.SkipRestOfLine();  // the solid's name
    while (true) {
      if (!tokens.Next(&token)) {
        ctx.Fail(Location::Line(tokens.line()), "file ends before 'endsolid'");
      }
      if (EqualsIgnoreCase(token, "endsolid")) {
        tokens.SkipRestOfLine();
        break;
      }
      if (!EqualsIgnoreCase(token, "facet")) {
        ctx.Fail(Location::Line(tokens.line()),
                 "expected 'facet' or 'endsolid', found " + Quote(token));
      }
      const Location facet_where = Location::Line(tokens.line());
      ExpectKeyword(ctx, tokens, "normal");
      for (int axis = 0; axis < 3; ++axis) NextStlNumber(ctx, tokens, "a normal component");
      ExpectKeyword(ctx, tokens, "outer");
      ExpectKeyword(ctx, tokens, "loop");
      corners.clear();
      while (true) {
        if (!tokens.Next(&token)) {
          ctx.Fail(Location::Line(tokens.line()), "file ends inside a facet");
        }
        if (EqualsIgnoreCase(token, "endloop")) break;
        if (!EqualsIgnoreCase(token, "vertex")) {
          ctx.Fail(Location::Line(tokens.line()),
                   "expected 'vertex' or 'endloop', found " + Quote(token));
        }
        const Location where = Location::Line(tokens.line());
        if (corners.size() == 3) ctx.Fail(where, "facet has more than 3 vertices");
        Vec3 p;
        for (int axis = 0; axis < 3; ++axis) p[axis] = NextStlNumber(ctx, tokens, "a coordinate");
        corners.push_back(welder.Add(p, where));
      }
      if (corners.size() != 3) {
        ctx.Fail(facet_where,
                 "facet has " + std::to_string(corners.size()) + " vertices, expected 3");
      }
      ExpectKeyword(ctx, tokens, "endfacet");
      builder.AddFace(corners, facet_where);
    }
  }
  return builder.Finish();
}

}  // namespace

// Binary when the size matches the count in the header exactly (even if the header
// starts with "solid", as some exporters write); ascii when it reads as text.
TriangleMesh ParseStl(std::string_view bytes, const Context& ctx) {
  std::string_view start = StripByteOrderMark(bytes.substr(0, 512));
  while (!start.empty() && (IsBlank(start.front()) || start.front() == '\n')) {
    start.remove_prefix(1);
  }
  const bool says_solid = start.size() >= 5 && EqualsIgnoreCase(start.substr(0, 5), "solid");
  const bool has_nul = bytes.find('\0') != std::string_view::npos;
  if (bytes.size() >= kStlBinaryPrefix) {
    const std::uint64_t count = LoadLittleEndian32(bytes.data() + kStlHeaderBytes);
    const std::uint64_t expected = kStlBinaryPrefix + kStlTriangleBytes * count;
    if (expected == bytes.size()) return ParseBinaryStl(bytes, ctx);
    if (!says_solid || has_nul) {
      ctx.Fail(Location::Offset(kStlHeaderBytes),
               "binary STL declares " + std::to_string(count) + " triangles, which take " +
                   std::to_string(expected) + " bytes, but the file has " +
                   std::to_string(bytes.size()));
    }
  } else if (!says_solid || has_nul) {
    ctx.Fail(Location{}, "too short for binary STL (" + std::to_string(bytes.size()) +
                             " bytes) and not ascii STL");
  }
  return ParseAsciiStl(StripByteOrderMark(bytes), ctx);
}

}  // namespace tippick::mesh_detail
