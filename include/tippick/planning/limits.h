#pragma once
/// The physical ranges a plan's numbers must lie in, and the sizes a plan file may
/// have (docs/spec/plan-format.md, "Limits"). Each is named once, with its unit and
/// why; the plan reader refuses what lies outside (naming the field) and VerifyPlan
/// re-checks the physical ones for plans made in code.

#include <cstddef>
#include <cstdint>

namespace tippick::limits {

/// A closed range [lo, hi] of one kind of number, with its unit and reason for messages.
struct Range {
  double lo;
  double hi;
  const char* unit;
  const char* why;
  bool Contains(double v) const { return v >= lo && v <= hi; }  // false for NaN
};

/// Object mass, kg. The gripper picks hand-sized objects (the bundled ones weigh
/// 0.07 to 0.2 kg); MuJoCo refuses bodies near 1e-308 or 1e308 kg.
inline constexpr Range kMass{1e-4, 100.0, "kg", "a hand-sized object, 0.1 g to 100 kg"};

/// Any coordinate of a plan (polygon vertices, CoM, poses, fingers, poles, contact
/// points and normals), m. A tabletop scene; fingers at 1e300 m never arrive in the
/// replay.
inline constexpr Range kCoordinate{-10.0, 10.0, "m", "a tabletop scene, within 10 m of the origin"};

/// Object pose angle, rad: many turns at most, so that its cosine and sine keep
/// their precision (at 1e16 rad they are noise).
inline constexpr Range kAngle{-1000.0, 1000.0, "rad", "at most ~160 turns either way"};

/// Finger distance delta, m: a two-finger hand, 0.1 mm to 1 m.
inline constexpr Range kDelta{1e-4, 1.0, "m", "a two-finger hand, 0.1 mm to 1 m"};

/// Finger radius, m. The planar model's fingers are points, but the replay's are
/// spheres of this radius, and a sphere needs one: from 0.5 mm, thinner than any
/// real finger, to 5 cm.
inline constexpr Range kFingerRadius{0.0005, 0.05, "m", "a finger the replay can build, 0.5 mm to 5 cm"};

/// Coulomb friction coefficients (plan and contacts): 0 to 10, beyond any real pair
/// of materials; 1e100 stalls the replay's contact solver.
inline constexpr Range kFriction{0.0, 10.0, "", "a coefficient of real materials, 0 to 10"};

/// Gravity, m/s^2: from a small moon to several g; 0 leaves nothing to check.
inline constexpr Range kGravity{0.1, 100.0, "m/s^2", "0.1 to 100 m/s^2"};

/// Waypoint times, s from the start. The replay steps 0.5 ms at a time, up to 100
/// times slower (input_limits::kMaxTimeScale, --time-scale), so 600 s is at most
/// 1.2e8 steps; the longest plan the planners make lasts ~86 s.
inline constexpr Range kTime{0.0, 600.0, "s", "a replay of at most 10 minutes"};

/// The time a planner took, s: up to a day.
inline constexpr Range kPlanningTime{0.0, 86400.0, "s", "at most a day"};

/// Waypoints of one plan. The largest plan the planners make has ~2,000; 50,000 hold
/// 150 m of finger travel at rule 5's 3 mm, and keep the parsed file under ~200 MB.
inline constexpr std::size_t kMaxWaypoints = 50'000;

/// Steps of one plan: one step has at least one waypoint.
inline constexpr std::size_t kMaxSteps = kMaxWaypoints;

/// Polygon vertices: a mesh's silhouette is simplified to far fewer; every waypoint
/// check is linear in it.
inline constexpr std::size_t kMaxVertices = 10'000;

/// Contacts listed at one waypoint: the ground at a few vertices and two fingers.
inline constexpr std::size_t kMaxContacts = 16;

/// Plan file size, bytes: 50,000 waypoints take ~25 MB as `tippick plan` writes them.
inline constexpr std::uintmax_t kMaxPlanBytes = 64u << 20;

/// JSON values (numbers, strings, arrays, objects) in one plan file: ~64 a waypoint,
/// which bounds the memory of the parsed document (~50 bytes a value).
inline constexpr std::size_t kMaxJsonValues = kMaxWaypoints * 64;

/// Nesting of a plan file: waypoints[k].contacts[i].point[j] is 5 levels deep.
inline constexpr int kMaxJsonDepth = 8;

/// Bytes of one string (name, reason, planner, ...).
inline constexpr std::size_t kMaxTextBytes = 64u << 10;

/// How far a tip's pole may lie from its pivot vertex's world position at the
/// tip's waypoints, m. The pivot does not slip in the plan's rigid model and the
/// planners set the pole to the pivot's world position, so the two agree up to
/// rounding (~1e-17 m); 1 um is the verifier's length tolerance, the same as for a
/// ground contact on a vertex, far below the 0.1 mm that would show in the replay.
inline constexpr double kPoleTolerance = 1e-6;

}  // namespace tippick::limits
