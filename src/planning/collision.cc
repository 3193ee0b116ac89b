#include "tippick/planning/collision.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <list>
#include <mutex>
#include <utility>

#include "tippick/errors.h"

namespace tippick {
namespace {

// Obstacles are prisms |z| <= kObstacleHalfDepth; everything tested against them is
// thinner and centred on z = 0, so two shapes overlap in 3D exactly when their
// sections at z = 0 overlap, and no two faces are ever coplanar.
constexpr double kObstacleHalfDepth = 0.05;
constexpr double kQueryHalfDepth = 0.025;
// Distinct object polygons whose convex split is kept (a planner uses one).
constexpr std::size_t kBodyCacheSize = 8;

constexpr int kNoHit = -1;
constexpr int kGroundHit = -2;

using Geometry = std::shared_ptr<const fcl::CollisionGeometryd>;

struct Box2 {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = Vec2::Constant(-std::numeric_limits<double>::infinity());

  void Add(const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool Overlaps(const Box2& other, double pad) const {
    return lo.x() <= other.hi.x() + pad && other.lo.x() <= hi.x() + pad &&
           lo.y() <= other.hi.y() + pad && other.lo.y() <= hi.y() + pad;
  }
  // Distance from p to the box (0 inside): a lower bound of p's distance to its content.
  double Distance(const Vec2& p) const {
    const Vec2 d = (lo - p).cwiseMax(p - hi).cwiseMax(Vec2::Zero());
    return d.norm();
  }
};

Box2 BoxOf(const std::vector<Vec2>& points) {
  Box2 box;
  for (const Vec2& p : points) box.Add(p);
  return box;
}

// The convex CCW polygon extruded to |z| <= half_depth, faces wound outward.
Geometry MakePrism(const std::vector<Vec2>& ccw, double half_depth) {
  const int n = static_cast<int>(ccw.size());
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  for (const Vec2& v : ccw) vertices->emplace_back(v.x(), v.y(), -half_depth);
  for (const Vec2& v : ccw) vertices->emplace_back(v.x(), v.y(), half_depth);
  auto faces = std::make_shared<std::vector<int>>();
  faces->push_back(n);  // top, CCW seen from +z
  for (int i = 0; i < n; ++i) faces->push_back(n + i);
  faces->push_back(n);  // bottom, CCW seen from -z
  for (int i = n - 1; i >= 0; --i) faces->push_back(i);
  for (int i = 0; i < n; ++i) {  // sides: edge i, then up
    const int j = (i + 1) % n;
    faces->insert(faces->end(), {4, i, j, n + j, n + i});
  }
  auto prism = std::make_shared<fcl::Convexd>(vertices, n + 2, faces);
  prism->computeLocalAABB();
  return prism;
}

struct Piece {
  std::vector<Vec2> vertices;  ///< CCW, in the frame of its owner
  Box2 box;
  Geometry prism;
};

std::vector<Piece> MakePieces(const Polygon& polygon, double half_depth) {
  std::vector<Piece> pieces;
  for (std::vector<Vec2>& vertices : ConvexPartition(polygon)) {
    Piece piece{std::move(vertices), {}, nullptr};
    piece.box = BoxOf(piece.vertices);
    piece.prism = MakePrism(piece.vertices, half_depth);
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

struct ObstacleShape {
  std::string name;
  Box2 box;
  std::vector<Piece> pieces;
};

// An object polygon split once; keyed by the vertex list it was asked for with.
struct BodyShape {
  std::vector<Vec2> key;
  std::vector<Piece> pieces;
};

fcl::Transform3d PlanarTransform(const Vec2& p, double theta) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = fcl::AngleAxisd(theta, fcl::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = fcl::Vector3d(p.x(), p.y(), 0.0);
  return X;
}

bool Overlap(const fcl::CollisionGeometryd& a, const fcl::Transform3d& X_WA,
             const fcl::CollisionGeometryd& b, const fcl::Transform3d& X_WB) {
  const fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&a, X_WA, &b, X_WB, request, result);
  return result.isCollision();
}

}  // namespace

struct CollisionWorld::Impl {
  std::vector<ObstacleShape> obstacles;
  fcl::Halfspaced ground{fcl::Vector3d::UnitY(), 0.0};  // y <= 0

  mutable std::mutex cache_mutex;
  mutable std::list<std::shared_ptr<const BodyShape>> body_cache;  // most recent first

  // A shape with world box `box`, posed at X_WS, against every obstacle piece near it.
  int FirstHit(const fcl::CollisionGeometryd& shape, const fcl::Transform3d& X_WS,
               const Box2& box) const {
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      if (!obstacles[i].box.Overlaps(box, 0.0)) continue;
      for (const Piece& piece : obstacles[i].pieces) {
        if (piece.box.Overlaps(box, 0.0) &&
            Overlap(shape, X_WS, *piece.prism, fcl::Transform3d::Identity())) {
          return static_cast<int>(i);
        }
      }
    }
    return kNoHit;
  }

