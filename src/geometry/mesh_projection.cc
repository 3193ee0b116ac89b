// Solid properties of a triangle mesh and its planar outline on the plane of motion.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <new>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tippick/errors.h"
#include "geometry/mesh_silhouette.h"
#include "tippick/geometry/mesh.h"

namespace tippick {
namespace mesh_detail {

namespace {

// Whether dropping v (between p and q) moves the outline by at most tol: v is a
// near-duplicate of a neighbour, or lies within tol of the line through them.
bool IsRedundant(const Vec2& p, const Vec2& v, const Vec2& q, double tol) {
  if ((v - p).norm() <= tol || (v - q).norm() <= tol) return true;
  const Vec2 chord = q - p;
  const double length = chord.norm();
  if (length <= tol) return false;  // v is the tip of a spike, not noise
  const Vec2 w = v - p;
  return std::abs(chord.x() * w.y() - chord.y() * w.x()) / length <= tol;
}

}  // namespace

// Removes collinear and near-duplicate vertices, so a finely faceted cylinder seen
// from the side gives its 4 corners. A removal can make a neighbour redundant in
// turn, so neighbours are re-examined; every step removes a vertex or retires one
// work item, so this ends after O(n) steps.
std::vector<Vec2> RemoveRedundantVertices(const std::vector<Vec2>& loop, double tol) {
  const std::size_t n = loop.size();
  std::vector<std::size_t> prev(n), next(n);
  std::vector<bool> alive(n, true);
  for (std::size_t i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  std::vector<std::size_t> work(n);
  for (std::size_t i = 0; i < n; ++i) work[i] = n - 1 - i;
  std::size_t count = n;
  while (!work.empty() && count > 2) {
    const std::size_t v = work.back();
    work.pop_back();
    if (!alive[v]) continue;
    const std::size_t p = prev[v], q = next[v];
    if (!IsRedundant(loop[p], loop[v], loop[q], tol)) continue;
    alive[v] = false;
    next[p] = q;
    prev[q] = p;
    --count;
    work.push_back(q);
    work.push_back(p);
  }
  std::vector<Vec2> out;
  out.reserve(count);
  for (std::size_t i = 0; i < n; ++i) {
    if (alive[i]) out.push_back(loop[i]);
  }
  return out;
}

double Diameter2(const std::vector<Vec2>& points) {
  Vec2 low = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 high = -low;
  for (const Vec2& p : points) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  return points.empty() ? 0.0 : (high - low).norm();
}

}  // namespace mesh_detail

namespace {

using namespace mesh_detail;  // NOLINT: the body frame and the outline helpers

// The same bound as the mesh reader's; meshes built in code are checked against it too,
// so the volume integrals (products of three coordinates) cannot overflow.
constexpr double kMaxCoordinateMagnitude = 1e12;

// How far up may lean towards plane_normal, after normalising both.
constexpr double kOrthogonalityTolerance = 1e-6;

// An outline whose area is below this fraction of its diameter squared is a line
// (a loop that runs back along itself), not a region: rounding noise is all it has.
constexpr double kRelativeAreaTolerance = 1e-12;

// A closed mesh whose signed tetrahedra cancel to this fraction of their total size
// encloses no volume (a double-sided sheet, say) and is treated as open.
constexpr double kRelativeVolumeTolerance = 1e-9;


std::string Format(const Vec3& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.9g, %.9g, %.9g)", v.x(), v.y(), v.z());
  return buffer;
}

// Meshes may be built in code as well as read, so the reader's guarantees are
// re-checked here: bad indices would be undefined behaviour, not just a wrong answer.
void ValidateMesh(const TriangleMesh& mesh) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxCoordinateMagnitude) {
      Fail("vertex " + std::to_string(i) + " " + Format(p) + " is not finite or too large");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const std::uint32_t index : mesh.triangles[t]) {
      if (index >= mesh.vertices.size()) {
        Fail("triangle " + std::to_string(t) + " uses vertex " + std::to_string(index) + " of " +
             std::to_string(mesh.vertices.size()));
      }
    }
  }
}

// One id per distinct position, so that duplicated vertices (common in exported
// meshes) still connect their triangles; -0.0 and 0.0 are the same position.
std::vector<std::uint32_t> WeldedIds(const std::vector<Vec3>& vertices) {
  using Key = std::array<std::uint64_t, 3>;
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (const std::uint64_t part : key) h ^= part + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      return static_cast<std::size_t>(h);
    }
  };
  const auto bits = [](double value) {
    value += 0.0;
    std::uint64_t b = 0;
    std::memcpy(&b, &value, sizeof b);
    return b;
  };
  std::unordered_map<Key, std::uint32_t, KeyHash> first;
  first.reserve(vertices.size());
  std::vector<std::uint32_t> ids(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vec3& p = vertices[i];
    const Key key{bits(p.x()), bits(p.y()), bits(p.z())};
    ids[i] = first.emplace(key, static_cast<std::uint32_t>(i)).first->second;
  }
  return ids;
}

