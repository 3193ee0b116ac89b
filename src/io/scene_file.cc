#include "tippick/io/scene_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include "geometry/input_file.h"
#include "io/yaml_field.h"
#include "planning/start_edges.h"
#include "tippick/errors.h"
#include "tippick/io/input_limits.h"

namespace tippick {
namespace {

namespace lim = input_limits;

// A scene is a few obstacles; anything much bigger is not one.
constexpr std::uintmax_t kMaxSceneBytes = 4u << 20;
constexpr std::size_t kMaxNameLength = 200;

using Field = io::YamlField;

// A coordinate within the tabletop (input_limits.h), m.
double Coordinate(const Field& field) {
  const double value = field.Number();
  if (!(std::abs(value) <= lim::kMaxSceneCoordinate)) {
    std::ostringstream msg;
    msg << "|" << field.node().Scalar() << "| is more than " << lim::kMaxSceneCoordinate
        << " m (a scene is a tabletop; docs/spec/object-format.md)";
    field.Fail(msg.str());
  }
  return value;
}

std::vector<Vec2> ReadVertices(const Field& field) {
  if (!field.node().IsSequence()) field.Fail("expected a list of [x, y] vertices");
  if (field.node().size() > lim::kMaxObstacleVertices) {
    field.Fail(std::to_string(field.node().size()) + " vertices; an obstacle has at most " +
               std::to_string(lim::kMaxObstacleVertices) + " (the planners test every edge; simplify it)");
  }
  std::vector<Vec2> vertices;
  for (std::size_t i = 0; i < field.node().size(); ++i) {
    const Field item = field.Item(i);
    if (!item.node().IsSequence() || item.node().size() != 2) item.Fail("expected [x, y] in metres");
    vertices.emplace_back(Coordinate(item.Item(0)), Coordinate(item.Item(1)));
  }
  return vertices;
}

// Names go into one-line messages, so they must be printable (Text) and short.
std::string ReadName(const Field& field) {
  const std::string name = field.Text();
  if (name.empty()) field.Fail("must not be empty");
  if (name.size() > kMaxNameLength) field.Fail("longer than 200 characters");
  return name;  // Text(): valid UTF-8 without control characters
}

Obstacle ReadObstacle(const Field& field, const std::string& default_name) {
  if (!field.node().IsMap()) field.Fail("expected a mapping with name and polygon");
  field.OnlyKeys({"name", "polygon"});
  const std::string name = field.Has("name") ? ReadName(field.Child("name")) : default_name;
  const Field polygon_field = field.Required("polygon");
  std::vector<Vec2> vertices = ReadVertices(polygon_field);
  std::optional<Polygon> polygon;
  try {
    polygon.emplace(std::move(vertices));
  } catch (const InputError& e) {
    polygon_field.Fail("obstacle '" + name + "': " + e.what());
  }
  double top = polygon->vertex(0).y();
  for (const Vec2& v : polygon->vertices()) top = std::max(top, v.y());
  if (!(top > 0.0)) {
    std::ostringstream msg;
    msg << "obstacle '" << name << "' lies entirely below the ground (highest y = " << top
        << "); only the part of an obstacle above y = 0 can be touched";
    polygon_field.Fail(msg.str());
  }
  return Obstacle{name, std::move(*polygon)};
}

Scene ParseScene(const std::string& text, const std::string& name) {
  const Field top(name, io::ParseYamlText(text, name), "");
  if (!top.node().IsMap()) top.Fail("a scene file must be a mapping (start_x, obstacles)");
  top.OnlyKeys({"start_x", "obstacles"});

  Scene scene;
  if (top.Has("start_x")) scene.start_x = Coordinate(top.Child("start_x"));
  if (!top.Has("obstacles")) return scene;
  const Field obstacles = top.Child("obstacles");
  if (obstacles.node().IsNull()) return scene;
  if (!obstacles.node().IsSequence()) obstacles.Fail("expected a list of obstacles");
  if (obstacles.node().size() > lim::kMaxObstacles) {
    obstacles.Fail("more than " + std::to_string(lim::kMaxObstacles) + " obstacles");
  }
  std::set<std::string> names;
  std::size_t vertices = 0;
  for (std::size_t i = 0; i < obstacles.node().size(); ++i) {
    const Field item = obstacles.Item(i);
    Obstacle obstacle = ReadObstacle(item, "obstacles[" + std::to_string(i) + "]");
    vertices += static_cast<std::size_t>(obstacle.polygon.size());
    if (vertices > lim::kMaxSceneVertices) {
      item.Fail("the obstacles have more than " + std::to_string(lim::kMaxSceneVertices) +
                " vertices together (the planners test every edge)");
    }
    if (!names.insert(obstacle.name).second) {
      item.Child("name").Fail("obstacle name '" + obstacle.name + "' is used twice");
    }
    scene.obstacles.push_back(std::move(obstacle));
  }
  return scene;
}

}  // namespace

Scene ParseSceneYaml(const std::string& text, const std::string& name) {
  return io::GuardedParse(name, "scene file", [&] { return ParseScene(text, name); });
}

void CheckSceneStart(const PlanningProblem& problem, const std::string& scene_path) {
  if (problem.scene.obstacles.empty()) return;
  try {
    quasistatic::StartEdges(problem, CollisionWorld(problem.scene));
  } catch (const InputError& e) {
    std::string what = e.what();
    if (what.rfind("scene: ", 0) == 0) what = "obstacles: " + what.substr(7);
    throw InputError(e.kind(), scene_path + ": " + what);
  }
}

Scene ReadSceneFile(const std::string& path) {
  return ParseSceneYaml(ReadInputFile(path, kMaxSceneBytes, "a scene file"), path);
}

}  // namespace tippick
