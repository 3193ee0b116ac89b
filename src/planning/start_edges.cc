#include "planning/start_edges.h"

#include <algorithm>
#include <string>

#include "planning/grasp_geometry.h"
#include "planning/quasistatic.h"
#include "tippick/errors.h"
#include "tippick/planning/plan.h"
#include "tippick/planning/scene.h"

namespace tippick::quasistatic {
namespace {

// Index into `edges` of the stable edge running most nearly along +x (the first of
// equals, within 1e-12).
std::size_t BottomEdge(const std::vector<RestingEdge>& edges, const Polygon& poly) {
  std::size_t best = 0;
  double best_cos = -2.0;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const Vec2 d = (poly.vertex(edges[k].end_vertex) - poly.vertex(edges[k].index)).normalized();
    if (d.x() > best_cos + kRoundoff) {
      best_cos = d.x();
      best = k;
    }
  }
  return best;
}

std::vector<RestingEdge> OrderedEdges(const PlanningProblem& problem) {
  const ObjectModel& object = problem.object;
  const std::vector<RestingEdge> resting = StableRestingEdges(object.polygon, object.com);
  if (resting.empty()) ThrowInvalidData(object.name + ": the object has no stable resting edge");
  if (problem.rest_edge >= 0) {
    for (const RestingEdge& e : resting) {
      if (e.index == problem.rest_edge) return {e};
    }
    ThrowInvalidData("rest edge " + std::to_string(problem.rest_edge) + " is not a stable resting edge of " +
                     object.name);
  }
  const std::size_t bottom = BottomEdge(resting, object.polygon);
  std::vector<RestingEdge> others;
  for (std::size_t k = 0; k < resting.size(); ++k) {
    if (k != bottom) others.push_back(resting[k]);
  }
  std::stable_sort(others.begin(), others.end(),
                   [](const RestingEdge& a, const RestingEdge& b) { return a.margin > b.margin; });
  std::vector<RestingEdge> out{resting[bottom]};
  out.insert(out.end(), others.begin(), others.end());
  if (out.size() > kMaxStartEdges) out.resize(kMaxStartEdges);
  return out;
}

}  // namespace

std::vector<RestingEdge> StartEdges(const PlanningProblem& problem, const CollisionWorld& world) {
  std::vector<RestingEdge> edges = OrderedEdges(problem);
  if (world.obstacle_count() == 0) return edges;
  const Polygon& poly = problem.object.polygon;
  std::vector<RestingEdge> clear;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const Vec3 pose = RestingPose(poly, problem.object.com, edges[k].index, edges[k].end_vertex, problem.scene.start_x);
    if (k == 0) {
      ValidateSceneStart(problem.scene, Polygon(WorldVertices(poly, pose)));  // the object as placed: bad input
    } else if (world.ObjectCollides(poly, pose)) {
      continue;  // another way to lie there is not available
    }
    clear.push_back(edges[k]);
  }
  return clear;
}

}  // namespace tippick::quasistatic