  int FingerHit(const Vec2& p_W, double radius) const {
    if (!(radius >= 0.0) || !std::isfinite(radius)) {
      ThrowInvalidData("collision: finger radius must be finite and >= 0");
    }
    const fcl::Sphered disc(radius);
    Box2 box;
    box.Add(p_W - Vec2::Constant(radius));
    box.Add(p_W + Vec2::Constant(radius));
    return FirstHit(disc, PlanarTransform(p_W, 0.0), box);
  }

  std::shared_ptr<const BodyShape> Body(const std::vector<Vec2>& key,
                                        const Polygon* polygon) const {
    {
      const std::lock_guard<std::mutex> lock(cache_mutex);
      for (auto it = body_cache.begin(); it != body_cache.end(); ++it) {
        if ((*it)->key == key) {
          body_cache.splice(body_cache.begin(), body_cache, it);
          return body_cache.front();
        }
      }
    }
    auto body = std::make_shared<BodyShape>();
    body->key = key;
    body->pieces = MakePieces(polygon != nullptr ? *polygon : Polygon(key), kQueryHalfDepth);
    const std::lock_guard<std::mutex> lock(cache_mutex);
    body_cache.push_front(body);
    if (body_cache.size() > kBodyCacheSize) body_cache.pop_back();
    return body;
  }

  int ObjectHit(const BodyShape& body, const Vec3& pose) const {
    const fcl::Transform3d X_WB = PlanarTransform(pose.head<2>(), pose.z());
    for (const Piece& piece : body.pieces) {
      Box2 box;
      for (const Vec2& v : piece.vertices) box.Add(ToWorld(pose, v));
      const int hit = FirstHit(*piece.prism, X_WB, box);
      if (hit != kNoHit) return hit;
    }
    return kNoHit;
  }

