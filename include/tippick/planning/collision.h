#pragma once
/// Collision checking of the object, the fingers and the gripper body against a
/// scene's obstacles and the ground (FCL underneath; no FCL type in this header).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "tippick/geometry/polygon.h"
#include "tippick/planning/plan.h"
#include "tippick/planning/scene.h"
#include "tippick/types.h"

namespace tippick {

/// The gripper body beyond the finger tips, in the plane of motion: a fork. A bar of
/// `bar_thickness` runs parallel to the finger line at `standoff` from it, on the
/// side of the line away from the object's CoM, and spans the two fingers plus one
/// finger radius at each end; a shaft as wide as a finger joins each finger to the
/// bar. With the two finger discs this is everything GripperBodyCollides checks.
struct GripperGeometry {
  double standoff = 0.02;       ///< m, from the finger line to the near side of the bar, >= 0
  double bar_thickness = 0.01;  ///< m, the bar's extent away from the finger line, > 0
};

/// Which part of the pick a collision involves.
enum class CollisionPart { kNone, kObject, kFinger1, kFinger2, kGripperBody };

/// "none", "object", "finger1", "finger2", "gripper body".
const char* ToString(CollisionPart part);

/// The first collision found at a waypoint; converts to true when there is one.
struct WaypointCollision {
  CollisionPart part = CollisionPart::kNone;
  bool ground = false;   ///< the part hits the ground (the gripper body only)
  std::string obstacle;  ///< name of the obstacle hit; empty for the ground or none
  explicit operator bool() const { return part != CollisionPart::kNone; }
  /// "finger1 hits obstacle 'wall'", "gripper body hits the ground", or "no collision".
  std::string Describe() const;
};

/// A scene's obstacles, ready for queries. All queries are planar, world frame, metres.
///
/// Each obstacle is split into convex pieces and extruded to a thin prism; query
/// shapes are extruded thinner, so a 3D overlap is exactly a planar one. Shapes that
/// touch with no gap may or may not count as colliding: keep a margin. The ground
/// (y <= 0) is checked only for the gripper's bar and shafts; the planner keeps
/// object vertices at y >= 0 and fingers at y >= their radius itself. Queries are
/// const and may run concurrently.
class CollisionWorld {
 public:
  /// The bare ground.
  CollisionWorld();
  explicit CollisionWorld(const Scene& scene);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  int obstacle_count() const;

  /// Does a finger disc of `radius` (>= 0) centred at p_W overlap an obstacle?
  bool FingerCollides(const Vec2& p_W, double radius) const;

  /// Distance (m) from the finger disc to the nearest obstacle; +infinity with no
  /// obstacles. Negative when the disc overlaps one: then it is FCL's penetration
  /// estimate, and only its sign is dependable.
  double FingerClearance(const Vec2& p_W, double radius) const;

  /// Does the object polygon `body` (body frame) at `pose` (x, y, theta) overlap an
  /// obstacle? The convex split of `body` is computed on first use and cached.
  bool ObjectCollides(const Polygon& body, const Vec3& pose) const;

  /// Does the gripper (finger discs of `finger_radius`, shafts and bar, see
  /// GripperGeometry) overlap an obstacle, or its bar or shafts the ground? Throws
  /// InputError(kInvalidData) when the fingers coincide or `gripper` has a bad
  /// size. The bar goes on the side of
  /// the finger line away from p_WCom; when p_WCom is on that line, to the left of
  /// the direction from finger 1 to finger 2.
  bool GripperBodyCollides(const std::array<Vec2, 2>& fingers, const Vec2& p_WCom,
                           double finger_radius, const GripperGeometry& gripper) const;

  /// Checks one waypoint of `plan`: the object (plan.polygon at the waypoint's pose),
  /// each finger (plan.finger_radius) and the gripper body, in that order, and reports
  /// the first collision. Throws InputError(kInvalidData) when plan.polygon is not a
  /// valid polygon.
  WaypointCollision WaypointCollides(const Plan& plan, const Waypoint& waypoint,
                                     const GripperGeometry& gripper) const;

  /// The plan's first colliding waypoint as "at waypoint K the ..." (Describe), or
  /// empty when every waypoint is clear.
  std::string FirstCollision(const Plan& plan, const GripperGeometry& gripper) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tippick