// Every undirected edge is used by exactly two triangles, once in each direction.
bool IsClosedAndOriented(const TriangleMesh& mesh, const std::vector<std::uint32_t>& ids) {
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const auto& triangle : mesh.triangles) {
    const std::uint32_t a = ids[triangle[0]], b = ids[triangle[1]], c = ids[triangle[2]];
    if (a == b || b == c || c == a) continue;  // no area, no edges to match
    for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      edges.push_back(static_cast<std::uint64_t>(from) << 32 | to);
    }
  }
  if (edges.empty()) return false;
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (i + 1 < edges.size() && edges[i] == edges[i + 1]) return false;  // same direction twice
    const std::uint64_t reverse = edges[i] >> 32 | (edges[i] & 0xffffffffull) << 32;
    if (!std::binary_search(edges.begin(), edges.end(), reverse)) return false;
  }
  return true;
}

// Bounding box (low, high corners) of the vertices the triangles use.
std::pair<Vec3, Vec3> UsedBoundingBox(const TriangleMesh& mesh) {
  Vec3 low = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 high = -low;
  for (const auto& triangle : mesh.triangles) {
    for (const std::uint32_t index : triangle) {
      low = low.cwiseMin(mesh.vertices[index]);
      high = high.cwiseMax(mesh.vertices[index]);
    }
  }
  return {low, high};
}

Vec3 BoundingBoxCentre(const TriangleMesh& mesh) {
  const auto [low, high] = UsedBoundingBox(mesh);
  return 0.5 * (low + high);
}

double Diameter3(const TriangleMesh& mesh) {
  const auto [low, high] = UsedBoundingBox(mesh);
  return (high - low).norm();
}

// ---------------------------------------------------------------------------------
// The body frame


BodyFrame FrameFromOptions(const ProjectionOptions& options) {
  if (!options.plane_normal.allFinite() || !options.up.allFinite()) {
    Fail("plane normal " + Format(options.plane_normal) + " and up " + Format(options.up) +
         " must be finite");
  }
  if (!std::isfinite(options.scale) || options.scale <= 0.0) {
    Fail("scale " + std::to_string(options.scale) + " must be positive and finite");
  }
  // stableNorm: a tiny but non-zero vector must not underflow to zero length.
  const double normal_length = options.plane_normal.stableNorm();
  const double up_length = options.up.stableNorm();
  if (!(normal_length > 0.0) || !std::isfinite(normal_length)) {
    Fail("plane normal " + Format(options.plane_normal) + " is zero");
  }
  if (!(up_length > 0.0) || !std::isfinite(up_length))
    Fail("up " + Format(options.up) + " is zero");
  BodyFrame frame;
  frame.normal = options.plane_normal / normal_length;
  const Vec3 up = options.up / up_length;
  if (std::abs(up.dot(frame.normal)) > kOrthogonalityTolerance) {
    Fail("up " + Format(options.up) + " is not perpendicular to the plane normal " +
         Format(options.plane_normal));
  }
  // Remove the tolerated lean so the body axes are exactly orthonormal.
  frame.y_B = (up - up.dot(frame.normal) * frame.normal).normalized();
  frame.x_B = frame.normal.cross(frame.y_B).normalized();
  return frame;
}

// ---------------------------------------------------------------------------------
// Planar loops

double SignedArea(const std::vector<Vec2>& loop) {
  if (loop.size() < 3) return 0.0;
  // Relative to the first vertex, so far-from-origin outlines keep their precision.
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
    const Vec2 a = loop[i] - loop[0], b = loop[i + 1] - loop[0];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

Vec2 AreaCentroid(const std::vector<Vec2>& loop) {
  Vec2 sum = Vec2::Zero();
  double twice_area = 0.0;
  for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
    const Vec2 a = loop[i] - loop[0], b = loop[i + 1] - loop[0];
    const double cross = a.x() * b.y() - a.y() * b.x();
    twice_area += cross;
    sum += cross * (a + b) / 3.0;
  }
  return loop[0] + sum / twice_area;
}




// ---------------------------------------------------------------------------------
// Slice

// Joins segment endpoints that lie within a tolerance of each other, using a hash
// grid with cells of that size, so each lookup examines the 3 x 3 cells around.
class PointSnapper {
 public:
  // A tolerance that underflowed to zero still gives finite cells.
  PointSnapper(const Vec2& origin, double tol)
      : origin_(origin), tol_(std::max(tol, std::numeric_limits<double>::min())) {}

