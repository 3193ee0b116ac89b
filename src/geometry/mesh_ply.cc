// The PLY reader, ascii and binary (see mesh_text.h for the rules every reader keeps).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "geometry/mesh_text.h"

namespace tippick::mesh_detail {
namespace {

// A PLY header longer than this is not a mesh header but an attack or a broken file.
constexpr std::size_t kMaxPlyHeaderBytes = 1 << 20;
constexpr std::size_t kMaxPlyElements = 1000;
constexpr std::size_t kMaxPlyPropertiesPerElement = 1000;

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyType> PlyTypeFromName(std::string_view name) {
  static constexpr std::pair<std::string_view, PlyType> kNames[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [type_name, type] : kNames) {
    if (name == type_name) return type;
  }
  return std::nullopt;
}

std::size_t PlyTypeSize(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 8;
}

bool IsIntegerType(PlyType type) { return type != PlyType::kFloat32 && type != PlyType::kFloat64; }

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // lists only
  PlyType value_type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;  // of the "element" line, for messages
  std::vector<PlyProperty> properties;
};

// What the body reader needs to know about the header.
struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // first byte after "end_header\n"
  std::size_t body_line = 0;    // line number of that byte in an ascii file
  std::size_t vertex_element = 0;
  std::size_t face_element = 0;
  std::size_t x = 0, y = 0, z = 0;  // property indices in the vertex element
  std::size_t corners = 0;          // property index of the face's index list
};

PlyType RequirePlyType(const Context& ctx, Location where, std::string_view name) {
  const std::optional<PlyType> type = PlyTypeFromName(name);
  if (!type) ctx.Fail(where, "unknown PLY type " + Quote(name));
  return *type;
}

// Finds the vertex and face elements and the properties the reader uses.
void ResolvePlyRoles(const Context& ctx, PlyHeader& header) {
  bool have_vertex = false, have_face = false;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const PlyElement& element = header.elements[e];
    const Location where = Location::Line(element.line);
    if (element.name == "vertex") {
      if (have_vertex) ctx.Fail(where, "second 'vertex' element");
      have_vertex = true;
      header.vertex_element = e;
      RequireCountWithin(ctx, where, element.count, ctx.limits().max_vertices, "vertices");
      bool found[3] = {false, false, false};
      std::size_t* slots[3] = {&header.x, &header.y, &header.z};
      static constexpr const char* kAxes[3] = {"x", "y", "z"};
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        for (int axis = 0; axis < 3; ++axis) {
          if (element.properties[p].name != kAxes[axis]) continue;
          if (found[axis])
            ctx.Fail(where, std::string("vertex property '") + kAxes[axis] + "' twice");
          if (element.properties[p].is_list) {
            ctx.Fail(where, std::string("vertex property '") + kAxes[axis] + "' is a list");
          }
          found[axis] = true;
          *slots[axis] = p;
        }
      }
      for (int axis = 0; axis < 3; ++axis) {
        if (!found[axis]) {
          ctx.Fail(where, std::string("vertex element lacks property '") + kAxes[axis] + "'");
        }
      }
    } else if (element.name == "face") {
      if (have_face) ctx.Fail(where, "second 'face' element");
      have_face = true;
      header.face_element = e;
      RequireCountWithin(ctx, where, element.count, ctx.limits().max_faces, "faces");
      bool found = false;
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (property.name != "vertex_indices" && property.name != "vertex_index") continue;
        if (found) ctx.Fail(where, "face element has two vertex index lists");
        if (!property.is_list)
          ctx.Fail(where, "face property " + Quote(property.name) + " is not a list");
        if (!IsIntegerType(property.value_type)) {
          ctx.Fail(where, "face vertex indices must have an integer type");
        }
        found = true;
        header.corners = p;
      }
      if (!found) ctx.Fail(where, "face element lacks the 'vertex_indices' list");
    }
  }
  if (!have_vertex) ctx.Fail(Location{}, "PLY file has no 'vertex' element");
  if (!have_face) ctx.Fail(Location{}, "PLY file has no 'face' element");
}

