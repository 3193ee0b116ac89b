// `tippick inspect`: the planar model of an object and its antipodal contact pairs.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "tippick/errors.h"
#include "tippick/io/object_file.h"
#include "tippick/mechanics/antipodal.h"

namespace tippick::cli {
namespace {

struct InspectOptions {
  std::string object_path;
  std::optional<double> delta;
  std::optional<double> mu_finger;
  bool json = false;
};

nlohmann::json ToJson(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }

nlohmann::json ToJson(const std::vector<Vec2>& points) {
  nlohmann::json list = nlohmann::json::array();
  for (const Vec2& p : points) list.push_back(ToJson(p));
  return list;
}

const char* ComSourceName(ComSource source) {
  switch (source) {
    case ComSource::kGiven: return "given";
    case ComSource::kSolidCentroid: return "solid centroid";
    case ComSource::kAreaCentroid: return "area centroid";
  }
  return "?";
}

std::string Format(const char* format, double a, double b) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, format, a, b);
  return buffer;
}

std::string Point(const Vec2& p) { return Format("[%.6f, %.6f]", p.x(), p.y()); }

void RunInspect(const InspectOptions& options) {
  if (options.delta && !(std::isfinite(*options.delta) && *options.delta > 0.0)) {
    ThrowInvalidData("--delta must be a finite distance > 0 m");
  }
  if (options.mu_finger && !(std::isfinite(*options.mu_finger) && *options.mu_finger >= 0.0)) {
    ThrowInvalidData("--mu-finger must be a finite coefficient >= 0");
  }
  const ObjectModel object = ReadObjectFile(options.object_path, BundledSurfaces());
  const double mu_finger = options.mu_finger.value_or(object.mu_finger.value_or(kDefaultFingerFriction));
  const std::vector<Vec2> hull = ConvexHull(object.polygon.vertices());
  const std::vector<RestingEdge> resting = StableRestingEdges(object.polygon, object.com);
  std::vector<AntipodalPair> pairs;
  if (options.delta) pairs = FindAntipodalPairs(object.polygon, *options.delta, mu_finger);

  if (options.json) {
    nlohmann::json out;
    out["name"] = object.name;
    out["mass"] = object.mass;
    out["polygon"] = ToJson(object.polygon.vertices());
    out["hull"] = ToJson(hull);
    out["com"] = ToJson(object.com);
    out["com_source"] = ComSourceName(object.com_source);
    out["area"] = object.polygon.Area();
    out["resting_edges"] = nlohmann::json::array();
    for (const RestingEdge& edge : resting) out["resting_edges"].push_back(edge.index);
    out["mu_finger"] = mu_finger;
    out["mu_ground"] = object.mu_ground ? nlohmann::json(*object.mu_ground) : nlohmann::json();
    out["delta"] = options.delta ? nlohmann::json(*options.delta) : nlohmann::json();
    if (options.delta) {
      out["antipodal_pairs"] = nlohmann::json::array();
      for (const AntipodalPair& pair : pairs) {
        out["antipodal_pairs"].push_back({{"edges", {pair.edge_a, pair.edge_b}},
                                          {"points", {ToJson(pair.point_a), ToJson(pair.point_b)}},
                                          {"margin", pair.margin}});
      }
    } else {
      out["antipodal_pairs"] = nullptr;  // unknown without a finger distance
    }
    std::cout << out.dump(2) << '\n';
    return;
  }

  std::cout << "object: " << object.name << "  (" << options.object_path << ")\n";
  std::printf("mass: %.4f kg\n", object.mass);
  std::cout << "centre of mass: " << Point(object.com) << " m  (" << ComSourceName(object.com_source)
            << ")\n";
  std::printf("polygon: %d vertices, CCW, body frame, m; area %.3f cm^2%s\n", object.polygon.size(),
              object.polygon.Area() * 1e4, object.polygon.IsConvex() ? ", convex" : ", concave");
  for (int i = 0; i < object.polygon.size(); ++i) {
    std::printf("  %3d  %s\n", i, Point(object.polygon.vertex(i)).c_str());
  }
  std::printf("convex hull: %zu vertices\n", hull.size());
  std::cout << "stable resting edges (index = polygon vertex where the hull edge starts):\n";
  if (resting.empty()) std::cout << "  none\n";
  for (const RestingEdge& edge : resting) {
    std::printf("  edge %d: vertices %d -> %d, CoM %.1f mm from the nearer end\n", edge.index,
                edge.index, edge.end_vertex, edge.margin * 1e3);
  }
  std::printf("friction: finger %.3f", mu_finger);
  if (object.mu_ground) {
    std::printf(", ground %.3f%s", *object.mu_ground,
                object.ground_surface.empty() ? "" : (" (" + object.ground_surface + ")").c_str());
  }
  std::printf("\n");
  if (!options.delta) {
    std::cout << "antipodal pairs: give --delta D (finger distance, m) to list them\n";
    return;
  }
  std::printf("antipodal pairs at delta = %.4f m: %zu\n", *options.delta, pairs.size());
  for (const AntipodalPair& pair : pairs) {
    std::printf("  edges %d and %d: %s %s, margin %.1f deg\n", pair.edge_a, pair.edge_b,
                Point(pair.point_a).c_str(), Point(pair.point_b).c_str(), pair.margin * 180.0 / M_PI);
  }
}

}  // namespace

void RegisterInspect(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<InspectOptions>();
  CLI::App* command = app.add_subcommand(
      "inspect", "Show the planar model of an object: polygon, hull, CoM, resting edges, antipodal pairs");
  command->add_option("OBJECT", options->object_path, "object file (YAML)")->required()->check(FileName());
  command->add_option("--delta", options->delta, "finger distance, m");
  command->add_option("--mu-finger", options->mu_finger, "finger friction coefficient");
  command->add_flag("--json", options->json, "print one JSON object");
  command->callback([options, &exit_code] {
    RunInspect(*options);
    exit_code = kExitOk;
  });
}

}  // namespace tippick::cli
