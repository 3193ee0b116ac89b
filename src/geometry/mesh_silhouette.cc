// The silhouette of a triangle mesh on the plane of motion: the union of its
// projected triangles on Clipper's integer grid.

#include "geometry/mesh_silhouette.h"

#include <algorithm>
#include <array>
#include <clipper.hpp>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace tippick::mesh_detail {
namespace {

// Projected coordinates are mapped to integers in [-kIntegerRange, kIntegerRange]: a
// resolution of 2e-9 of the larger half-extent, and below Clipper's loRange (2^30 - 1),
// where it can use plain 64-bit arithmetic instead of its slower 128-bit path.
constexpr double kIntegerRange = 5e8;

// Triangles per batch of the union (see UnionOfTriangles); measured best on 100k-face
// meshes, smooth and noisy, among 32 to 512.
constexpr std::size_t kUnionBatch = 128;


// The used vertices projected to the plane, exactly and on Clipper's integer grid.
// Vertices on the same grid point share one node, so that their edges cancel.
struct GridProjection {
  std::vector<Vec2> exact;                   // per vertex, file units
  std::vector<std::uint32_t> node;           // per vertex
  std::vector<ClipperLib::IntPoint> points;  // per node
  std::vector<std::uint32_t> first_vertex;   // per node, a vertex that lies there
  Vec2 centre = Vec2::Zero();
  double to_grid = 1.0;

  Vec2 FromGrid(const ClipperLib::IntPoint& g) const {
    return centre + Vec2(static_cast<double>(g.X), static_cast<double>(g.Y)) / to_grid;
  }
};

std::uint64_t GridKey(const ClipperLib::IntPoint& g) {
  // |X|, |Y| <= kIntegerRange < 2^31: the two low halves identify the point.
  return static_cast<std::uint64_t>(g.X) << 32 ^ (static_cast<std::uint64_t>(g.Y) & 0xffffffffull);
}

GridProjection ProjectToGrid(const TriangleMesh& mesh, const BodyFrame& frame) {
  GridProjection grid;
  grid.exact.assign(mesh.vertices.size(), Vec2::Zero());
  grid.node.assign(mesh.vertices.size(), UINT32_MAX);
  std::vector<bool> used(mesh.vertices.size(), false);
  Vec2 low = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 high = -low;
  for (const auto& triangle : mesh.triangles) {
    for (const std::uint32_t index : triangle) {
      if (used[index]) continue;
      used[index] = true;
      grid.exact[index] = frame.Project(mesh.vertices[index]);
      low = low.cwiseMin(grid.exact[index]);
      high = high.cwiseMax(grid.exact[index]);
    }
  }
  grid.centre = 0.5 * (low + high);
  const double half_extent = 0.5 * (high - low).maxCoeff();
  if (!(half_extent > 0.0)) Fail("the mesh projects onto a single point");
  grid.to_grid = kIntegerRange / half_extent;
  if (!std::isfinite(grid.to_grid)) Fail("the mesh is too small to project");
  std::unordered_map<std::uint64_t, std::uint32_t> node_at;
  node_at.reserve(mesh.vertices.size());
  for (std::uint32_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!used[i]) continue;
    const Vec2 g = (grid.exact[i] - grid.centre) * grid.to_grid;
    const ClipperLib::IntPoint point(std::llround(g.x()), std::llround(g.y()));
    const auto [it, added] =
        node_at.emplace(GridKey(point), static_cast<std::uint32_t>(grid.points.size()));
    if (added) {
      grid.points.push_back(point);
      grid.first_vertex.push_back(i);
    }
    grid.node[i] = it->second;
  }
  return grid;
}

// A projected triangle as three grid nodes, counter-clockwise.
using GridTriangle = std::array<std::uint32_t, 3>;