  std::size_t Id(const Vec2& p) {
    const std::int64_t cx = Cell(p.x() - origin_.x()), cy = Cell(p.y() - origin_.y());
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto found = cells_.find(Key(cx + dx, cy + dy));
        if (found == cells_.end()) continue;
        for (const std::size_t id : found->second) {
          if ((points_[id] - p).norm() <= tol_) return id;
        }
      }
    }
    points_.push_back(p);
    cells_[Key(cx, cy)].push_back(points_.size() - 1);
    return points_.size() - 1;
  }

  const std::vector<Vec2>& points() const { return points_; }

 private:
  std::int64_t Cell(double offset) const {
    // Offsets are within the mesh's diameter, about 1e9 cells; clamp all the same.
    const double cell = std::floor(offset / tol_);
    return static_cast<std::int64_t>(std::clamp(cell, -1e18, 1e18));
  }
  static std::uint64_t Key(std::int64_t x, std::int64_t y) {
    return static_cast<std::uint64_t>(x) * 0x9e3779b97f4a7c15ull ^ static_cast<std::uint64_t>(y);
  }

  Vec2 origin_;
  double tol_;
  std::vector<Vec2> points_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

// Chains segments (pairs of point ids) into closed loops; chains that do not close
// (the cut of an open mesh) are dropped. Every segment is visited once.
std::vector<std::vector<std::size_t>> ChainLoops(
    const std::vector<std::pair<std::size_t, std::size_t>>& segments, std::size_t point_count) {
  // Segments incident to each point, in compressed rows.
  std::vector<std::size_t> start(point_count + 1, 0);
  for (const auto& [a, b] : segments) {
    ++start[a + 1];
    ++start[b + 1];
  }
  for (std::size_t i = 0; i < point_count; ++i) start[i + 1] += start[i];
  std::vector<std::size_t> incident(start.back());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    incident[fill[segments[s].first]++] = s;
    incident[fill[segments[s].second]++] = s;
  }
  std::vector<std::size_t> cursor(start.begin(), start.end() - 1);  // next unexamined
  std::vector<bool> used(segments.size(), false);
  const auto take_unused = [&](std::size_t point, std::size_t* segment) {
    while (cursor[point] < start[point + 1]) {
      const std::size_t s = incident[cursor[point]++];
      if (!used[s]) {
        *segment = s;
        return true;
      }
    }
    return false;
  };

  std::vector<std::vector<std::size_t>> loops;
  for (std::size_t first = 0; first < segments.size(); ++first) {
    if (used[first]) continue;
    used[first] = true;
    const std::size_t origin = segments[first].first;
    std::size_t at = segments[first].second;
    std::vector<std::size_t> loop{origin};
    std::size_t segment = 0;
    while (at != origin) {
      loop.push_back(at);
      if (!take_unused(at, &segment)) break;
      used[segment] = true;
      at = segments[segment].first == at ? segments[segment].second : segments[segment].first;
    }
    if (at == origin && loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

// Section of the mesh by the plane through `through` with the frame's normal, in file
// units: the loop of largest area. Inner loops (the bore of a tube) are ignored.
std::vector<Vec2> Slice(const TriangleMesh& mesh, const BodyFrame& frame, const Vec3& through) {
  std::vector<double> height(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    height[i] = frame.normal.dot(mesh.vertices[i] - through);
  }
  // Where edge (a, b) crosses the plane. A vertex exactly on the plane counts as
  // above it (simulation of simplicity), so every edge crosses or not, and both
  // triangles of an edge compute the crossing from the same ordered pair: the points
  // agree bit for bit, with no special cases for vertices or edges in the plane.
  const auto crossing = [&](std::uint32_t a, std::uint32_t b) {
    if (height[a] < 0.0) std::swap(a, b);  // a above, b below
    const double t = height[a] / (height[a] - height[b]);
    return frame.Project(mesh.vertices[a] + t * (mesh.vertices[b] - mesh.vertices[a]));
  };
  std::vector<std::pair<Vec2, Vec2>> cuts;
  for (const auto& triangle : mesh.triangles) {
    Vec2 ends[2];
    int found = 0;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = triangle[k], b = triangle[(k + 1) % 3];
      if ((height[a] >= 0.0) != (height[b] >= 0.0)) ends[found++] = crossing(a, b);
    }
    if (found == 2) cuts.emplace_back(ends[0], ends[1]);
  }
  if (cuts.empty()) Fail("the plane through the centre of mass does not cut the mesh");

  const double diameter = Diameter3(mesh);
  PointSnapper snapper(cuts.front().first, kRelativeVertexTolerance * diameter);
  std::vector<std::pair<std::size_t, std::size_t>> segments;
  segments.reserve(cuts.size());
  for (const auto& [a, b] : cuts) {
    const std::size_t ia = snapper.Id(a), ib = snapper.Id(b);
    if (ia != ib) segments.emplace_back(ia, ib);
  }
  std::vector<Vec2> best;
  double best_area = kRelativeAreaTolerance * diameter * diameter;
  const std::vector<std::vector<std::size_t>> loops = ChainLoops(segments, snapper.points().size());
  for (const auto& ids : loops) {
    std::vector<Vec2> loop;
    loop.reserve(ids.size());
    for (const std::size_t id : ids) loop.push_back(snapper.points()[id]);
    const double area = std::abs(SignedArea(loop));
    if (area > best_area) {
      best_area = area;
      best = std::move(loop);
    }
  }
  if (loops.empty()) {
    Fail("the section through the centre of mass has no closed outline (is the mesh open?)");
  }
  if (best.empty()) Fail("the section through the centre of mass has no area");
  return RemoveRedundantVertices(best, kRelativeVertexTolerance * Diameter2(best));
}

// ---------------------------------------------------------------------------------
// Volume and centroid

// ComputeSolidProperties for a mesh already validated.
SolidProperties SolidPropertiesOf(const TriangleMesh& mesh) {
  SolidProperties solid;
  if (mesh.triangles.empty()) return solid;
  // Tetrahedra against the bounding-box centre rather than the origin: for a mesh far
  // from its origin, the terms then stay small and do not cancel catastrophically.
  const Vec3 reference = BoundingBoxCentre(mesh);
  double six_volume = 0.0, size = 0.0;
  Vec3 moment = Vec3::Zero();  // sum of 6 V_i times 4 times the tetrahedron centroid
  double twice_area = 0.0;
  Vec3 surface_moment = Vec3::Zero();
  for (const auto& triangle : mesh.triangles) {
    const Vec3 a = mesh.vertices[triangle[0]] - reference;
    const Vec3 b = mesh.vertices[triangle[1]] - reference;
    const Vec3 c = mesh.vertices[triangle[2]] - reference;
    const double v6 = a.dot(b.cross(c));
    six_volume += v6;
    size += std::abs(v6);
    moment += v6 * (a + b + c);
    const double area2 = (b - a).cross(c - a).norm();
    twice_area += area2;
    surface_moment += area2 * (a + b + c) / 3.0;
  }
  solid.closed = IsClosedAndOriented(mesh, WeldedIds(mesh.vertices)) &&
                 std::abs(six_volume) > kRelativeVolumeTolerance * size;
  if (solid.closed) {
    // An inward-facing mesh has negative volume; the ratio below is unaffected.
    solid.volume = std::abs(six_volume) / 6.0;
    solid.centroid = reference + moment / (4.0 * six_volume);
  } else if (twice_area > 0.0) {
    solid.centroid = reference + surface_moment / twice_area;
  } else {
    solid.centroid = reference;  // every triangle is degenerate
  }
  return solid;
}

}  // namespace

