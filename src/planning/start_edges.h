#pragma once
// Where a pick starts, for both planners: the stable resting edges the object may
// start on, in the order they are tried, checked against the scene. Private to
// src/planning.

#include <vector>

#include "tippick/geometry/polygon.h"
#include "tippick/planning/collision.h"
#include "tippick/planning/problem.h"

namespace tippick::quasistatic {

/// The most start edges a search tries. Each start costs a whole search, and a finely
/// faceted outline (a 128-gon) has as many nearly equal stable edges as facets: a
/// problem infeasible from all of them took the analytic planner 7.5 s. Every bundled
/// and test object has at most 8 stable edges.
inline constexpr std::size_t kMaxStartEdges = 8;

/// The stable resting edges a search starts from: the problem's rest edge alone when it
/// names one, else the object's own bottom (the stable edge running most nearly along
/// +x in the body frame, so objects start as they are drawn) and then the others, most
/// stable first, at most kMaxStartEdges. With obstacles, an edge on which the object at
/// its resting pose (RestingPose, CoM at the scene's start_x) overlaps one is left out.
/// Throws InputError(kInvalidData) when the object has no stable edge, the rest edge
/// is not one, or the object as placed on the first edge overlaps an obstacle.
std::vector<RestingEdge> StartEdges(const PlanningProblem& problem, const CollisionWorld& world);

}  // namespace tippick::quasistatic
