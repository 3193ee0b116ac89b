// Calibration of the MuJoCo contact model against closed-form mechanics, with the
// default SimulationSettings (docs/simulation.md records the numbers).

#include <algorithm>
#include <cmath>
#include <string>
#include <cstdio>

#include <catch2/catch.hpp>

#include "tippick/errors.h"
#include "tippick/io/object_file.h"
#include "tippick/planning/analytic_planner.h"
#include "tippick/simulation/physics.h"
#include "tippick/simulation/physics_scene.h"

namespace tippick {
namespace {

constexpr double kG = kStandardGravity;

// An axis-aligned box resting on its bottom edge, body origin at its bottom centre.
SceneObject Box(double width, double height, double mass) {
  SceneObject box;
  box.polygon = {{-width / 2, 0}, {width / 2, 0}, {width / 2, height}, {-width / 2, height}};
  box.com = Vec2(0, height / 2);
  box.mass = mass;
  return box;
}

// Gravity of a slope that descends towards +x at `angle` (rad), in the slope's frame.
Vec2 SlopeGravity(double angle) { return Vec2(kG * std::sin(angle), -kG * std::cos(angle)); }

struct SlopeRun {
  double creep = 0;    // m along the slope between settle and end
  double rotation = 0; // rad
};

SlopeRun RunSlope(double angle_deg, double mu, double seconds) {
  SceneSpec spec;
  spec.object = Box(0.06, 0.02, 0.2);
  spec.mu_ground = mu;
  spec.gravity = SlopeGravity(angle_deg * kPi / 180);
  PhysicsScene scene(spec, SimulationSettings{});
  scene.Advance(0.2);
  const Vec3 start = scene.ObjectPose();
  scene.Advance(seconds);
  const Vec3 end = scene.ObjectPose();
  return {end.x() - start.x(), end.z() - start.z()};
}

TEST_CASE("a block on a slope below its friction angle holds", "[simulation][calibration]") {
  // mu 0.5: friction angle 26.57 deg. 20 deg is 73 %, 25 deg 93 % of the friction limit.
  for (const double angle : {10.0, 20.0, 25.0}) {
    const SlopeRun run = RunSlope(angle, 0.5, 10.0);
    std::printf("slope %.0f deg, mu 0.5: creep %.3g m in 10 s\n", angle, run.creep);
    INFO("slope " << angle << " deg: creep " << run.creep << " m in 10 s");
    CHECK(std::abs(run.creep) < 1e-3);
    CHECK(std::abs(run.rotation) < 1e-3);
  }
}

TEST_CASE("a block on a slope above its friction angle slides at g (sin a - mu cos a)",
          "[simulation][calibration]") {
  const double mu = 0.5;
  for (const double angle_deg : {30.0, 35.0}) {
    const double a = angle_deg * kPi / 180;
    const double accel = kG * (std::sin(a) - mu * std::cos(a));
    SceneSpec spec;
    spec.object = Box(0.06, 0.02, 0.2);
    spec.mu_ground = mu;
    spec.gravity = SlopeGravity(a);
    PhysicsScene scene(spec, SimulationSettings{});
    const double t0 = 0.5, t1 = 1.5;
    scene.Advance(t0);
    const double x0 = scene.ObjectPose().x(), v0 = scene.ObjectVelocity().x();
    scene.Advance(t1 - t0);
    const double travel = scene.ObjectPose().x() - x0;
    const double expected = v0 * (t1 - t0) + accel * (t1 - t0) * (t1 - t0) / 2;
    std::printf("slope %.0f deg, mu 0.5: slid %.4f m in 1 s, closed form %.4f m\n", angle_deg,
                travel, expected);
    INFO("slid " << travel << " m, closed form " << expected << " m");
    CHECK(travel > 0.01);
    CHECK(travel == Approx(expected).epsilon(0.03));
    // Sliding makes MuJoCo's soft contacts chatter (docs/simulation.md): the block
    // rocks by a few hundredths of a radian but does not tip.
    std::printf("  rotation while sliding: %.3g rad\n", scene.ObjectPose().z());
    CHECK(std::abs(scene.ObjectPose().z()) < 0.1);
  }
}

// A box 50 mm wide and 100 mm tall pushed horizontally at 90 mm on its left side: it
// tips about its right bottom corner once F h > m g w / 2, before friction gives way
// (mu m g = 1.18 N > F_tip = 0.545 N).
constexpr double kBoxW = 0.05, kBoxH = 0.10, kBoxM = 0.2, kPushH = 0.09, kBoxMu = 0.6;
const double kTipForce = kBoxM * kG * (kBoxW / 2) / kPushH;

struct PushRun {
  double rotation = 0;  // rad, CW negative
  double corner_slide = 0;  // m, the pivot corner along the ground
};

PushRun Push(double force, double seconds) {
  SceneSpec spec;
  spec.object = Box(kBoxW, kBoxH, kBoxM);
  spec.mu_ground = kBoxMu;
  PhysicsScene scene(spec, SimulationSettings{});
  scene.Advance(0.2);
  const Vec2 corner_B(kBoxW / 2, 0);
  auto corner = [&] {
    const Vec3 p = scene.ObjectPose();
    return Vec2(Rotate(p.z(), corner_B) + p.head<2>());
  };
  const Vec2 c0 = corner();
  scene.SetObjectForce(Vec2(-kBoxW / 2, kPushH), Vec2(force, 0));
  // The corner's slide is taken while it tips (up to 0.3 rad), not after it falls.
  PushRun run;
  const double end = scene.time() + seconds;
  while (scene.time() < end) {
    scene.Step();
    if (scene.ObjectPose().z() > -0.3) run.corner_slide = corner().x() - c0.x();
  }
  run.rotation = scene.ObjectPose().z();
  return run;
}

TEST_CASE("a box pushed high on its side stays below the tipping force and tips above it",
          "[simulation][calibration]") {
  const PushRun below = Push(0.97 * kTipForce, 2.0);
  const PushRun above = Push(1.03 * kTipForce, 2.0);
  std::printf("push 0.97 F_tip: rotation %.3g rad, corner slide %.3g m; 1.03 F_tip: rotation "
              "%.3g rad, corner slide %.3g m\n",
              below.rotation, below.corner_slide, above.rotation, above.corner_slide);
  CHECK(std::abs(below.rotation) < 2e-3);
  CHECK(std::abs(below.corner_slide) < 1e-4);
  CHECK(above.rotation < -0.1);  // tipped clockwise over the right corner
  CHECK(std::abs(above.corner_slide) < 1e-3);  // about its corner, not sliding
}

TEST_CASE("a box pushed with a slowly rising force tips at m g w / (2 h)",
          "[simulation][calibration]") {
  SceneSpec spec;
  spec.object = Box(kBoxW, kBoxH, kBoxM);
  spec.mu_ground = kBoxMu;
  PhysicsScene scene(spec, SimulationSettings{});
  scene.Advance(0.2);
  const double rate = 0.1;  // N/s: quasistatic
  double onset = -1;
  const double t0 = scene.time();
  const double x0 = scene.ObjectPose().x();
  while (scene.time() - t0 < 10) {
    const double f = rate * (scene.time() - t0);
    scene.SetObjectForce(Vec2(-kBoxW / 2, kPushH), Vec2(f, 0));
    scene.Step();
    if (scene.ObjectPose().z() < -2e-3) {
      onset = f;
      break;
    }
  }
  const Vec3 pose = scene.ObjectPose();
  const double corner_x = Rotate(pose.z(), Vec2(kBoxW / 2, 0)).x() + pose.x();
  std::printf("rising push: tip onset (2 mrad) at %.4f N, closed form %.4f N; corner moved %.3g m\n",
              onset, kTipForce, corner_x - (x0 + kBoxW / 2));
  REQUIRE(onset > 0);
  CHECK(onset == Approx(kTipForce).epsilon(0.03));
  CHECK(std::abs(corner_x - (x0 + kBoxW / 2)) < 1e-3);
}

// The last waypoint of a verified pick of the beverage container (every waypoint passes
// the planner's equilibrium test): finger 1 under the object, finger 2 above, no ground.
struct HeldGrasp {
  SceneSpec spec;
  Plan plan;
};

HeldGrasp ContainerGrasp(double mu_finger_scale) {
  const ObjectModel object = ReadObjectFile(
      std::string(TIPPICK_SOURCE_DATA_DIR) + "/objects/beverage_container.yaml", BundledSurfaces());
  PlanningProblem problem(object, GripperSpec{0.059, 0.004});
  problem.mu_ground = 0.9;
  problem.mu_finger = 0.5;
  HeldGrasp grasp{SceneSpec{}, PlanAnalytic(problem)};
  REQUIRE(grasp.plan.status == PlanStatus::kSolved);
  const Waypoint& w = grasp.plan.waypoints.back();
  PhysicalPerturbation perturbation;
  perturbation.mu_finger_scale = mu_finger_scale;
  grasp.spec = SceneOfPlan(grasp.plan, perturbation);
  grasp.spec.ground = false;
  grasp.spec.object.pose = w.object_pose;
  grasp.spec.fingers.clear();
  for (const PlanContact& c : w.contacts) {
    REQUIRE(c.with != Body::kGround);
    grasp.spec.fingers.push_back(c.point - grasp.plan.finger_radius * c.normal);
  }
  REQUIRE(grasp.spec.fingers.size() == 2);
  return grasp;
}

// Largest displacement of a polygon vertex between two poses.
double Drift(const std::vector<Vec2>& polygon, const Vec3& a, const Vec3& b) {
  double worst = 0;
  for (const Vec2& v : polygon)
    worst = std::max(worst, (Rotate(a.z(), v) + a.head<2>() - Rotate(b.z(), v) - b.head<2>()).norm());
  return worst;
}

TEST_CASE("an object held in a verified two-finger equilibrium grasp does not slip out",
          "[simulation][calibration]") {
  const HeldGrasp grasp = ContainerGrasp(1.0);
  PhysicsScene scene(grasp.spec, SimulationSettings{});
  // The object's pose in the frame of the fingers as they are (finger 1 at the origin,
  // x towards finger 2): the compliant mount lets the whole grasp sag under the load
  // (docs/simulation.md), which is not a slip.
  auto in_fingers = [&](const Vec3& world) {
    const Vec2 c1 = scene.FingerPosition(0), d = scene.FingerPosition(1) - c1;
    const double phi = std::atan2(d.y(), d.x());
    return Vec3(Vec2(Rotate(-phi, world.head<2>() - c1)).x(), Vec2(Rotate(-phi, world.head<2>() - c1)).y(),
                world.z() - phi);
  };
  // The finger centres in the object's frame: what the replay judges slip by.
  auto centres_in_object = [&]() {
    const Vec3 pose = scene.ObjectPose();
    std::array<Vec2, 2> out;
    for (int i = 0; i < 2; ++i)
      out[static_cast<std::size_t>(i)] = Rotate(-pose.z(), Vec2(scene.FingerPosition(i) - pose.head<2>()));
    return out;
  };
  const std::array<Vec2, 2> seated = centres_in_object();  // as the plan has them
  const Vec3 start = in_fingers(grasp.spec.object.pose);
  scene.Advance(0.5);  // the soft contacts and the mount take up the load
  const Vec3 loaded = in_fingers(scene.ObjectPose());
  const std::array<Vec2, 2> taken_up = centres_in_object();
  const double sag = Drift(grasp.plan.polygon, scene.ObjectPose(), grasp.spec.object.pose);
  scene.Advance(5.0);
  const double settle = Drift(grasp.plan.polygon, loaded, start);
  const double creep = Drift(grasp.plan.polygon, in_fingers(scene.ObjectPose()), loaded);
  const double seat = std::max((taken_up[0] - seated[0]).norm(), (taken_up[1] - seated[1]).norm());
  std::printf("held grasp: the grasp sags %.3g m, the object settles %.3g m (hull) into the fingers, their "
              "centres move %.3g m on it, then it creeps %.3g m in 5 s\n", sag, settle, seat, creep);
  // This grasp holds a cantilever: the CoM 60 mm beyond fingers stacked 5 mm apart needs
  // ~40 N between them, which opens the 1e5 N/m gripper by 0.4 mm and turns the object
  // 24 mrad into its seat: 3.2 mm at the far hull vertices, 125 mm off (fingers that
  // only slide, SimulationSettings::fingers_turn false: 2.7 mm), while the finger
  // centres move 1.5 mm on the object; kinematic (rigid) fingers: 0.41 mm, then 1 mm of
  // creep. The replay judges slip by the finger centres on the object, against its
  // 3 mm limit; 4 mm at the far vertices is a turn of 32 mrad.
  CHECK(seat < SimulationSettings{}.grasp_slip_limit);
  CHECK(settle < 4e-3);
  CHECK(creep < 2e-3);
  const ContactReport contacts = scene.Contacts();
  CHECK(contacts.finger_contacts[0] > 0);
  CHECK(contacts.finger_contacts[1] > 0);
}

TEST_CASE("the compliant mount turns the gripper by the load's moment over its rotation stiffness",
          "[simulation][calibration]") {
  // At rest the springs carry the contact forces, acting at the contact points: the
  // fingers turn with the gripper and pass it the torque of their friction about their
  // centres (SimulationSettings::fingers_turn). The forces' moment M about the fingers'
  // midpoint turns the finger line by M / K, K = mount_rotation_stiffness, or
  // mount_stiffness d^2 / 2 for the two finger springs alone (K = 0); the spacing spring
  // acts along the line and adds none.
  const HeldGrasp grasp = ContainerGrasp(1.0);
  const Vec2 f1 = grasp.spec.fingers[0], f2 = grasp.spec.fingers[1];
  const double d = (f2 - f1).norm();
  const double weight = grasp.spec.object.mass * kG;
  // After 2 s at rest: the finger line's turn, and the contact forces' moment (CCW)
  // about the fingers' midpoint, taken at the finger centres and at the contact points.
  struct Held {
    double turn = 0, at_centres = 0, at_contacts = 0;
    Vec2 force = Vec2::Zero();
    double spin = 0;
  };
  const auto hold = [&](const SimulationSettings& settings) {
    PhysicsScene scene(grasp.spec, settings);
    scene.Advance(2.0);
    Held h;
    const Vec2 now = scene.FingerPosition(1) - scene.FingerPosition(0);
    h.turn = std::atan2(Cross(f2 - f1, now), (f2 - f1).dot(now));
    const Vec2 middle = 0.5 * (scene.FingerPosition(0) + scene.FingerPosition(1));
    const ContactReport contacts = scene.Contacts();
    for (int i = 0; i < 2; ++i) {
      h.at_centres += Cross(scene.FingerPosition(i) - middle, Vec2(-contacts.finger_force[i]));
      h.at_contacts -= contacts.finger_torque[i];
      h.force += contacts.finger_force[i];
    }
    h.at_contacts += h.at_centres;
    h.spin = scene.ObjectVelocity().z();
    return h;
  };
  struct Case {
    double rotation_stiffness;
    double expected_k;
  };
  const SimulationSettings defaults;
  for (const Case c : {Case{0.0, defaults.mount_stiffness * d * d / 2}, Case{defaults.mount_rotation_stiffness,
                       defaults.mount_rotation_stiffness}, Case{30.0, 30.0}}) {
    SimulationSettings settings;
    settings.mount_rotation_stiffness = c.rotation_stiffness;
    const Held h = hold(settings);
    // The fingers carry the whole weight.
    CHECK((h.force - Vec2(0, weight)).norm() < 0.01 * weight);
    std::printf("mount rotation stiffness %.3g N m/rad (d = %.1f mm): turned %.4g rad, M / K = %.4g rad\n",
                c.expected_k, d * 1e3, h.turn, h.at_contacts / c.expected_k);
    REQUIRE(std::abs(h.at_contacts) > 0.05);
    CHECK(std::abs(h.spin) < 1e-3);
    CHECK(h.turn == Approx(h.at_contacts / c.expected_k).epsilon(0.01));
  }
  // Fingers that only slide send their friction torque to the world: the gripper then
  // turns by the moment of the forces at the finger centres alone, about 7 % less.
  SimulationSettings sliding;
  sliding.fingers_turn = false;
  const Held h = hold(sliding);
  const double k = sliding.mount_rotation_stiffness;
  std::printf("fingers that only slide: turned %.4g rad, at the centres M / K = %.4g, at the contacts %.4g rad\n",
              h.turn, h.at_centres / k, h.at_contacts / k);
  CHECK(h.turn == Approx(h.at_centres / k).epsilon(0.01));
  CHECK(std::abs(h.at_contacts - h.at_centres) > 0.03 * std::abs(h.at_centres));
}

TEST_CASE("a mount too stiff for the timestep is refused, not integrated into a blow-up",
          "[simulation][calibration]") {
  // Two fingers 22 mm apart (the DVD's): across their line the mount's turn is a
  // relative stiffness 2 K / d^2 on the 0.1 kg fingers. At K = 50 N m/rad that is
  // w h = 0.72 at the 0.5 ms step, at K = 70 0.85: past the 0.75 the scene accepts.
  SceneSpec spec;
  spec.object = Box(0.014, 0.1, 0.075);
  spec.fingers = {Vec2(-0.011, 0.05), Vec2(0.011, 0.05)};
  SimulationSettings settings;
  settings.mount_rotation_stiffness = 50.0;
  CHECK_NOTHROW(PhysicsScene(spec, settings));
  settings.mount_rotation_stiffness = 70.0;
  CHECK_THROWS_AS(PhysicsScene(spec, settings), InputError);
  settings = SimulationSettings{};
  settings.spacing_stiffness = 3.0e5;  // the distance mode: w h = 1.22
  CHECK_THROWS_AS(PhysicsScene(spec, settings), InputError);
}

TEST_CASE("the same grasp with frictionless fingers lets go", "[simulation][calibration]") {
  // (Low but non-zero friction is not enough: the container's 2.7 degree taper wedges
  // between rigid fingers once friction exceeds tan 2.7 deg = 0.047.)
  const HeldGrasp grasp = ContainerGrasp(0.0);
  PhysicsScene scene(grasp.spec, SimulationSettings{});
  scene.Advance(1.0);
  CHECK(Drift(grasp.plan.polygon, scene.ObjectPose(), grasp.spec.object.pose) > 0.05);
}

}  // namespace
}  // namespace tippick
