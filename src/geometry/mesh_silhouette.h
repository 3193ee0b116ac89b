#pragma once
// What the mesh projection (mesh_projection.cc) and the silhouette it draws
// (mesh_silhouette.cc) share. Private to src/geometry.

#include <string>
#include <vector>

#include "tippick/errors.h"
#include "tippick/geometry/mesh.h"
#include "tippick/types.h"

namespace tippick::mesh_detail {

/// Throws InputError(kInvalidData) "mesh: what".
[[noreturn]] inline void Fail(const std::string& what) { ThrowInvalidData("mesh: " + what); }

/// The body frame of the projection: x_B = plane_normal x up, y_B = up.
struct BodyFrame {
  Vec3 x_B;     // plane_normal x up
  Vec3 y_B;     // up
  Vec3 normal;  // plane_normal, unit

  Vec2 Project(const Vec3& p) const { return Vec2(x_B.dot(p), y_B.dot(p)); }
};

/// Outline vertices closer than this fraction of the outline's diameter to the line
/// through their neighbours are noise of the faceting, the integer grid and the file:
/// binary STL stores float32 (relative rounding 6e-8), which left the side of a
/// faceted frustum from STL with 19 to 256 corners instead of 4 at 1e-9.
inline constexpr double kRelativeVertexTolerance = 1e-7;

/// The largest distance between two of the points.
double Diameter2(const std::vector<Vec2>& points);

/// The loop without vertices within `tol` of the line through their neighbours.
std::vector<Vec2> RemoveRedundantVertices(const std::vector<Vec2>& loop, double tol);

/// The outline of the mesh's projection onto the frame's plane, CCW: the union of its
/// projected triangles (for a closed, consistently oriented mesh, `closed`, the
/// counter-clockwise ones alone), its outer boundary, corners that are mesh vertices
/// given their exact coordinates back.
std::vector<Vec2> Silhouette(const TriangleMesh& mesh, const BodyFrame& frame, bool closed);

}  // namespace tippick::mesh_detail
