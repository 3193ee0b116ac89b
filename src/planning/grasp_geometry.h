#pragma once
// The geometry of the object, the ground and the fingers that both planners (the
// analytic procedure and the hybrid model of the OMPL search) move in: world
// vertices, ground contacts, the turn to the next pivot, circle crossings of the
// boundary and the resting start. Private to src/planning.

#include <vector>

#include "tippick/geometry/polygon.h"
#include "tippick/mechanics/contact.h"
#include "tippick/types.h"

namespace tippick::quasistatic {

/// The polygon's vertices in the world at `pose` (x, y, theta), with one sine and
/// cosine for the lot; the same values ToWorld gives vertex by vertex. Writes `out`.
void WorldVertices(const Polygon& polygon, const Vec3& pose, std::vector<Vec2>* out);
std::vector<Vec2> WorldVertices(const Polygon& polygon, const Vec3& pose);

/// A ground contact, friction mu, at each vertex within kOnGround of the ground: on the
/// ground plane (y = 0), normal up.
std::vector<Contact> GroundContacts(const std::vector<Vec2>& vertices_W, double mu);

/// The turn (rad, > 1e-12) about vertex `pivot` of `vertices_W`, counter-clockwise for
/// dir > 0 and clockwise for dir < 0, until another vertex lands on the ground (the
/// ground's line through the pivot), and in `landing` the first vertex to land. The
/// angle of vertex d from the pivot is atan2(max(d.y, 0), d.x) (pi minus it turning
/// CCW); vertices within 1e-12 of the pivot are left out. Infinity when none lands.
double SwitchAngle(const std::vector<Vec2>& vertices_W, int pivot, double dir, int* landing);

/// A crossing of a circle with the polygon's boundary: on edge `edge` at parameter
/// `t` (as solved, within 1e-12 of [0, 1]), at body point `p_B` (t clamped to [0, 1]).
struct CircleHit {
  int edge = 0;
  double t = 0.0;
  Vec2 p_B = Vec2::Zero();
};

/// Every crossing of the circle of radius r about c_B (body frame) with the boundary,
/// edge by edge and on each edge in the order the quadratic's roots give (the smaller
/// first); a crossing at a vertex is listed by both its edges.
std::vector<CircleHit> CircleHits(const Polygon& polygon, const Vec2& c_B, double r);

/// The pose with hull edge i -> j on the ground, the object above it and its CoM at
/// x = start_x.
Vec3 RestingPose(const Polygon& polygon, const Vec2& com_B, int i, int j, double start_x);

}  // namespace tippick::quasistatic
