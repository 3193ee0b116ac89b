#include "tippick/kinematics/dd_arm.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tippick/errors.h"
#include "tippick/io/arm_file.h"

namespace tippick {
namespace {


DdArm PaperArm() {
  DdArm arm;
  arm.link_a = 0.05;
  arm.p_WB = Vec2(-0.035, 0.0);
  arm.phi_offset = 0.3;
  return arm;
}

// A made-up arm with a finger offset, so that the offset terms are exercised too.
DdArm OffsetArm() {
  DdArm arm = PaperArm();
  arm.p_JF1_E = Vec2(0.012, -0.007);
  arm.p_WB = Vec2(0.1, 0.2);
  return arm;
}

TEST_CASE("forward then inverse kinematics returns the joint angles", "[kinematics]") {
  std::mt19937 rng(20180102);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (const DdArm& arm : {PaperArm(), OffsetArm()}) {
    for (int i = 0; i < 1000; ++i) {
      const Vec2 q(angle(rng), angle(rng));
      const EndEffectorPose pose = DdArmForward(arm, q);
      // Start the branch search half a turn away at most, so the nearest branch is q's.
      const Vec2 q_near = q + Vec2(0.4 * angle(rng), 0.4 * angle(rng));
      const DdArmIkResult ik = DdArmInverse(arm, pose, q_near);
      REQUIRE(std::abs(ik.reach_error) < 1e-12);
      REQUIRE(ik.q[0] == Approx(q[0]).margin(1e-12));
      REQUIRE(ik.q[1] == Approx(q[1]).margin(1e-12));
    }
  }
}

TEST_CASE("inverse kinematics picks the branch nearest the previous angles", "[kinematics]") {
  const DdArm arm = PaperArm();
  const Vec2 q(0.5, 1.0);
  const EndEffectorPose pose = DdArmForward(arm, q);
  const DdArmIkResult ik = DdArmInverse(arm, pose, q + Vec2(2 * kPi + 0.1, -4 * kPi));
  CHECK(ik.q[0] == Approx(q[0] + 2 * kPi));
  CHECK(ik.q[1] == Approx(q[1] - 4 * kPi));
}

TEST_CASE("inverse kinematics reports how far a pose is off the reachable circle", "[kinematics]") {
  const DdArm arm = PaperArm();
  const EndEffectorPose on = DdArmForward(arm, Vec2(1.0, 0.2));
  const Vec2 radial = (on.p_WF1 - arm.p_WB).normalized();
  const DdArmIkResult out = DdArmInverse(arm, {on.p_WF1 + 0.004 * radial, on.phi}, Vec2(1.0, 0.2));
  CHECK(out.reach_error == Approx(0.004));
  CHECK(out.q[0] == Approx(1.0));  // the angle of the nearest point on the circle
  const DdArmIkResult in = DdArmInverse(arm, {on.p_WF1 - 0.01 * radial, on.phi}, Vec2(1.0, 0.2));
  CHECK(in.reach_error == Approx(-0.01));
}

TEST_CASE("the Jacobian matches central finite differences", "[kinematics]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const double h = 1e-6;
  for (const DdArm& arm : {PaperArm(), OffsetArm()}) {
    for (int i = 0; i < 200; ++i) {
      const Vec2 q(angle(rng), angle(rng));
      const Eigen::Matrix<double, 3, 2> jacobian = DdArmJacobian(arm, q);
      for (int j = 0; j < 2; ++j) {
        const Vec2 dq = h * Vec2::Unit(j);
        const EndEffectorPose plus = DdArmForward(arm, q + dq), minus = DdArmForward(arm, q - dq);
        const Vec3 numeric((plus.p_WF1.x() - minus.p_WF1.x()) / (2 * h),
                           (plus.p_WF1.y() - minus.p_WF1.y()) / (2 * h),
                           (plus.phi - minus.phi) / (2 * h));
        for (int r = 0; r < 3; ++r) REQUIRE(jacobian(r, j) == Approx(numeric[r]).margin(1e-8));
      }
    }
  }
}

TEST_CASE("with finger 1 at J the Jacobian is that of (J, phi)", "[kinematics]") {
  const DdArm arm = PaperArm();
  const Vec2 q(0.7, -0.4);
  const Eigen::Matrix<double, 3, 2> jacobian = DdArmJacobian(arm, q);
  CHECK(jacobian(0, 0) == Approx(-arm.link_a * std::sin(0.7)));
  CHECK(jacobian(1, 0) == Approx(arm.link_a * std::cos(0.7)));
  CHECK(jacobian(0, 1) == 0.0);
  CHECK(jacobian(1, 1) == 0.0);
  CHECK(jacobian(2, 0) == 0.0);
  CHECK(jacobian(2, 1) == 1.0);
  CHECK((DdArmPin(arm, q) - DdArmForward(arm, q).p_WF1).norm() == 0.0);
}

TEST_CASE("a tip about the motor axis turns both joints by the same angle", "[kinematics]") {
  // Holds with or without a finger offset: the whole end-effector turns rigidly about B.
  for (const DdArm& arm : {PaperArm(), OffsetArm()}) {
    const Vec2 q(1.2, 0.4);
    const EndEffectorPose start = DdArmForward(arm, q);
    for (const double alpha : {-0.8, -0.1, 0.05, 0.6}) {
      const EndEffectorPose tipped{arm.p_WB + Rotate(alpha, start.p_WF1 - arm.p_WB),
                                   start.phi + alpha};
      const DdArmIkResult ik = DdArmInverse(arm, tipped, q);
      CHECK(std::abs(ik.reach_error) < 1e-12);
      CHECK(ik.q[0] - q[0] == Approx(alpha));
      CHECK(ik.q[1] - q[1] == Approx(alpha));
    }
  }
}

TEST_CASE("a regrasp about finger 1 moves theta2 alone", "[kinematics]") {
  const DdArm arm = PaperArm();
  const Vec2 q(2.0, -0.3);
  const EndEffectorPose start = DdArmForward(arm, q);
  for (const double turn : {-1.0, 0.2, 1.5}) {
    const DdArmIkResult ik = DdArmInverse(arm, {start.p_WF1, start.phi + turn}, q);
    CHECK(ik.q[0] == Approx(q[0]).margin(1e-12));
    CHECK(ik.q[1] - q[1] == Approx(turn));
  }
}

TEST_CASE("M1 alone moves finger 1 on the circle about the axis with phi fixed", "[kinematics]") {
  const DdArm arm = PaperArm();
  const Vec2 q(0.3, 0.9);
  const EndEffectorPose start = DdArmForward(arm, q);
  const EndEffectorPose moved = DdArmForward(arm, q + Vec2(0.25, 0.0));
  CHECK(moved.phi == start.phi);
  CHECK((moved.p_WF1 - arm.p_WB).norm() == Approx(arm.link_a));
  CHECK((moved.p_WF1 - start.p_WF1).norm() == Approx(2 * arm.link_a * std::sin(0.125)));
}

// (finger1_x, finger1_y, phi) as one vector.
Vec3 PoseVector(const DdArm& arm, const Vec2& q) {
  const EndEffectorPose pose = DdArmForward(arm, q);
  return Vec3(pose.p_WF1.x(), pose.p_WF1.y(), pose.phi);
}

TEST_CASE("holding torques do the virtual work of the wrench (finite differences)", "[kinematics][torque]") {
  // tau . dq = -F . d(pose): per joint, tau_j = -F . (pose(q + h e_j) - pose(q - h e_j)) / 2h.
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), force(-2.0, 2.0);
  const double h = 1e-6;
  for (const DdArm& arm : {PaperArm(), OffsetArm()}) {
    for (int i = 0; i < 500; ++i) {
      const Vec2 q(angle(rng), angle(rng));
      const Wrench F(force(rng), force(rng), 0.05 * force(rng));
      const Vec2 tau = DdArmHoldingTorque(arm, q, F);
      for (int j = 0; j < 2; ++j) {
        Vec2 dq = Vec2::Zero();
        dq[j] = h;
        const double work = -F.dot(PoseVector(arm, q + dq) - PoseVector(arm, q - dq)) / (2 * h);
        REQUIRE(tau[j] == Approx(work).margin(1e-8));
      }
    }
  }
}

TEST_CASE("holding torques of a hand-computed case", "[kinematics][torque]") {
  // Finger 1 at J, link a along +x (theta1 = 0): a weight W hanging at finger 1 needs
  // W L_a on M1 and nothing on M2; a pure moment M on the end-effector needs -M on M2.
  const DdArm arm = PaperArm();
  const Vec2 q(0.0, 0.7);
  const Vec2 hang = DdArmHoldingTorque(arm, q, Wrench(0.0, -2.0, 0.0));
  CHECK(hang[0] == Approx(2.0 * 0.05).epsilon(1e-12));
  CHECK(hang[1] == Approx(0.0).margin(1e-15));
  const Vec2 twist = DdArmHoldingTorque(arm, q, Wrench(0.0, 0.0, 0.03));
  CHECK(twist[0] == Approx(0.0).margin(1e-15));
  CHECK(twist[1] == Approx(-0.03).epsilon(1e-12));
  // Link a straight up (theta1 = pi/2): a horizontal pull F_x at J needs F_x L_a on M1.
  const Vec2 pull = DdArmHoldingTorque(arm, Vec2(kPi / 2, 0.0), Wrench(1.5, 0.0, 0.0));
  CHECK(pull[0] == Approx(1.5 * 0.05).epsilon(1e-12));
}

TEST_CASE("gravity torques are the gradient of the parts' potential energy", "[kinematics][torque]") {
  DdArm arm = OffsetArm();
  arm.end_effector = PartMass{0.03, Vec2(0.025, 0.004)};
  arm.link_a_mass = PartMass{0.01, Vec2(0.02, -0.003)};
  const double g = 9.81;
  // V = g (m_E y_CE + m_a y_Ca), each CoM from the forward kinematics.
  const auto potential = [&](const Vec2& q) {
    const EndEffectorPose pose = DdArmForward(arm, q);
    const double y_e = (pose.p_WF1 + Rotate(pose.phi, arm.end_effector.com)).y();
    const double y_a = (arm.p_WB + Rotate(q[0], arm.link_a_mass.com)).y();
    return g * (arm.end_effector.mass * y_e + arm.link_a_mass.mass * y_a);
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  const double h = 1e-6;
  for (int i = 0; i < 500; ++i) {
    const Vec2 q(angle(rng), angle(rng));
    const Vec2 tau = DdArmGravityTorque(arm, q, g);
    for (int j = 0; j < 2; ++j) {
      Vec2 dq = Vec2::Zero();
      dq[j] = h;
      REQUIRE(tau[j] == Approx((potential(q + dq) - potential(q - dq)) / (2 * h)).margin(1e-9));
    }
  }
  // Massless parts load nothing.
  CHECK(DdArmGravityTorque(OffsetArm(), Vec2(0.3, 0.4), g).isZero(0.0));
}

TEST_CASE("NearestBranch moves an angle by whole turns only", "[kinematics]") {
  CHECK(NearestBranch(0.1, 6.0) == Approx(0.1 + 2 * kPi));
  CHECK(NearestBranch(0.1, -6.0) == Approx(0.1 - 2 * kPi));
  CHECK(NearestBranch(3.0, -3.0) == Approx(3.0 - 2 * kPi));
  CHECK(NearestBranch(-1.0, -1.2) == -1.0);
}

TEST_CASE("the bundled arm file holds the paper's motor facts", "[kinematics][arm_file]") {
  const DdArm arm = ReadArmFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/arms/dd_arm.yaml");
  CHECK(arm.name == "dd_arm");
  CHECK(arm.base == ArmBasePlacement::kFirstTipPole);
  CHECK(arm.link_a > 0.0);
  CHECK(arm.p_JF1_E.isZero());
  CHECK(arm.motors.model == "iPower GBM6212H-150T");
  CHECK(arm.motors.controller == "IQinetics IQ-MC-17-15-24C-H");
  CHECK(arm.motors.torque_limit == 0.5);
  CHECK(arm.motors.counts_per_revolution == 4096);
  CHECK(arm.motors.torque_error == 0.2);
  CHECK(arm.theta1.min < arm.theta1.max);
  CHECK(arm.theta2.max_speed > 0.0);
  CHECK(arm.motors.m1_module == 0);
  CHECK(arm.motors.m2_module == 1);
  CHECK(arm.motors.baud == 115200);
  CHECK(arm.end_effector.mass > 0.0);  // an estimate, marked as such in the file
  CHECK(arm.link_a_mass.mass > 0.0);
}


const char* const kMinimalArm = R"(
link_a: 0.04
base: [0.01, -0.02]
joints:
  theta1: {min: -1, max: 2, max_speed: 1.5, max_acceleration: 6}
  theta2: {min: -3, max: 3, max_speed: 2, max_acceleration: 8}
)";

TEST_CASE("a minimal arm file takes the defaults", "[kinematics][arm_file]") {
  const DdArm arm = ParseArmYaml(kMinimalArm, "arms/minimal.yaml");
  CHECK(arm.name == "minimal");
  CHECK(arm.link_a == 0.04);
  CHECK(arm.base == ArmBasePlacement::kWorldPoint);
  CHECK(arm.p_WB == Vec2(0.01, -0.02));
  CHECK(arm.phi_offset == 0.0);
  CHECK(arm.reach_tolerance == 0.001);
  CHECK(arm.theta1.min == -1.0);
  CHECK(arm.theta1.max_acceleration == 6.0);
  CHECK(arm.theta2.max_speed == 2.0);
  CHECK(arm.motors.torque_limit == 0.5);
  CHECK(arm.end_effector.mass == 0.0);
  CHECK(arm.link_a_mass.mass == 0.0);
  CHECK(arm.motors.m1_module == 0);
  CHECK(arm.motors.m2_module == 1);
  CHECK(arm.motors.baud == 115200);
}

TEST_CASE("an arm file gives part masses, module ids and the baud rate", "[kinematics][arm_file]") {
  const DdArm arm = ParseArmYaml(std::string(kMinimalArm) +
                                     "end_effector: {mass: 0.02, com: [0.03, -0.001]}\n"
                                     "link_a_mass: {mass: 0.005}\n"
                                     "modules: {m1: 7, m2: 63}\n"
                                     "serial: {baud: 921600}\n",
                                 "arms/full.yaml");
  CHECK(arm.end_effector.mass == 0.02);
  CHECK(arm.end_effector.com == Vec2(0.03, -0.001));
  CHECK(arm.link_a_mass.mass == 0.005);
  CHECK(arm.link_a_mass.com.isZero(0.0));
  CHECK(arm.motors.m1_module == 7);
  CHECK(arm.motors.m2_module == 63);
  CHECK(arm.motors.baud == 921600);
}

TEST_CASE("bad arm files are rejected with the field named", "[kinematics][arm_file]") {
  const std::string joints =
      "joints:\n  theta1: {min: 0, max: 1, max_speed: 1, max_acceleration: 1}\n"
      "  theta2: {min: 0, max: 1, max_speed: 1, max_acceleration: 1}\n";
  const std::string head = "link_a: 0.05\nbase: first_pole\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"", "must be a mapping"},
      {"- 1\n- 2\n", "must be a mapping"},
      {"link_a: [0.05\n", "not valid YAML"},
      {head + joints + "colour: red\n", "colour: unknown field"},
      {"base: first_pole\n" + joints, "missing required field 'link_a'"},
      {"link_a: 0.05\n" + joints, "missing required field 'base'"},
      {head, "missing required field 'joints'"},
      {"link_a: -0.05\nbase: first_pole\n" + joints, "link_a: must be > 0 m"},
      {"link_a: 0\nbase: first_pole\n" + joints, "link_a: must be > 0 m"},
      {"link_a: .nan\nbase: first_pole\n" + joints, "link_a: must be a finite number"},
      {"link_a: fifty\nbase: first_pole\n" + joints, "link_a: 'fifty' is not a number"},
      {"link_a: 0.05\nbase: pole\n" + joints, "base: expected first_pole or [x, y]"},
      {"link_a: 0.05\nbase: [0, 1, 2]\n" + joints, "base: expected [x, y]"},
      {"link_a: 0.05\nbase: [0, .inf]\n" + joints, "base[1]: must be a finite number"},
      {head + "joints:\n  theta1: {min: 0, max: 1, max_speed: 1, max_acceleration: 1}\n",
       "missing required field 'theta2'"},
      {head + "joints:\n  theta1: {min: 1, max: 1, max_speed: 1, max_acceleration: 1}\n"
              "  theta2: {min: 0, max: 1, max_speed: 1, max_acceleration: 1}\n",
       "joints.theta1.max: must be greater than min"},
      {head + "joints:\n  theta1: {min: 0, max: 1, max_speed: 1, max_acceleration: 1}\n"
              "  theta2: {min: 0, max: 1, max_speed: 1, max_acceleration: 0}\n",
       "joints.theta2.max_acceleration: must be > 0"},
      {head + "joints:\n  theta1: {min: 0, max: 1, max_speed: 1}\n"
              "  theta2: {min: 0, max: 1, max_speed: 1, max_acceleration: 1}\n",
       "joints.theta1: missing required field 'max_acceleration'"},
      {head + "joints:\n  theta1: {min: 0, max: 1, max_speed: 1, max_acceleration: 1, zero: 0}\n"
              "  theta2: {min: 0, max: 1, max_speed: 1, max_acceleration: 1}\n",
       "joints.theta1.zero: unknown field"},
      {head + joints + "joints_extra: 1\n", "joints_extra: unknown field"},
      {head + joints + "reach_tolerance: 0\n", "reach_tolerance: must be > 0 m"},
      {head + joints + "finger1_offset: 0.01\n", "finger1_offset: expected [x, y]"},
      {head + joints + "motors: {torque_limit: -0.5}\n", "motors.torque_limit: must be > 0"},
      {head + joints + "motors: {counts_per_revolution: 40.5}\n", "motors.counts_per_revolution"},
      {head + joints + "motors: {torque_error: 1.5}\n", "motors.torque_error: must be a fraction"},
      {head + joints + "motors: {gearbox: 10}\n", "motors.gearbox: unknown field"},
      {head + joints + "name: [a, b]\n", "name: expected a string"},
      {head + joints + "modules: {m1: 1, m2: 1}\n", "modules.m2: M1 and M2 must have distinct module ids"},
      {head + joints + "modules: {m2: 0}\n", "modules.m2: M1 and M2 must have distinct module ids"},
      {head + joints + "modules: {m1: 64}\n", "modules.m1: must be a whole module id from 0 to 63"},
      {head + joints + "modules: {m1: 2.5}\n", "modules.m1: must be a whole module id"},
      {head + joints + "modules: {m3: 2}\n", "modules.m3: unknown field"},
      {head + joints + "serial: {baud: 0}\n", "serial.baud: must be a whole baud rate from 300"},
      {head + joints + "serial: {}\n", "serial: missing required field 'baud'"},
      {head + joints + "end_effector: {mass: -0.1}\n", "end_effector.mass: must be from 0 to 10 kg"},
      {head + joints + "end_effector: {com: [0, 0]}\n", "end_effector: missing required field 'mass'"},
      {head + joints + "link_a_mass: {mass: 0.01, com: [0, 1e9]}\n", "link_a_mass.com[1]: must be from"},
      {head + joints + "end_effector: {mass: 0.01, inertia: 1}\n", "end_effector.inertia: unknown field"},
  };
  for (const auto& [text, expected] : cases) {
    INFO(text);
    try {
      ParseArmYaml(text, "bad.yaml");
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(e.kind() == InputErrorKind::kInvalidData);
      const std::string message = e.what();
      CHECK(message.rfind("bad.yaml: ", 0) == 0);
      CHECK(message.find(expected) != std::string::npos);
      CHECK(message.find('\n') == std::string::npos);
    }
  }
}

TEST_CASE("a missing arm file is unreadable, not invalid", "[kinematics][arm_file]") {
  try {
    ReadArmFile("/nonexistent/arm.yaml");
    FAIL("no throw");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kUnreadable);
  }
}

}  // namespace
}  // namespace tippick