  int GripperHit(const std::array<Vec2, 2>& fingers, const Vec2& p_WCom, double finger_radius,
                 const GripperGeometry& gripper) const;
};

int CollisionWorld::Impl::GripperHit(const std::array<Vec2, 2>& fingers, const Vec2& p_WCom,
                                     double finger_radius, const GripperGeometry& gripper) const {
  if (!(gripper.standoff >= 0.0) || !std::isfinite(gripper.standoff) ||
      !(gripper.bar_thickness > 0.0) || !std::isfinite(gripper.bar_thickness)) {
    ThrowInvalidData("collision: gripper standoff must be >= 0 and bar thickness > 0");
  }
  const Vec2 span = fingers[1] - fingers[0];
  const double length = span.norm();
  if (!(length > 0.0)) ThrowInvalidData("collision: the two fingers are at the same point");
  const Vec2 along = span / length;
  const Vec2 left(-along.y(), along.x());
  const double com_side = Cross(span, p_WCom - fingers[0]);
  const Vec2 away = com_side > 1e-12 * length * (p_WCom - fingers[0]).norm() ? Vec2(-left) : left;
  const double angle = std::atan2(along.y(), along.x());

  for (int i = 0; i < 2; ++i) {
    const int hit = FingerHit(fingers[i], finger_radius);
    if (hit != kNoHit) return hit;
  }

  // Boxes: x along the finger line, y across it, z through the plane.
  struct Part {
    Vec2 centre;
    double size_along, size_across;
  };
  std::vector<Part> parts;
  const Vec2 mid = 0.5 * (fingers[0] + fingers[1]);
  parts.push_back({mid + (gripper.standoff + 0.5 * gripper.bar_thickness) * away,
                   length + 2.0 * finger_radius, gripper.bar_thickness});
  if (gripper.standoff > 0.0 && finger_radius > 0.0) {
    for (const Vec2& finger : fingers) {
      parts.push_back(
          {finger + 0.5 * gripper.standoff * away, 2.0 * finger_radius, gripper.standoff});
    }
  }
  for (const Part& part : parts) {
    Box2 bounds;
    for (double sa : {-0.5, 0.5}) {
      for (double sc : {-0.5, 0.5}) {
        bounds.Add(part.centre + sa * part.size_along * along + sc * part.size_across * left);
      }
    }
    if (bounds.lo.y() >= 0.0 && obstacles.empty()) continue;  // nothing it could touch
    const fcl::Boxd box(part.size_along, part.size_across, 2.0 * kQueryHalfDepth);
    const fcl::Transform3d X_WP = PlanarTransform(part.centre, angle);
    if (bounds.lo.y() < 0.0 && Overlap(box, X_WP, ground, fcl::Transform3d::Identity())) {
      return kGroundHit;
    }
    const int hit = FirstHit(box, X_WP, bounds);
    if (hit != kNoHit) return hit;
  }
  return kNoHit;
}

const char* ToString(CollisionPart part) {
  switch (part) {
    case CollisionPart::kNone:
      return "none";
    case CollisionPart::kObject:
      return "object";
    case CollisionPart::kFinger1:
      return "finger1";
    case CollisionPart::kFinger2:
      return "finger2";
    case CollisionPart::kGripperBody:
      return "gripper body";
  }
  return "?";
}

std::string WaypointCollision::Describe() const {
  if (part == CollisionPart::kNone) return "no collision";
  const std::string what = ground ? "the ground" : "obstacle '" + obstacle + "'";
  return std::string(ToString(part)) + " hits " + what;
}

CollisionWorld::CollisionWorld() : CollisionWorld(Scene{}) {}

CollisionWorld::CollisionWorld(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  for (const Obstacle& obstacle : scene.obstacles) {
    ObstacleShape shape{obstacle.name, BoxOf(obstacle.polygon.vertices()),
                        MakePieces(obstacle.polygon, kObstacleHalfDepth)};
    impl_->obstacles.push_back(std::move(shape));
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

int CollisionWorld::obstacle_count() const { return static_cast<int>(impl_->obstacles.size()); }

bool CollisionWorld::FingerCollides(const Vec2& p_W, double radius) const {
  return impl_->FingerHit(p_W, radius) != kNoHit;
}

double CollisionWorld::FingerClearance(const Vec2& p_W, double radius) const {
  if (!(radius >= 0.0) || !std::isfinite(radius)) {
    ThrowInvalidData("collision: finger radius must be finite and >= 0");
  }
  const fcl::Sphered disc(radius);
  const fcl::Transform3d X_WF = PlanarTransform(p_W, 0.0);
  fcl::DistanceRequestd request;
  request.enable_signed_distance = true;
  // The default 1e-6 stops GJK up to a micrometre early; planning margins want better.
  request.distance_tolerance = 1e-9;
  double best = std::numeric_limits<double>::infinity();
  for (const ObstacleShape& obstacle : impl_->obstacles) {
    if (obstacle.box.Distance(p_W) - radius >= best) continue;
    for (const Piece& piece : obstacle.pieces) {
      if (piece.box.Distance(p_W) - radius >= best) continue;
      fcl::DistanceResultd result;
      fcl::distance(&disc, X_WF, piece.prism.get(), fcl::Transform3d::Identity(), request, result);
      best = std::min(best, result.min_distance);
    }
  }
  return best;
}

bool CollisionWorld::ObjectCollides(const Polygon& body, const Vec3& pose) const {
  return impl_->ObjectHit(*impl_->Body(body.vertices(), &body), pose) != kNoHit;
}

bool CollisionWorld::GripperBodyCollides(const std::array<Vec2, 2>& fingers, const Vec2& p_WCom,
                                         double finger_radius,
                                         const GripperGeometry& gripper) const {
  return impl_->GripperHit(fingers, p_WCom, finger_radius, gripper) != kNoHit;
}

std::string CollisionWorld::FirstCollision(const Plan& plan, const GripperGeometry& gripper) const {
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k) {
    const WaypointCollision hit = WaypointCollides(plan, plan.waypoints[k], gripper);
    if (hit) return "at waypoint " + std::to_string(k) + " the " + hit.Describe();
  }
  return "";
}

WaypointCollision CollisionWorld::WaypointCollides(const Plan& plan, const Waypoint& waypoint,
                                                   const GripperGeometry& gripper) const {
  const auto report = [this](CollisionPart part, int hit) {
    if (hit == kGroundHit) return WaypointCollision{part, true, ""};
    return WaypointCollision{part, false, impl_->obstacles[hit].name};
  };
  int hit = impl_->ObjectHit(*impl_->Body(plan.polygon, nullptr), waypoint.object_pose);
  if (hit != kNoHit) return report(CollisionPart::kObject, hit);
  for (int i = 0; i < 2; ++i) {
    hit = impl_->FingerHit(waypoint.fingers[i], plan.finger_radius);
    if (hit != kNoHit)
      return report(i == 0 ? CollisionPart::kFinger1 : CollisionPart::kFinger2, hit);
  }
  const Vec2 p_WCom = ToWorld(waypoint.object_pose, plan.com);
  hit = impl_->GripperHit(waypoint.fingers, p_WCom, plan.finger_radius, gripper);
  if (hit != kNoHit) return report(CollisionPart::kGripperBody, hit);
  return {};
}

void ValidateSceneStart(const Scene& scene, const Polygon& object_world_at_start) {
  for (const Obstacle& obstacle : scene.obstacles) {
    Scene alone;
    alone.obstacles.push_back(obstacle);
    if (CollisionWorld(alone).ObjectCollides(object_world_at_start, Vec3::Zero())) {
      ThrowInvalidData("scene: obstacle '" + obstacle.name + "' overlaps the object's start pose");
    }
  }
}

}  // namespace tippick