// The region covered by some triangles, as closed loops whose winding number at every
// point is the number of triangles covering it: the boundary of the sum of the
// triangles, in which an edge shared by two of them cancels. For a patch of a smooth
// surface that leaves only the patch's outline, far fewer edges for Clipper than the
// triangles themselves.
ClipperLib::Paths CoverageLoops(const GridTriangle* triangles, std::size_t count,
                                const GridProjection& grid) {
  // Undirected edge (low node << 32 | high node), +1 when traversed low -> high.
  std::vector<std::pair<std::uint64_t, int>> edges;
  edges.reserve(3 * count);
  for (std::size_t t = 0; t < count; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t from = triangles[t][k], to = triangles[t][(k + 1) % 3];
      edges.emplace_back(static_cast<std::uint64_t>(std::min(from, to)) << 32 | std::max(from, to),
                         from < to ? 1 : -1);
    }
  }
  std::sort(edges.begin(), edges.end());
  // What is left of each edge, as repeated directed edges sorted by their start.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> directed;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    int net = 0;
    while (j < edges.size() && edges[j].first == edges[i].first) net += edges[j++].second;
    const auto low = static_cast<std::uint32_t>(edges[i].first >> 32);
    const auto high = static_cast<std::uint32_t>(edges[i].first & 0xffffffffull);
    for (; net > 0; --net) directed.emplace_back(low, high);
    for (; net < 0; ++net) directed.emplace_back(high, low);
    i = j;
  }
  std::sort(directed.begin(), directed.end());
  // Every node has as many edges in as out, so a walk along unused out-edges can only
  // get stuck where it started: each walk is a closed loop.
  std::vector<std::size_t> next_unused(directed.size());  // per edge, valid at group starts
  for (std::size_t e = 0; e < directed.size(); ++e) next_unused[e] = e;
  const auto group_of = [&](std::uint32_t node) {
    return static_cast<std::size_t>(
        std::lower_bound(directed.begin(), directed.end(), std::pair{node, std::uint32_t{0}}) -
        directed.begin());
  };
  const auto take = [&](std::uint32_t node, std::uint32_t* to) {
    const std::size_t group = group_of(node);
    if (group == directed.size() || directed[group].first != node) return false;
    std::size_t& e = next_unused[group];
    if (e >= directed.size() || directed[e].first != node) return false;
    *to = directed[e++].second;
    return true;
  };
  ClipperLib::Paths loops;
  for (std::size_t first = 0; first < directed.size(); ++first) {
    if (first > 0 && directed[first].first == directed[first - 1].first) continue;
    const std::uint32_t start = directed[first].first;
    std::uint32_t to = 0;
    while (take(start, &to)) {  // every loop through this node that is still unused
      ClipperLib::Path loop{grid.points[start]};
      for (std::uint32_t at = to; at != start && take(at, &to); at = to) {
        loop.push_back(grid.points[at]);
      }
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

// The union of two sets of paths, without its holes. Only the outer contour is
// wanted in the end, and a hole can never become part of it: whatever surrounds a hole
// still surrounds it in any larger union. Filling holes early keeps the partial unions
// of noisy meshes and triangle soups simple, and the later sweeps short.
ClipperLib::Paths UnionWithoutHoles(const ClipperLib::Paths& a, const ClipperLib::Paths& b,
                                    ClipperLib::PolyFillType fill, bool strictly_simple) {
  ClipperLib::Clipper clipper;
  clipper.StrictlySimple(strictly_simple);
  clipper.AddPaths(a, ClipperLib::ptSubject, true);
  clipper.AddPaths(b, ClipperLib::ptSubject, true);
  ClipperLib::Paths out;
  clipper.Execute(ClipperLib::ctUnion, out, fill, fill);
  out.erase(
      std::remove_if(out.begin(), out.end(),
                     [](const ClipperLib::Path& path) { return !ClipperLib::Orientation(path); }),
      out.end());
  return out;
}

// Interleaves the bits of the (offset) grid coordinates: sorting by this code puts
// triangles that are close in the plane close in the sequence.
std::uint64_t MortonCode(const ClipperLib::IntPoint& p) {
  const auto x = static_cast<std::uint64_t>(p.X + (std::int64_t{1} << 31)) >> 10;
  const auto y = static_cast<std::uint64_t>(p.Y + (std::int64_t{1} << 31)) >> 10;
  std::uint64_t code = 0;
  for (int bit = 0; bit < 22; ++bit) {
    code |= ((x >> bit) & 1) << (2 * bit) | ((y >> bit) & 1) << (2 * bit + 1);
  }
  return code;
}

// Union of projected triangles. Triangles are sorted along a space-filling curve,
// each batch of neighbours is unioned on its own, and the partial unions are merged
// in pairs. A single Clipper sweep over everything costs about (edges x edges active
// per scanline), which grows much faster than the mesh; here every sweep is short.
ClipperLib::Paths UnionOfTriangles(std::vector<GridTriangle> triangles,
                                   const GridProjection& grid) {
  std::vector<std::pair<std::uint64_t, std::size_t>> order(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const ClipperLib::IntPoint &a = grid.points[triangles[t][0]], &b = grid.points[triangles[t][1]],
                               &c = grid.points[triangles[t][2]];
    order[t] = {MortonCode(ClipperLib::IntPoint((a.X + b.X + c.X) / 3, (a.Y + b.Y + c.Y) / 3)), t};
  }
  std::sort(order.begin(), order.end());
  std::vector<GridTriangle> sorted(triangles.size());
  for (std::size_t t = 0; t < order.size(); ++t) sorted[t] = triangles[order[t].second];

  std::vector<ClipperLib::Paths> parts;
  for (std::size_t start = 0; start < sorted.size(); start += kUnionBatch) {
    const std::size_t count = std::min(kUnionBatch, sorted.size() - start);
    // Winding number = number of covering triangles, so covered means positive.
    parts.push_back(UnionWithoutHoles(CoverageLoops(&sorted[start], count, grid), {},
                                      ClipperLib::pftPositive, false));
  }
  while (parts.size() > 1) {
    std::vector<ClipperLib::Paths> merged;
    for (std::size_t i = 0; i + 1 < parts.size(); i += 2) {
      // All paths are outer rings, counter-clockwise: non-zero winding is their union.
      merged.push_back(UnionWithoutHoles(parts[i], parts[i + 1], ClipperLib::pftNonZero, false));
    }
    if (parts.size() % 2 == 1) merged.push_back(std::move(parts.back()));
    parts = std::move(merged);
  }
  // Clipper may return a region with a hole as one path, the hole joined to the
  // outside along a seam; strictly simple output splits it, so the hole goes too.
  return UnionWithoutHoles(parts.front(), {}, ClipperLib::pftNonZero, true);
}

// Outer boundary of the projected mesh, in file units. Holes of the projection (a
// ring seen along its axis) are ignored: the planner needs the outer contour only.
// Of several disjoint pieces the one with the largest area is kept.
}  // namespace

std::vector<Vec2> Silhouette(const TriangleMesh& mesh, const BodyFrame& frame, bool closed) {
  const GridProjection grid = ProjectToGrid(mesh, frame);
  std::vector<GridTriangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& triangle : mesh.triangles) {
    GridTriangle n = {grid.node[triangle[0]], grid.node[triangle[1]], grid.node[triangle[2]]};
    const ClipperLib::IntPoint &a = grid.points[n[0]], &b = grid.points[n[1]],
                               &c = grid.points[n[2]];
    // |coordinates| <= 5e8, so these products stay below 2^63.
    const std::int64_t cross = (b.X - a.X) * (c.Y - a.Y) - (b.Y - a.Y) * (c.X - a.X);
    if (cross == 0) continue;
    // For a closed, consistently oriented mesh, every point covered by a triangle
    // projected clockwise is covered by as many projected counter-clockwise (the
    // projection of a closed surface has winding zero everywhere), so the
    // counter-clockwise ones alone cover the silhouette: half the work, far less
    // overlap. Other meshes use every triangle, turned counter-clockwise.
    if (cross < 0) {
      if (closed) continue;
      std::swap(n[1], n[2]);
    }
    triangles.push_back(n);
  }
  if (triangles.empty()) Fail("the projection of the mesh has no area");
  const ClipperLib::Paths unioned = UnionOfTriangles(std::move(triangles), grid);
  const ClipperLib::Path* outer = nullptr;
  double outer_area = 0.0;
  for (const ClipperLib::Path& path : unioned) {
    const double area = ClipperLib::Area(path);  // holes are negative
    if (area > outer_area) {
      outer_area = area;
      outer = &path;
    }
  }
  if (outer == nullptr) Fail("the projection of the mesh has no area");

  // Corners that are mesh vertices get their exact coordinates back; only crossings
  // that Clipper computed keep the grid's rounding.
  std::unordered_map<std::uint64_t, std::uint32_t> node_at;
  node_at.reserve(grid.points.size());
  for (std::uint32_t n = 0; n < grid.points.size(); ++n)
    node_at.emplace(GridKey(grid.points[n]), n);
  std::vector<Vec2> outline;
  outline.reserve(outer->size());
  for (const ClipperLib::IntPoint& g : *outer) {
    const auto found = node_at.find(GridKey(g));
    outline.push_back(found != node_at.end() ? grid.exact[grid.first_vertex[found->second]]
                                             : grid.FromGrid(g));
  }
  // Nothing finer than two grid steps is meaningful.
  const double tol = std::max(kRelativeVertexTolerance * Diameter2(outline), 2.0 / grid.to_grid);
  return RemoveRedundantVertices(outline, tol);
}

}  // namespace tippick::mesh_detail