PlyHeader ParsePlyHeader(std::string_view bytes, const Context& ctx) {
  PlyHeader header;
  LineCursor lines(bytes.substr(0, kMaxPlyHeaderBytes));
  std::string_view line;
  if (!lines.Next(&line) || line.substr(0, 3) != "ply" || !LineTokens(line.substr(3)).Empty()) {
    ctx.Fail(Location::Line(1), "expected 'ply' on the first line");
  }
  bool have_format = false;
  while (true) {
    if (!lines.Next(&line)) {
      ctx.Fail(Location::Line(lines.line()), lines.pos() >= kMaxPlyHeaderBytes
                                                 ? "PLY header longer than 1 MiB"
                                                 : "file ends before 'end_header'");
    }
    const Location where = Location::Line(lines.line());
    if (lines.pos() >= kMaxPlyHeaderBytes && bytes.size() > kMaxPlyHeaderBytes) {
      ctx.Fail(where, "PLY header longer than 1 MiB");
    }
    LineTokens tokens(line);
    std::string_view keyword;
    if (!tokens.Next(&keyword)) ctx.Fail(where, "empty line in the PLY header");
    if (keyword == "comment" || keyword == "obj_info") continue;
    std::vector<std::string_view> args;
    std::string_view token;
    while (tokens.Next(&token)) {
      if (args.size() == 5) ctx.Fail(where, "too many words on a header line");
      args.push_back(token);
    }
    if (keyword == "end_header") {
      if (!args.empty()) ctx.Fail(where, "unexpected " + Quote(args[0]) + " after 'end_header'");
      break;
    }
    if (keyword == "format") {
      if (have_format) ctx.Fail(where, "second 'format' line");
      if (args.size() != 2) ctx.Fail(where, "expected 'format <type> 1.0'");
      if (args[0] == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (args[0] == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else if (args[0] == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBigEndian;
      } else {
        ctx.Fail(where, "unknown PLY format " + Quote(args[0]));
      }
      if (args[1] != "1.0") ctx.Fail(where, "unsupported PLY version " + Quote(args[1]));
      have_format = true;
    } else if (keyword == "element") {
      if (args.size() != 2) ctx.Fail(where, "expected 'element <name> <count>'");
      if (header.elements.size() == kMaxPlyElements) ctx.Fail(where, "too many PLY elements");
      PlyElement element;
      element.name = std::string(args[0]);
      element.count = RequireCount(ctx, where, args[1], "element count");
      element.line = lines.line();
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) ctx.Fail(where, "'property' before any 'element'");
      PlyElement& element = header.elements.back();
      if (element.properties.size() == kMaxPlyPropertiesPerElement) {
        ctx.Fail(where, "too many properties in element " + Quote(element.name));
      }
      PlyProperty property;
      if (!args.empty() && args[0] == "list") {
        if (args.size() != 4)
          ctx.Fail(where, "expected 'property list <count type> <type> <name>'");
        property.is_list = true;
        property.count_type = RequirePlyType(ctx, where, args[1]);
        if (!IsIntegerType(property.count_type)) {
          ctx.Fail(where, "list count type " + Quote(args[1]) + " is not an integer type");
        }
        property.value_type = RequirePlyType(ctx, where, args[2]);
        property.name = std::string(args[3]);
      } else {
        if (args.size() != 2) ctx.Fail(where, "expected 'property <type> <name>'");
        property.value_type = RequirePlyType(ctx, where, args[0]);
        property.name = std::string(args[1]);
      }
      element.properties.push_back(std::move(property));
    } else {
      ctx.Fail(where, "unknown PLY header line " + Quote(keyword));
    }
  }
  if (!have_format) ctx.Fail(Location{}, "PLY header has no 'format' line");
  header.body_offset = lines.pos();
  header.body_line = lines.line() + 1;
  ResolvePlyRoles(ctx, header);
  return header;
}

// Reads scalars of a binary PLY body, each read checked against the end of the data.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view bytes, std::size_t pos, bool big_endian, const Context& ctx)
      : bytes_(bytes), pos_(pos), swap_(big_endian != HostIsBigEndian()), ctx_(ctx) {}

  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

  void Skip(std::uint64_t count, PlyType type) {
    const std::size_t size = PlyTypeSize(type);
    if (count > remaining() / size) {
      ctx_.Fail(Location::Offset(pos_),
                "data ends inside a list of " + std::to_string(count) + " values");
    }
    pos_ += static_cast<std::size_t>(count) * size;
  }

  double ReadFloating(PlyType type) {
    const std::size_t size = PlyTypeSize(type);
    unsigned char raw[8];
    Load(raw, size);
    switch (type) {
      case PlyType::kInt8:
        return static_cast<std::int8_t>(raw[0]);
      case PlyType::kUint8:
        return raw[0];
      case PlyType::kInt16:
        return As<std::int16_t>(raw);
      case PlyType::kUint16:
        return As<std::uint16_t>(raw);
      case PlyType::kInt32:
        return As<std::int32_t>(raw);
      case PlyType::kUint32:
        return As<std::uint32_t>(raw);
      case PlyType::kFloat32:
        return As<float>(raw);
      case PlyType::kFloat64:
        return As<double>(raw);
    }
    return 0.0;
  }

  // Integer types only (checked in the header); every value fits in an int64.
  std::int64_t ReadInteger(PlyType type) { return static_cast<std::int64_t>(ReadFloating(type)); }

 private:
  void Load(unsigned char* raw, std::size_t size) {
    if (size > remaining()) {
      ctx_.Fail(Location::Offset(pos_), "data ends inside an element");
    }
    std::memcpy(raw, bytes_.data() + pos_, size);
    pos_ += size;
    if (swap_) std::reverse(raw, raw + size);
  }

  static bool HostIsBigEndian() {
    const std::uint16_t probe = 1;
    unsigned char first = 0;
    std::memcpy(&first, &probe, 1);
    return first == 0;
  }

  template <typename T>
  static T As(const unsigned char* raw) {
    T value;
    std::memcpy(&value, raw, sizeof value);
    return value;
  }

  std::string_view bytes_;
  std::size_t pos_;
  bool swap_;  // file and host byte order differ
  const Context& ctx_;
};

