#pragma once
// MJCF text for a PhysicsScene, generated from its spec (no hand-written model files).

#include <string>
#include <vector>

#include "tippick/geometry/polygon.h"
#include "tippick/simulation/physics_scene.h"

namespace tippick::sim {

/// Names the generated model uses, so the scene can look its parts up.
inline constexpr const char* kObjectBody = "object";
inline constexpr const char* kGroundGeom = "ground";
/// The arm's parts (SceneSpec::arm): bodies, joints, the tendon phi = theta1 + psi, motors.
inline constexpr const char* kArmLink = "link_a";
inline constexpr const char* kArmEndEffector = "end_effector";
inline constexpr const char* kArmTheta1 = "theta1";
inline constexpr const char* kArmPsi = "psi";
inline constexpr const char* kArmPhi = "phi";
inline constexpr const char* kArmMotor1 = "M1";
inline constexpr const char* kArmMotor2 = "M2";
/// Rotor inertia of the fingers' turn joints (kg m^2), FingerDrive::kCompliant with
/// SimulationSettings::fingers_turn: a contact torque of 0.1 N m changes their
/// turn rate by 5e-5 rad/s in a 0.5 ms step, so they follow the gripper as set.
inline constexpr double kFingerTurnArmature = 1.0;

/// Convex pieces of a simple CCW polygon, made of its own vertices: the polygon itself
/// when convex, else CGAL's optimal partition (fewest pieces) up to 40 vertices and its
/// Hertel-Mehlhorn approximation (at most four times the fewest) above.
std::vector<std::vector<Vec2>> ConvexPieces(const Polygon& polygon);

/// Inertia of the object about its CoM in MuJoCo's axes (X = plane x, Y out of the
/// plane, Z = plane y): a uniform lamina of the polygon's shape, `thickness` deep,
/// with its mass placed so that its CoM is `com` (parallel-axis shift from the area
/// centroid when the two differ). Entries of the matrix: XX, YY, ZZ, XY, XZ, YZ.
std::array<double, 6> PrismInertia(const Polygon& polygon, const Vec2& com, double mass,
                                   double thickness);

/// The model: object body "object" (slide x, slide z, hinge about -y so that the
/// hinge angle is the plan's CCW theta), geoms "piece<k>", optional plane "ground",
/// finger bodies "finger<i>" (geoms of the same name) and, for the mocap drive,
/// targets "target<i>"; or, with an arm, its bodies (kArm*) with the finger geoms
/// "finger<i>" on the end-effector. `pieces` receives the number of convex pieces.
std::string BuildMjcf(const SceneSpec& spec, const SimulationSettings& settings, int* pieces);

}  // namespace tippick::sim
