// The direct-drive arm in the MuJoCo scene (SceneSpec::arm): its kinematics against
// DdArmForward, its statics against closed forms (gravity on the links, J^T of a force
// on a finger), and a pick driven by motor torques alone through a PD law on the joint
// trajectory of `tippick trajectory --arm`.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <catch2/catch.hpp>

#include "tippick/errors.h"
#include "tippick/io/arm_file.h"
#include "tippick/io/plan_file.h"
#include "tippick/kinematics/dd_arm.h"
#include "tippick/simulation/physics.h"
#include "tippick/simulation/physics_scene.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick {
namespace {

// A box far from the arm, resting on the ground: the arm touches nothing.
SceneObject FarBox() {
  SceneObject box;
  box.polygon = {{-0.02, 0}, {0.02, 0}, {0.02, 0.04}, {-0.02, 0.04}};
  box.com = Vec2(0, 0.02);
  box.mass = 0.1;
  box.pose = Vec3(1.0, 0, 0);
  return box;
}

// An arm with every offset of the model non-zero, high above the ground.
ArmSpec OffsetArm(const Vec2& q0) {
  ArmSpec a;
  a.arm.link_a = 0.05;
  a.arm.p_WB = Vec2(0.01, 0.2);
  a.arm.p_JF1_E = Vec2(0.003, -0.002);
  a.arm.phi_offset = 0.3;
  a.delta = 0.05;
  a.finger_offset_E = {Vec2(0.004, 0.0), Vec2(-0.004, 0.001)};
  a.end_effector_com_E = Vec2(0.02, 0.005);
  a.q0 = q0;
  return a;
}

SceneSpec ArmScene(const ArmSpec& arm) {
  SceneSpec spec;
  spec.object = FarBox();
  spec.arm = arm;
  return spec;
}

// Finger i's centre by the arm's model: DdArmForward's finger 1, finger 2 delta along
// E's x axis, each plus its offset in E.
Vec2 ModelFinger(const ArmSpec& a, const Vec2& q, int i) {
  const EndEffectorPose pose = DdArmForward(a.arm, q);
  const Vec2 point = pose.p_WF1 + (i == 1 ? Vec2(a.delta * std::cos(pose.phi), a.delta * std::sin(pose.phi))
                                         : Vec2::Zero());
  return point + Rotate(pose.phi, a.finger_offset_E[static_cast<std::size_t>(i)]);
}

// Generalised gravity on (theta1, phi), closed form: link a a uniform rod B to J, the
// end-effector's CoM at J + R(phi) c_E; tau = dV/dq with V = m g y of each.
Vec2 GravityHold(const ArmSpec& a, const Vec2& q, double g) {
  const double phi = q[1] + a.arm.phi_offset;
  const double l = a.arm.link_a;
  const Vec2 c_W = Rotate(phi, a.end_effector_com_E);
  return Vec2(g * l * std::cos(q[0]) * (a.link_mass / 2 + a.end_effector_mass), a.end_effector_mass * g * c_W.x());
}

// Holds the arm at q_hold with a stiff PD law for `seconds`; returns the motors' torques.
Vec2 HoldStill(PhysicsScene& scene, const Vec2& q_hold, double seconds) {
  const double kp = 20.0, kd = 0.1;  // N m/rad, N m s/rad
  const double end = scene.time() + seconds;
  while (scene.time() < end) {
    scene.SetMotorTorques(kp * (q_hold - scene.MotorAngles()) - kd * scene.MotorVelocities());
    scene.Step();
  }
  return scene.AppliedMotorTorques();
}

TEST_CASE("The arm's fingers in MuJoCo are where DdArmForward puts them, at every pose", "[arm-physics]") {
  for (const Vec2& q : {Vec2(0, 0), Vec2(0.7, -1.2), Vec2(2.5, 3.0), Vec2(-1.9, 0.4), Vec2(4.0, -5.0)}) {
    const ArmSpec a = OffsetArm(q);
    const PhysicsScene scene(ArmScene(a), SimulationSettings{});
    INFO("q = (" << q.x() << ", " << q.y() << ")");
    REQUIRE(scene.has_arm());
    REQUIRE(scene.finger_count() == 2);
    CHECK((scene.MotorAngles() - q).norm() < 1e-12);  // the continuous branch: no wrap of 4 or -5 rad
    for (int i = 0; i < 2; ++i) CHECK((scene.FingerPosition(i) - ModelFinger(a, q, i)).norm() < 1e-12);
  }
}

TEST_CASE("The arm refuses finger targets, free fingers, bad masses, limits and torques; a scene without one has no motors", "[arm-physics]") {
  PhysicsScene scene(ArmScene(OffsetArm(Vec2(0.5, 0.5))), SimulationSettings{});
  CHECK_THROWS_AS(scene.SetFingerTarget(0, Vec2::Zero()), std::logic_error);
  SceneSpec both = ArmScene(OffsetArm(Vec2(0.5, 0.5)));
  both.fingers = {Vec2(0, 0.1)};
  CHECK_THROWS_AS(PhysicsScene(both, SimulationSettings{}), InputError);
  ArmSpec massless = OffsetArm(Vec2(0.5, 0.5));
  massless.link_mass = 0;
  CHECK_THROWS_AS(PhysicsScene(ArmScene(massless), SimulationSettings{}), InputError);
  ArmSpec unlimited = OffsetArm(Vec2(0.5, 0.5));
  unlimited.arm.motors.torque_limit = INFINITY;
  CHECK_THROWS_AS(PhysicsScene(ArmScene(unlimited), SimulationSettings{}), InputError);
  CHECK_THROWS_AS(scene.SetMotorTorques(Vec2(NAN, 0)), std::invalid_argument);
  CHECK_THROWS_AS(scene.SetFingerForce(1, Vec2(0, INFINITY)), std::invalid_argument);
  SceneSpec no_arm;
  no_arm.object = FarBox();
  PhysicsScene plain(no_arm, SimulationSettings{});
  CHECK_FALSE(plain.has_arm());
  CHECK_THROWS_AS(plain.SetMotorTorques(Vec2::Zero()), std::logic_error);
  CHECK_THROWS_AS(plain.MotorAngles(), std::logic_error);
}

TEST_CASE("Torques that hold the arm still against gravity are the links' closed form", "[arm-physics]") {
  for (const Vec2& q : {Vec2(0.3, 1.0), Vec2(2.2, -0.6)}) {
    const ArmSpec a = OffsetArm(q);
    PhysicsScene scene(ArmScene(a), SimulationSettings{});
    const Vec2 tau = HoldStill(scene, q, 1.0);
    const Vec2 at = scene.MotorAngles();
    const Vec2 closed = GravityHold(a, at, kStandardGravity);
    std::printf("arm holding at q (%.2f, %.2f): tau (%.6f, %.6f) N m, closed form (%.6f, %.6f), error %.2e N m\n",
                q.x(), q.y(), tau.x(), tau.y(), closed.x(), closed.y(), (tau - closed).norm());
    CHECK(scene.MotorVelocities().norm() < 1e-9);
    CHECK((tau - closed).norm() < 1e-7);
  }
}

TEST_CASE("A force on finger 2 reaches the motors as J^T of its wrench at finger 1", "[arm-physics]") {
  const Vec2 q(1.1, 2.4);
  const ArmSpec a = OffsetArm(q);
  PhysicsScene scene(ArmScene(a), SimulationSettings{});
  const Vec2 f(0.8, -1.5);  // N, on finger 2's centre
  scene.SetFingerForce(1, f);
  const Vec2 tau = HoldStill(scene, q, 1.0);
  const Vec2 at = scene.MotorAngles();
  // Virtual work: f . dc2 = f . dF1 + ((c2 - F1) x f) dphi, so the force's generalised
  // force is J^T (f, (c2 - F1) x f); the motors balance it and gravity.
  const Vec2 f1 = DdArmForward(a.arm, at).p_WF1;
  const Eigen::Vector3d wrench(f.x(), f.y(), Cross(ModelFinger(a, at, 1) - f1, f));
  const Vec2 jt_f = DdArmJacobian(a.arm, at).transpose() * wrench;
  const Vec2 expected = GravityHold(a, at, kStandardGravity) - jt_f;
  std::printf("arm holding a (%.1f, %.1f) N force on finger 2: tau (%.6f, %.6f) N m, gravity - J^T f (%.6f, %.6f), "
              "error %.2e N m\n", f.x(), f.y(), tau.x(), tau.y(), expected.x(), expected.y(), (tau - expected).norm());
  CHECK(scene.MotorVelocities().norm() < 1e-9);
  CHECK((tau - expected).norm() < 1e-7);
}

TEST_CASE("The motors saturate at the torque limit", "[arm-physics]") {
  const ArmSpec a = OffsetArm(Vec2(0.5, 0.5));
  PhysicsScene scene(ArmScene(a), SimulationSettings{});
  scene.SetMotorTorques(Vec2(3.0, -0.2));
  scene.Step();
  CHECK(scene.AppliedMotorTorques().x() == a.arm.motors.torque_limit);
  CHECK(scene.AppliedMotorTorques().y() == Approx(-0.2).margin(1e-15));
  scene.SetMotorTorques(Vec2(-0.1, -7.0));
  scene.Step();
  CHECK(scene.AppliedMotorTorques().y() == -a.arm.motors.torque_limit);
}

// The cylinder's pick planned for the arm (tests/data/plans/README.md), timed in joint
// space by `tippick trajectory --arm data/arms/dd_arm.yaml`.
struct ArmPick {
  Plan plan = ReadPlanFile(std::string(TIPPICK_TEST_DATA_DIR) + "/plans/cylinder_rubber_arm_pick.json");
  DdArm dd = ReadArmFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/arms/dd_arm.yaml");
  PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, dd);
};

