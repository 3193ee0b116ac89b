#include "tippick/io/object_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "tippick/errors.h"
#include "geometry/input_file.h"
#include "io/yaml_field.h"
#include "tippick/geometry/mesh.h"

namespace tippick {
namespace {

namespace fs = std::filesystem;

// Object and surface files are small; anything bigger is not one of them.
constexpr std::uintmax_t kMaxYamlBytes = 4u << 20;

using Field = io::YamlField;

std::string NormaliseSurfaceName(std::string name) {
  for (char& c : name) c = (c == ' ' || c == '-') ? '_' : static_cast<char>(std::tolower(c));
  return name;
}

std::vector<Vec2> ReadPolygonVertices(const Field& field) {
  if (!field.node().IsSequence()) field.Fail("expected a list of [x, y] vertices");
  if (field.node().size() > 100'000) field.Fail("more than 100000 vertices");
  std::vector<Vec2> vertices;
  for (std::size_t i = 0; i < field.node().size(); ++i) {
    const std::vector<double> xy = field.Item(i).Numbers(2);
    vertices.emplace_back(xy[0], xy[1]);
  }
  return vertices;
}

Vec3 ReadVec3(const Field& field) {
  const std::vector<double> v = field.Numbers(3);
  return Vec3(v[0], v[1], v[2]);
}

double UnitScale(const Field& field) {
  const std::string units = field.Text();
  if (units == "m") return 1.0;
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  field.Fail("unknown units '" + units + "' (use m, cm or mm)");
}

// A mesh shape becomes the outline and CoM of its projection onto the plane of motion.
MeshProjection ReadMeshShape(const Field& shape, const std::string& base_dir, std::string& path) {
  shape.OnlyKeys({"mesh", "units", "plane", "up", "profile"});
  const Field mesh_field = shape.Child("mesh");
  const std::string relative = mesh_field.Text();
  if (relative.empty()) mesh_field.Fail("empty mesh path");
  path = (fs::path(base_dir) / relative).string();

  ProjectionOptions options;
  if (shape.Has("units")) options.scale = UnitScale(shape.Child("units"));
  if (shape.Has("plane")) options.plane_normal = ReadVec3(shape.Child("plane"));
  if (shape.Has("up")) options.up = ReadVec3(shape.Child("up"));
  if (shape.Has("profile")) {
    const Field profile = shape.Child("profile");
    const std::string value = profile.Text();
    if (value == "silhouette") {
      options.profile = ProjectionProfile::kSilhouette;
    } else if (value == "slice") {
      options.profile = ProjectionProfile::kSlice;
    } else {
      profile.Fail("unknown profile '" + value + "' (use silhouette or slice)");
    }
  }
  try {
    return ProjectMesh(ReadMeshFile(path), options);
  } catch (const InputError& e) {
    // Keep the kind (a missing mesh is 66), and say which object asked for it.
    std::ostringstream msg;
    const YAML::Mark mark = mesh_field.node().Mark();
    msg << mesh_field.file() << ": shape.mesh";
    if (mark.line >= 0) msg << " (line " << mark.line + 1 << ")";
    msg << ": " << e.what();
    throw InputError(e.kind(), msg.str());
  }
}

std::string FileStem(const std::string& name) { return fs::path(name).stem().string(); }

}  // namespace

SurfaceTable ReadSurfaceFile(const std::string& path) {
  const YAML::Node root = io::ParseYamlText(ReadInputFile(path, kMaxYamlBytes, "an object or surface file"), path);
  const Field top(path, root, "");
  top.OnlyKeys({"surfaces"});
  const Field surfaces = top.Child("surfaces");
  if (!surfaces.node().IsMap()) surfaces.Fail("expected a mapping of surface names");
  SurfaceTable table;
  for (const auto& entry : surfaces.node()) {
    const std::string name = Field(path, entry.first, "surfaces").Text();
    if (name.empty()) Field(path, entry.first, "surfaces").Fail("a surface name must not be empty");
    const Field surface = surfaces.Child(name);
    surface.OnlyKeys({"mu", "source"});
    if (!surface.Has("mu")) surface.Fail("missing mu");
    const double mu = surface.Child("mu").Number();
    if (mu < 0.0) surface.Child("mu").Fail("friction coefficient must be >= 0");
    table[NormaliseSurfaceName(name)] = mu;
  }
  return table;
}

std::string DataDirectory() {
  if (const char* env = std::getenv("TIPPICK_DATA_DIR"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  if (fs::exists(fs::path(TIPPICK_SOURCE_DATA_DIR) / "surfaces.yaml", ec)) return TIPPICK_SOURCE_DATA_DIR;
  return TIPPICK_INSTALL_DATA_DIR;
}

SurfaceTable BundledSurfaces() {
  const fs::path path = fs::path(DataDirectory()) / "surfaces.yaml";
  std::error_code ec;
  if (!fs::exists(path, ec)) return {};
  return ReadSurfaceFile(path.string());
}

namespace {

ObjectModel ParseObject(const std::string& text, const std::string& name,
                        const std::string& base_dir, const SurfaceTable& surfaces) {
  const Field top(name, io::ParseYamlText(text, name), "");
  if (!top.node().IsMap()) top.Fail("an object file must be a mapping (name, mass, shape, ...)");
  top.OnlyKeys({"name", "mass", "shape", "com", "friction", "rest_edge"});

  if (!top.Has("mass")) top.Fail("missing required field 'mass'");
  const Field mass_field = top.Child("mass");
  const double mass = mass_field.Number();
  if (!(mass > 0.0)) mass_field.Fail("mass must be > 0 kg, got " + mass_field.node().Scalar());

  if (!top.Has("shape")) top.Fail("missing required field 'shape'");
  const Field shape = top.Child("shape");
  if (!shape.node().IsMap()) shape.Fail("expected a mapping with polygon or mesh");
  const bool has_polygon = shape.Has("polygon");
  const bool has_mesh = shape.Has("mesh");
  if (has_polygon == has_mesh) shape.Fail("give exactly one of polygon or mesh");

  std::vector<Vec2> outline;
  Vec2 com = Vec2::Zero();
  ComSource com_source = ComSource::kAreaCentroid;
  bool com_known = false;
  std::string mesh_file;
  Field outline_field = has_polygon ? shape.Child("polygon") : shape.Child("mesh");
  if (has_polygon) {
    shape.OnlyKeys({"polygon"});
    outline = ReadPolygonVertices(outline_field);
  } else {
    const MeshProjection projection = ReadMeshShape(shape, base_dir, mesh_file);
    outline = projection.outline;
    if (projection.closed) {
      com = projection.com;
      com_source = ComSource::kSolidCentroid;
      com_known = true;
    }
  }
  std::optional<Polygon> polygon;
  try {
    polygon.emplace(std::move(outline));
  } catch (const InputError& e) {
    outline_field.Fail(e.what());
  }
  if (!com_known) com = polygon->AreaCentroid();

  if (top.Has("com")) {
    const Field com_field = top.Child("com");
    const std::vector<double> xy = com_field.Numbers(2);
    com = Vec2(xy[0], xy[1]);
    com_source = ComSource::kGiven;
    // A rigid body's centre of mass lies inside its convex hull.
    const Polygon hull(ConvexHull(polygon->vertices()));
    if (!hull.ContainsStrictly(com, 0.0)) com_field.Fail("centre of mass lies outside the object's convex hull");
  }

  ObjectModel model{top.Has("name") ? top.Child("name").Text() : FileStem(name), *polygon, mass, com,
                    com_source, std::nullopt, std::nullopt, std::string(), std::nullopt, mesh_file};

  if (top.Has("friction")) {
    const Field friction = top.Child("friction");
    friction.OnlyKeys({"finger", "ground"});
    if (friction.Has("finger")) {
      const Field finger = friction.Child("finger");
      model.mu_finger = finger.Number();
      if (*model.mu_finger < 0.0) finger.Fail("friction coefficient must be >= 0");
    }
    if (friction.Has("ground")) {
      const Field ground = friction.Child("ground");
      double mu = 0.0;
      if (ground.node().IsScalar() && YAML::convert<double>::decode(ground.node(), mu)) {
        mu = ground.Number();  // rejects nan / inf with the field named
      } else {
        const std::string surface = NormaliseSurfaceName(ground.Text());
        const auto it = surfaces.find(surface);
        if (it == surfaces.end()) {
          std::string known;
          for (const auto& [key, value] : surfaces) known += (known.empty() ? "" : ", ") + key;
          ground.Fail("unknown surface '" + ground.Text() + "' (known: " + known + ")");
        }
        mu = it->second;
        model.ground_surface = surface;
      }
      if (mu < 0.0) ground.Fail("friction coefficient must be >= 0");
      model.mu_ground = mu;
    }
  }

  const std::vector<RestingEdge> resting = StableRestingEdges(model.polygon, model.com);
  if (top.Has("rest_edge")) {
    const Field rest = top.Child("rest_edge");
    const int edge = rest.Integer();
    const bool stable = std::any_of(resting.begin(), resting.end(),
                                    [edge](const RestingEdge& r) { return r.index == edge; });
    if (!stable) {
      std::string known;
      for (const RestingEdge& r : resting) known += (known.empty() ? "" : ", ") + std::to_string(r.index);
      rest.Fail("edge " + std::to_string(edge) + " is not a stable resting edge (stable: " +
                (known.empty() ? std::string("none") : known) + ")");
    }
    model.rest_edge = edge;
  }
  return model;
}

}  // namespace

ObjectModel ParseObjectYaml(const std::string& text, const std::string& name,
                            const std::string& base_dir, const SurfaceTable& surfaces) {
  return io::GuardedParse(name, "object file", [&] { return ParseObject(text, name, base_dir, surfaces); });
}

ObjectModel ReadObjectFile(const std::string& path, const SurfaceTable& surfaces) {
  const std::string text = ReadInputFile(path, kMaxYamlBytes, "an object or surface file");
  const std::string base_dir = fs::path(path).parent_path().string();
  return ParseObjectYaml(text, path, base_dir.empty() ? "." : base_dir, surfaces);
}

}  // namespace tippick