// Reads ascii PLY values as whole tokens of the declared type.
class AsciiCursor {
 public:
  AsciiCursor(std::string_view body, std::size_t first_line, const Context& ctx)
      : tokens_(body, first_line), ctx_(ctx) {}

  Location where() const { return Location::Line(tokens_.line()); }

  double ReadFloating(PlyType type) {
    const std::string_view token = NextToken();
    if (IsIntegerType(type)) return static_cast<double>(ReadIntegerToken(token, type));
    const double value = RequireDouble(ctx_, where(), token, "a number");
    if (type == PlyType::kFloat32 && std::isfinite(value) &&
        std::abs(value) > std::numeric_limits<float>::max()) {
      ctx_.Fail(where(), "value " + Quote(token) + " is out of range for 'float'");
    }
    return value;
  }

  std::int64_t ReadInteger(PlyType type) { return ReadIntegerToken(NextToken(), type); }

  void Skip(std::uint64_t count, PlyType type) {
    // Bounded by the input: each value consumes a token or ends in an error.
    for (std::uint64_t i = 0; i < count; ++i) ReadFloating(type);
  }

  bool AtEnd() const {
    TokenStream copy = tokens_;
    std::string_view token;
    return !copy.Next(&token);
  }

  // Line of the next token, for messages about the item that starts there.
  Location NextWhere() const {
    TokenStream copy = tokens_;
    std::string_view token;
    copy.Next(&token);
    return Location::Line(copy.line());
  }

  std::size_t remaining() const { return tokens_.remaining(); }

 private:
  std::string_view NextToken() {
    std::string_view token;
    if (!tokens_.Next(&token)) ctx_.Fail(where(), "file ends inside an element");
    return token;
  }

  std::int64_t ReadIntegerToken(std::string_view token, PlyType type) {
    const std::int64_t value = RequireInt(ctx_, where(), token, "an integer");
    std::int64_t low = 0, high = 0;
    switch (type) {
      case PlyType::kInt8:
        low = INT8_MIN;
        high = INT8_MAX;
        break;
      case PlyType::kUint8:
        high = UINT8_MAX;
        break;
      case PlyType::kInt16:
        low = INT16_MIN;
        high = INT16_MAX;
        break;
      case PlyType::kUint16:
        high = UINT16_MAX;
        break;
      case PlyType::kInt32:
        low = INT32_MIN;
        high = INT32_MAX;
        break;
      case PlyType::kUint32:
        high = UINT32_MAX;
        break;
      case PlyType::kFloat32:
      case PlyType::kFloat64:
        return value;
    }
    if (value < low || value > high) {
      ctx_.Fail(where(), "value " + Quote(token) + " is out of range for its type");
    }
    return value;
  }

  TokenStream tokens_;
  const Context& ctx_;
};