// The pick's scene with the arm at the trajectory's start, its fingers r out along
// their first contacts' outward normals (fixed in E: the plan has no regrasp).
SceneSpec ArmPickScene(const ArmPick& pick, double torque_limit) {
  ArmSpec arm;
  arm.arm = pick.timed.arm;
  arm.arm.motors.torque_limit = torque_limit;
  arm.delta = pick.plan.delta;
  arm.q0 = pick.timed.trajectory.Position(0);
  const double phi0 = arm.q0[1] + arm.arm.phi_offset;
  for (int i = 0; i < 2; ++i) {
    const PlanContact* c = FindContact(pick.plan.waypoints.front(), FingerBody(i));
    REQUIRE(c);
    arm.finger_offset_E[static_cast<std::size_t>(i)] = Rotate(-phi0, Vec2(-pick.plan.finger_radius * c->normal));
  }
  SceneSpec spec = SceneOfPlan(pick.plan);
  spec.fingers.clear();
  spec.arm = arm;
  return spec;
}

struct PdRun {
  Vec2 peak = Vec2::Zero();  // largest |applied torque| per motor, N m
  double worst_error = 0;    // rad, largest joint tracking error
  double wall_per_second = 0;  // s of wall time per simulated s (for the notes)
};

// A PD law on the joint trajectory, 0.3 s still at its start, 1 s at its end.
PdRun TrackJoints(PhysicsScene& scene, const Trajectory& joints) {
  const double kp = 20.0, kd = 0.1;  // N m/rad, N m s/rad: 8 kN/m at finger 1 on the 50 mm link
  const double settle = 0.3, hold = 1.0;
  const double end = settle + joints.duration() + hold;
  PdRun run;
  const auto wall = std::chrono::steady_clock::now();
  while (scene.time() < end) {
    const double t = std::clamp(scene.time() - settle, 0.0, joints.duration());
    const Vec2 error = Vec2(joints.Position(t)) - scene.MotorAngles();
    run.worst_error = std::max(run.worst_error, error.cwiseAbs().maxCoeff());
    scene.SetMotorTorques(kp * error + kd * (Vec2(joints.Velocity(t)) - scene.MotorVelocities()));
    scene.Step();
    run.peak = run.peak.cwiseMax(scene.AppliedMotorTorques().cwiseAbs());
  }
  run.wall_per_second = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count() / scene.time();
  return run;
}