SolidProperties ComputeSolidProperties(const TriangleMesh& mesh) {
  ValidateMesh(mesh);
  return SolidPropertiesOf(mesh);
}

MeshProjection ProjectMesh(const TriangleMesh& mesh, const ProjectionOptions& options) {
  try {
    const BodyFrame frame = FrameFromOptions(options);
    ValidateMesh(mesh);
    if (mesh.triangles.empty()) Fail("the mesh has no triangles");
    const SolidProperties solid = SolidPropertiesOf(mesh);
    std::vector<Vec2> outline = options.profile == ProjectionProfile::kSilhouette
                                    ? Silhouette(mesh, frame, solid.closed)
                                    : Slice(mesh, frame, solid.centroid);
    for (Vec2& p : outline) p *= options.scale;
    for (const Vec2& p : outline) {
      if (!p.allFinite()) Fail("the outline is not finite (scale too large?)");
    }
    const double area = SignedArea(outline);
    const double diameter = Diameter2(outline);
    if (outline.size() < 3 || !(std::abs(area) > kRelativeAreaTolerance * diameter * diameter)) {
      Fail("the outline has no area");
    }
    if (area < 0.0) std::reverse(outline.begin(), outline.end());
    MeshProjection projection;
    projection.closed = solid.closed;
    projection.com =
        solid.closed ? Vec2(frame.Project(solid.centroid) * options.scale) : AreaCentroid(outline);
    if (!projection.com.allFinite()) Fail("the centre of mass is not finite");
    projection.outline = std::move(outline);
    return projection;
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    Fail("out of memory while projecting");
  } catch (const std::exception& e) {
    Fail(std::string("cannot project: ") + e.what());
  }
}

}  // namespace tippick
