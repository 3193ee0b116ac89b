// Mesh files: reading one whole under the size limit, and handing its bytes to the
// reader of its format (mesh_off.cc, mesh_obj.cc, mesh_stl.cc, mesh_ply.cc). The rules
// every reader keeps on untrusted input are in mesh_text.h.

#include <cctype>
#include <cstdint>
#include <exception>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/input_file.h"
#include "geometry/mesh_text.h"
#include "tippick/errors.h"
#include "tippick/geometry/mesh.h"

namespace tippick {

using mesh_detail::Context;
using mesh_detail::Location;
using mesh_detail::Quote;
using mesh_detail::StripByteOrderMark;

namespace {

const char* FormatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::kOff:
      return "OFF";
    case MeshFormat::kObj:
      return "OBJ";
    case MeshFormat::kStl:
      return "STL";
    case MeshFormat::kPly:
      return "PLY";
  }
  return "mesh";
}

}  // namespace

MeshFormat MeshFormatFromPath(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = file.find_last_of('.');
  if (dot == std::string::npos || dot + 1 == file.size()) {
    ThrowInvalidData(path + ": mesh file has no extension (expected .off, .obj, .stl or .ply)");
  }
  std::string extension = file.substr(dot + 1);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == "off") return MeshFormat::kOff;
  if (extension == "obj") return MeshFormat::kObj;
  if (extension == "stl") return MeshFormat::kStl;
  if (extension == "ply") return MeshFormat::kPly;
  ThrowInvalidData(path + ": unknown mesh extension " + Quote("." + extension) +
                   " (expected .off, .obj, .stl or .ply)");
}

TriangleMesh ParseMesh(std::string_view bytes, MeshFormat format, const std::string& name,
                       const MeshLimits& limits) {
  try {
    const Context ctx(name, limits);
    if (bytes.size() > limits.max_file_bytes) {
      ctx.Fail(Location{}, "file is " + std::to_string(bytes.size()) +
                               " bytes, more than the limit of " +
                               std::to_string(limits.max_file_bytes));
    }
    if (bytes.empty()) ctx.Fail(Location{}, std::string("empty ") + FormatName(format) + " file");
    if (format == MeshFormat::kOff || format == MeshFormat::kObj) bytes = StripByteOrderMark(bytes);
    switch (format) {
      case MeshFormat::kOff:
        return mesh_detail::ParseOff(bytes, ctx);
      case MeshFormat::kObj:
        return mesh_detail::ParseObj(bytes, ctx);
      case MeshFormat::kStl:
        return mesh_detail::ParseStl(bytes, ctx);
      case MeshFormat::kPly:
        return mesh_detail::ParsePly(bytes, ctx);
    }
    ctx.Fail(Location{}, "unknown mesh format");
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    ThrowInvalidData(name + ": out of memory while reading the mesh");
  } catch (const std::exception& e) {
    ThrowInvalidData(name + ": cannot read the mesh: " + e.what());
  }
}

TriangleMesh ReadMeshFile(const std::string& path, const MeshLimits& limits) {
  try {
    const MeshFormat format = MeshFormatFromPath(path);
    return ParseMesh(ReadInputFile(path, limits.max_file_bytes, "a mesh file"), format, path, limits);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    ThrowInvalidData(path + ": out of memory while reading the mesh");
  } catch (const std::exception& e) {
    ThrowUnreadable(path + ": cannot read: " + e.what());
  }
}

}  // namespace tippick
