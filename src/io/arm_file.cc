#include "tippick/io/arm_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "geometry/input_file.h"
#include "io/yaml_field.h"
#include "tippick/errors.h"
#include "tippick/io/input_limits.h"

namespace tippick {
namespace {

namespace fs = std::filesystem;

// An arm file is a few lines; anything much bigger is not one.
constexpr std::uintmax_t kMaxArmBytes = 1u << 20;

using ArmField = io::YamlField;
namespace lim = input_limits;

// A number in [least, most] (input_limits.h says why), in `unit`; with least > 0, a
// value <= 0 is told as such.
double InRange(const ArmField& field, double least, double most, const char* unit) {
  const double value = field.Number();
  if (least > 0.0 && !(value > 0.0)) field.Fail(std::string("must be > 0 ") + unit + ", got " + field.node().Scalar());
  if (!(value >= least && value <= most)) {
    std::ostringstream msg;
    msg << "must be from " << least << " to " << most << " " << unit << ", got " << field.node().Scalar();
    field.Fail(msg.str());
  }
  return value;
}

// A length of the arm, > 0 m and within the tabletop.
double Length(const ArmField& field) {
  const double value = field.Number();
  if (!(value > 0.0)) field.Fail("must be > 0 m, got " + field.node().Scalar());
  return InRange(field, 0.0, lim::kMaxArmLength, "m");
}

// A point of the arm, [x, y] with |x|, |y| within the tabletop.
Vec2 ArmPoint(const ArmField& field) {
  if (!field.node().IsSequence() || field.node().size() != 2) field.Fail("expected [x, y] in metres");
  return Vec2(InRange(field.Item(0), -lim::kMaxArmLength, lim::kMaxArmLength, "m"),
              InRange(field.Item(1), -lim::kMaxArmLength, lim::kMaxArmLength, "m"));
}

// A whole number in [least, most].
int WholeNumber(const ArmField& field, double least, double most, const char* what) {
  const double value = field.Number();
  if (!(value >= least && value <= most && std::floor(value) == value)) {
    std::ostringstream msg;
    msg << "must be a whole " << what << " from " << least << " to " << most << ", got " << field.node().Scalar();
    field.Fail(msg.str());
  }
  return static_cast<int>(value);
}

JointLimits ReadJoint(const ArmField& joint) {
  joint.OnlyKeys({"min", "max", "max_speed", "max_acceleration"});
  JointLimits limits;
  limits.min = InRange(joint.Required("min"), -lim::kMaxJointAngle, lim::kMaxJointAngle, "rad");
  limits.max = InRange(joint.Required("max"), -lim::kMaxJointAngle, lim::kMaxJointAngle, "rad");
  if (!(limits.min < limits.max)) joint.Child("max").Fail("must be greater than min");
  limits.max_speed = InRange(joint.Required("max_speed"), lim::kMinJointSpeed, lim::kMaxJointSpeed, "rad/s");
  limits.max_acceleration =
      InRange(joint.Required("max_acceleration"), lim::kMinJointAcceleration, lim::kMaxJointAcceleration, "rad/s^2");
  return limits;
}

DdArmMotors ReadMotors(const ArmField& motors) {
  motors.OnlyKeys(
      {"model", "controller", "link", "torque_limit", "counts_per_revolution", "torque_error"});
  DdArmMotors out;
  if (motors.Has("model")) out.model = motors.Child("model").Text();
  if (motors.Has("controller")) out.controller = motors.Child("controller").Text();
  if (motors.Has("link")) out.link = motors.Child("link").Text();
  if (motors.Has("torque_limit")) out.torque_limit = motors.Child("torque_limit").Positive("N m");
  if (motors.Has("counts_per_revolution")) {
    out.counts_per_revolution = WholeNumber(motors.Child("counts_per_revolution"), 1, 1e9, "number of counts");
  }
  if (motors.Has("torque_error")) {
    const ArmField error = motors.Child("torque_error");
    out.torque_error = error.Number();
    if (!(out.torque_error >= 0.0 && out.torque_error < 1.0)) {
      error.Fail("must be a fraction in [0, 1), got " + error.node().Scalar());
    }
  }
  return out;
}

// A moving part's mass and centre of mass in its own frame.
PartMass ReadPartMass(const ArmField& part) {
  part.OnlyKeys({"mass", "com"});
  PartMass out;
  out.mass = InRange(part.Required("mass"), 0.0, lim::kMaxArmPartMass, "kg");
  if (part.Has("com")) out.com = ArmPoint(part.Child("com"));
  return out;
}

// The IQUART module ids of the two motor controllers, distinct.
void ReadModules(const ArmField& modules, DdArmMotors& motors) {
  modules.OnlyKeys({"m1", "m2"});
  if (modules.Has("m1")) motors.m1_module = WholeNumber(modules.Child("m1"), 0, lim::kMaxModuleId, "module id");
  if (modules.Has("m2")) motors.m2_module = WholeNumber(modules.Child("m2"), 0, lim::kMaxModuleId, "module id");
  if (motors.m1_module == motors.m2_module) {
    (modules.Has("m2") ? modules.Child("m2") : modules.Child("m1"))
        .Fail("M1 and M2 must have distinct module ids, both are " + std::to_string(motors.m1_module));
  }
}

DdArm ParseArm(const std::string& text, const std::string& name) {
  const YAML::Node root = io::ParseYamlText(text, name);
  const ArmField top(name, root, "");
  if (!root.IsMap()) top.Fail("an arm file must be a mapping (link_a, base, joints, ...)");
  top.OnlyKeys({"name", "link_a", "finger1_offset", "phi_offset", "base", "reach_tolerance",
                "joints", "motors", "end_effector", "link_a_mass", "modules", "serial", "angle_control"});

  DdArm arm;
  arm.name = top.Has("name") ? top.Child("name").Text() : fs::path(name).stem().string();
  arm.link_a = Length(top.Required("link_a"));
  if (top.Has("finger1_offset")) arm.p_JF1_E = ArmPoint(top.Child("finger1_offset"));
  if (top.Has("phi_offset")) {
    arm.phi_offset = InRange(top.Child("phi_offset"), -lim::kMaxJointAngle, lim::kMaxJointAngle, "rad");
  }

  const ArmField base = top.Required("base");
  if (base.node().IsScalar()) {
    if (base.Text() != "first_pole")
      base.Fail("expected first_pole or [x, y], got '" + base.Text() + "'");
    arm.base = ArmBasePlacement::kFirstTipPole;
  } else {
    arm.base = ArmBasePlacement::kWorldPoint;
    arm.p_WB = ArmPoint(base);
  }
  if (top.Has("reach_tolerance")) arm.reach_tolerance = Length(top.Child("reach_tolerance"));

  const ArmField joints = top.Required("joints");
  joints.OnlyKeys({"theta1", "theta2"});
  arm.theta1 = ReadJoint(joints.Required("theta1"));
  arm.theta2 = ReadJoint(joints.Required("theta2"));
  if (top.Has("motors")) arm.motors = ReadMotors(top.Child("motors"));
  if (top.Has("modules")) ReadModules(top.Child("modules"), arm.motors);
  if (top.Has("serial")) {
    const ArmField serial = top.Child("serial");
    serial.OnlyKeys({"baud"});
    arm.motors.baud = WholeNumber(serial.Required("baud"), lim::kMinBaud, lim::kMaxBaud, "baud rate");
  }
  if (top.Has("angle_control")) {
    const ArmField control = top.Child("angle_control");
    control.OnlyKeys({"kp", "kd", "timeout"});
    if (control.Has("kp")) arm.motors.angle_kp = InRange(control.Child("kp"), lim::kMinAngleKp, lim::kMaxAngleKp, "N m/rad");
    if (control.Has("kd")) arm.motors.angle_kd = InRange(control.Child("kd"), 0.0, lim::kMaxAngleKd, "N m s/rad");
    if (control.Has("timeout")) {
      arm.motors.controller_timeout =
          InRange(control.Child("timeout"), lim::kMinControllerTimeout, lim::kMaxControllerTimeout, "s");
    }
  }
  if (top.Has("end_effector")) arm.end_effector = ReadPartMass(top.Child("end_effector"));
  if (top.Has("link_a_mass")) arm.link_a_mass = ReadPartMass(top.Child("link_a_mass"));
  return arm;
}

}  // namespace

DdArm ParseArmYaml(const std::string& text, const std::string& name) {
  return io::GuardedParse(name, "arm file", [&] { return ParseArm(text, name); });
}

DdArm ReadArmFile(const std::string& path) { return ParseArmYaml(ReadInputFile(path, kMaxArmBytes, "an arm file"), path); }

}  // namespace tippick