TEST_CASE("A PD law on the arm's joint trajectory picks the cylinder, within the torque limit", "[arm-physics]") {
  const ArmPick pick;
  REQUIRE(pick.timed.ok);
  REQUIRE(pick.timed.joint_space);
  const Plan& plan = pick.plan;
  const SimulationSettings settings;
  PhysicsScene scene(ArmPickScene(pick, pick.dd.motors.torque_limit), settings);
  for (int i = 0; i < 2; ++i) {  // the geoms start on the contacts, as the replay's fingers do
    const PlanContact* c = FindContact(plan.waypoints.front(), FingerBody(i));
    CHECK((scene.FingerPosition(i) - (c->point - plan.finger_radius * c->normal)).norm() < 1e-9);
  }
  const PdRun run = TrackJoints(scene, pick.timed.trajectory);
  const Vec3 pose = scene.ObjectPose();

  const auto wall = std::chrono::steady_clock::now();
  const SimulationResult open_loop =
      SimulateTrajectory(plan, ParseTrajectoryCsv(TrajectoryCsv(pick.timed, 100.0), "arm.csv"), settings);
  const double wall_open = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  const Vec3 planned = plan.waypoints.back().object_pose;
  std::printf("arm PD pick of the cylinder: final pose (%.4f, %.4f, %.4f), planned (%.4f, %.4f, %.4f); lowest vertex "
              "%.2f mm; peak |tau| (%.3f, %.3f) N m; worst joint error %.4f rad; open-loop finger replay %s, final "
              "pose (%.4f, %.4f, %.4f), %.2f mm and %.2f mrad from the arm's; wall time per simulated s: arm %.3f s, "
              "finger replay %.3f s\n",
              pose.x(), pose.y(), pose.z(), planned.x(), planned.y(), planned.z(),
              1e3 * LowestVertexHeight(plan.polygon, pose), run.peak.x(), run.peak.y(), run.worst_error,
              open_loop.success ? "succeeded" : open_loop.message.c_str(), open_loop.final_pose.x(),
              open_loop.final_pose.y(), open_loop.final_pose.z(),
              1e3 * (pose.head<2>() - open_loop.final_pose.head<2>()).norm(),
              1e3 * std::abs(pose.z() - open_loop.final_pose.z()), run.wall_per_second, wall_open / open_loop.sim_time);
  CHECK(PickLifted(scene, plan.polygon, settings.min_final_height));
  CHECK(run.peak.maxCoeff() <= pick.dd.motors.torque_limit);
  CHECK(open_loop.success);
  // The arm lifts the object where the plan and the compliant fingers' replay put it.
  CHECK((pose.head<2>() - planned.head<2>()).norm() < 0.005);
  CHECK(std::abs(pose.z() - planned.z()) < 0.02);
  CHECK((pose.head<2>() - open_loop.final_pose.head<2>()).norm() < 0.005);
}

TEST_CASE("Motors limited below the lift's torque do not pick the cylinder", "[arm-physics]") {
  const ArmPick pick;
  REQUIRE(pick.timed.ok);
  const double limit = 0.05;  // N m: half of what M1 peaks at in the pick
  PhysicsScene scene(ArmPickScene(pick, limit), SimulationSettings{});
  const PdRun run = TrackJoints(scene, pick.timed.trajectory);
  std::printf("arm PD pick at a %.2f N m limit: final pose (%.4f, %.4f, %.4f), lowest vertex %.2f mm, worst joint "
              "error %.3f rad\n", limit, scene.ObjectPose().x(), scene.ObjectPose().y(), scene.ObjectPose().z(),
              1e3 * LowestVertexHeight(pick.plan.polygon, scene.ObjectPose()), run.worst_error);
  CHECK(run.peak.maxCoeff() == Approx(limit));
  CHECK_FALSE(PickLifted(scene, pick.plan.polygon, SimulationSettings{}.min_final_height));
}

}  // namespace
}  // namespace tippick