// Reads every element in order; Cursor is BinaryCursor or AsciiCursor.
template <typename Cursor, typename WhereFn>
void ReadPlyBody(const Context& ctx, const PlyHeader& header, Cursor& cursor, WhereFn where,
                 MeshBuilder& builder) {
  const std::uint64_t vertex_count = header.elements[header.vertex_element].count;
  std::vector<std::uint32_t> corners;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const PlyElement& element = header.elements[e];
    // An element without properties occupies no data, however large its count.
    if (element.properties.empty()) continue;
    const bool is_vertex = e == header.vertex_element;
    const bool is_face = e == header.face_element;
    for (std::uint64_t item = 0; item < element.count; ++item) {
      const Location item_where = where(cursor);
      Vec3 p = Vec3::Zero();
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const PlyProperty& property = element.properties[k];
        if (!property.is_list) {
          if (is_vertex && (k == header.x || k == header.y || k == header.z)) {
            const int axis = k == header.x ? 0 : (k == header.y ? 1 : 2);
            p[axis] = cursor.ReadFloating(property.value_type);
          } else {
            cursor.Skip(1, property.value_type);
          }
          continue;
        }
        const Location list_where = where(cursor);
        const std::int64_t n = cursor.ReadInteger(property.count_type);
        if (n < 0) ctx.Fail(list_where, "negative list length " + std::to_string(n));
        if (!(is_face && k == header.corners)) {
          cursor.Skip(static_cast<std::uint64_t>(n), property.value_type);
          continue;
        }
        builder.CheckCorners(static_cast<std::uint64_t>(n), list_where);
        corners.clear();
        for (std::int64_t c = 0; c < n; ++c) {
          const Location index_where = where(cursor);
          const std::int64_t index = cursor.ReadInteger(property.value_type);
          if (index < 0 || static_cast<std::uint64_t>(index) >= vertex_count) {
            ctx.Fail(index_where, "vertex index " + std::to_string(index) + " out of range [0, " +
                                      std::to_string(vertex_count) + ")");
          }
          corners.push_back(static_cast<std::uint32_t>(index));
        }
      }
      if (is_vertex) builder.AddVertex(p, item_where);
      if (is_face) builder.AddFace(corners, item_where);
    }
  }
}

}  // namespace

TriangleMesh ParsePly(std::string_view bytes, const Context& ctx) {
  const PlyHeader header = ParsePlyHeader(bytes, ctx);
  const std::size_t body_bytes = bytes.size() - header.body_offset;
  // Check every declared count against the smallest size its items can take, before
  // anything is reserved: a binary item takes at least its fixed-size fields, an ascii
  // one at least one token of 2 bytes (digit and separator) per property; the last
  // token may lack its separator.
  std::uint64_t available = header.format == PlyFormat::kAscii ? body_bytes + 1 : body_bytes;
  for (const PlyElement& element : header.elements) {
    std::uint64_t min_size = 0;
    for (const PlyProperty& property : element.properties) {
      min_size += header.format == PlyFormat::kAscii
                      ? 2
                      : PlyTypeSize(property.is_list ? property.count_type : property.value_type);
    }
    RequireBytesFor(ctx, Location::Line(element.line), element.count, min_size, available,
                    ("items of element '" + element.name + "'").c_str());
    available -= element.count * min_size;
  }
  MeshBuilder builder(ctx);
  builder.Reserve(header.elements[header.vertex_element].count,
                  header.elements[header.face_element].count);
  const std::string_view body = bytes.substr(header.body_offset);
  if (header.format == PlyFormat::kAscii) {
    AsciiCursor cursor(body, header.body_line, ctx);
    ReadPlyBody(
        ctx, header, cursor, [](const AsciiCursor& c) { return c.NextWhere(); }, builder);
    if (!cursor.AtEnd()) ctx.Fail(cursor.NextWhere(), "unexpected data after the last element");
  } else {
    BinaryCursor cursor(bytes, header.body_offset, header.format == PlyFormat::kBinaryBigEndian,
                        ctx);
    ReadPlyBody(
        ctx, header, cursor, [](const BinaryCursor& c) { return Location::Offset(c.pos()); },
        builder);
    if (cursor.remaining() != 0) {
      ctx.Fail(Location::Offset(cursor.pos()),
               std::to_string(cursor.remaining()) + " bytes of data after the last element");
    }
  }
  return builder.Finish();
}

}  // namespace tippick::mesh_detail
