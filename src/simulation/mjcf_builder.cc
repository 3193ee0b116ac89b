#include "simulation/mjcf_builder.h"


#include <cmath>
#include <cstdio>
#include <sstream>

#include "tippick/errors.h"

namespace tippick::sim {
namespace {

// Shortest text that reads back as the same double.
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Vec3Text(double a, double b, double c) { return Num(a) + " " + Num(b) + " " + Num(c); }

std::string SolrefText(double timeconst, double dampratio) {
  return Num(timeconst) + " " + Num(dampratio);
}

std::string SolimpText(const std::array<double, 5>& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? " " : "") + Num(s[i]);
  return out;
}

void CheckSettings(const SimulationSettings& s) {
  if (!(s.timestep > 0) || !(s.impratio >= 1) || s.iterations < 1 || s.noslip_iterations < 0 ||
      !(s.contact_timeconst > 0) || !(s.drive_timeconst > 0) || !(s.finger_mass > 0) || !(s.kinematic_finger_mass > 0) ||
      !(s.thickness > 0) || !(s.servo_kp > 0) || !(s.servo_kv >= 0))
    ThrowInvalidData("simulation settings: timestep, time constants, masses and thickness must be "
                     "positive, impratio >= 1");
  if (!(s.mount_stiffness > 0) || !(s.mount_dampratio >= 0) || !(s.spacing_stiffness >= 0) ||
      !(s.mount_rotation_stiffness >= 0) || !(s.mount_mass > 0))
    ThrowInvalidData("simulation settings: mount stiffness and mass must be positive, damping ratio "
                     "and spacing and rotation stiffness non-negative");
}

bool Finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

void CheckArm(const ArmSpec& a) {
  const DdArm& k = a.arm;
  if (!(k.link_a > 0) || !std::isfinite(k.link_a) || !(a.delta >= 0) || !std::isfinite(a.delta) ||
      !Finite(k.p_WB) || !Finite(k.p_JF1_E) || !std::isfinite(k.phi_offset) || !Finite(a.q0) ||
      !Finite(a.finger_offset_E[0]) || !Finite(a.finger_offset_E[1]) || !Finite(a.end_effector_com_E))
    ThrowInvalidData("simulation: arm: link length must be positive, delta non-negative, positions and angles finite");
  if (!(k.motors.torque_limit > 0) || !std::isfinite(k.motors.torque_limit))
    ThrowInvalidData("simulation: arm: motor torque limit must be positive and finite");
  if (!(a.link_mass > 0) || !(a.end_effector_mass > 0) || !(a.end_effector_inertia > 0) || !(a.rotor_inertia >= 0) ||
      !(a.damping >= 0) || !std::isfinite(a.link_mass + a.end_effector_mass + a.end_effector_inertia +
                                          a.rotor_inertia + a.damping))
    ThrowInvalidData("simulation: arm: masses and inertia must be positive, rotor inertia and damping non-negative");
}

// A finger: a capsule across the plane, `thickness` either side, centred at plane point
// c of its body.
void FingerGeom(std::ostream& x, const std::string& indent, std::size_t i, const Vec2& c, double radius,
                double thickness) {
  x << indent << "<geom name=\"finger" << i << "\" type=\"capsule\" fromto=\""
    << Vec3Text(c.x(), -thickness, c.y()) << " " << Vec3Text(c.x(), thickness, c.y()) << "\" size=\""
    << Num(radius) << "\" contype=\"0\" conaffinity=\"0\"/>\n";
}

// The arm's bodies: link_a about B (hinge theta1, M1's rotor and friction on it), the
// end-effector at J (hinge psi, so phi = theta1 + psi; M2's rotor in its inertia about
// the hinge axis) with the finger geoms. Nothing of it collides but the fingers, through
// the scene's contact pairs.
void ArmBodies(std::ostream& x, const ArmSpec& a, double radius, double thickness) {
  const DdArm& k = a.arm;
  const double l = k.link_a;
  const double rod = a.link_mass * l * l / 12;
  const double thin = a.link_mass * 0.005 * 0.005 / 2;  // about the rod's own axis, 5 mm radius
  x << "    <body name=\"" << kArmLink << "\" pos=\"" << Vec3Text(k.p_WB.x(), 0, k.p_WB.y()) << "\">\n";
  x << "      <joint name=\"" << kArmTheta1 << "\" type=\"hinge\" axis=\"0 -1 0\" limited=\"false\" armature=\""
    << Num(a.rotor_inertia) << "\" damping=\"" << Num(a.damping) << "\"/>\n";
  x << "      <inertial pos=\"" << Vec3Text(l / 2, 0, 0) << "\" mass=\"" << Num(a.link_mass) << "\" diaginertia=\""
    << Vec3Text(thin, rod, rod) << "\"/>\n";
  x << "      <geom name=\"" << kArmLink << "\" type=\"capsule\" fromto=\"0 0 0 " << Vec3Text(l, 0, 0)
    << "\" size=\"0.004\" contype=\"0\" conaffinity=\"0\"/>\n";
  x << "      <body name=\"" << kArmEndEffector << "\" pos=\"" << Vec3Text(l, 0, 0) << "\">\n";
  x << "        <joint name=\"" << kArmPsi << "\" type=\"hinge\" axis=\"0 -1 0\" limited=\"false\"/>\n";
  // Only the out-of-plane axis turns; the others equal it to keep MuJoCo's triangle
  // inequality whatever the estimates.
  const double spin = a.end_effector_inertia + a.rotor_inertia;
  x << "        <inertial pos=\"" << Vec3Text(a.end_effector_com_E.x(), 0, a.end_effector_com_E.y()) << "\" mass=\""
    << Num(a.end_effector_mass) << "\" diaginertia=\"" << Vec3Text(spin, spin, spin) << "\"/>\n";
  const Vec2 p1 = k.p_JF1_E, p2 = k.p_JF1_E + Vec2(a.delta, 0);
  if (a.delta > 0)
    x << "        <geom name=\"" << kArmEndEffector << "\" type=\"capsule\" fromto=\"" << Vec3Text(p1.x(), 0, p1.y())
      << " " << Vec3Text(p2.x(), 0, p2.y()) << "\" size=\"0.002\" contype=\"0\" conaffinity=\"0\"/>\n";
  FingerGeom(x, "        ", 0, p1 + a.finger_offset_E[0], radius, thickness);
  FingerGeom(x, "        ", 1, p2 + a.finger_offset_E[1], radius, thickness);
  x << "      </body>\n";
  x << "    </body>\n";
}

// M1 on theta1; M2 on phi = theta1 + psi through a fixed tendon, which is the
// parallelogram's torque map (virtual work tau1 dtheta1 + tau2 dphi). Both saturate at
// the torque limit, asked (ctrlrange) and applied (forcerange).
void ArmDrive(std::ostream& x, const ArmSpec& a) {
  x << "  <tendon>\n";
  x << "    <fixed name=\"" << kArmPhi << "\" damping=\"" << Num(a.damping) << "\">\n";
  x << "      <joint joint=\"" << kArmTheta1 << "\" coef=\"1\"/>\n";
  x << "      <joint joint=\"" << kArmPsi << "\" coef=\"1\"/>\n";
  x << "    </fixed>\n";
  x << "  </tendon>\n";
  const std::string limit = Num(a.arm.motors.torque_limit);
  const std::string range = "ctrllimited=\"true\" ctrlrange=\"-" + limit + " " + limit +
                            "\" forcelimited=\"true\" forcerange=\"-" + limit + " " + limit + "\"";
  x << "  <actuator>\n";
  x << "    <motor name=\"" << kArmMotor1 << "\" joint=\"" << kArmTheta1 << "\" gear=\"1\" " << range << "/>\n";
  x << "    <motor name=\"" << kArmMotor2 << "\" tendon=\"" << kArmPhi << "\" gear=\"1\" " << range << "/>\n";
  x << "  </actuator>\n";
}

}  // namespace

std::vector<std::vector<Vec2>> ConvexPieces(const Polygon& polygon) { return ConvexPartition(polygon, 40); }

std::array<double, 6> PrismInertia(const Polygon& polygon, const Vec2& com, double mass,
                                   double thickness) {
  // Area moments of the CCW polygon about the body origin.
  const AreaMoments m = ComputeAreaMoments(polygon);
  const double a = m.a, sx = m.sx, sy = m.sy, sxx = m.sxx, syy = m.syy, sxy = m.sxy;
  // The same moments about the CoM.
  const double cxx = sxx - 2 * com.x() * sx + com.x() * com.x() * a;
  const double cyy = syy - 2 * com.y() * sy + com.y() * com.y() * a;
  const double cxy = sxy - com.x() * sy - com.y() * sx + com.x() * com.y() * a;
  const double rho = mass / a;                       // per unit of plane area
  const double depth = mass * thickness * thickness / 12;  // the extrusion's own part
  // MuJoCo X = plane x, Z = plane y, Y = out of plane.
  return {rho * cyy + depth, rho * (cxx + cyy), rho * cxx + depth, 0.0, -rho * cxy, 0.0};
}

std::string BuildMjcf(const SceneSpec& spec, const SimulationSettings& settings, int* pieces) {
  CheckSettings(settings);
  if (!(spec.object.mass > 0) || !std::isfinite(spec.object.mass))
    ThrowInvalidData("simulation: object mass must be positive");
  if (spec.fingers.size() > 2) ThrowInvalidData("simulation: at most two fingers");
  if (spec.arm && !spec.fingers.empty())
    ThrowInvalidData("simulation: a scene with an arm has its fingers on the arm, none of its own");
  if (spec.arm) CheckArm(*spec.arm);
  if (!(spec.finger_radius > 0)) ThrowInvalidData("simulation: finger radius must be positive");
  if (!(spec.mu_ground >= 0) || !(spec.mu_finger >= 0))
    ThrowInvalidData("simulation: friction must be non-negative");
  const Polygon polygon(spec.object.polygon);
  const std::vector<std::vector<Vec2>> parts = ConvexPieces(polygon);
  if (pieces) *pieces = static_cast<int>(parts.size());
  const double half = settings.thickness / 2;
  const std::string contact_solref = SolrefText(settings.contact_timeconst, settings.contact_dampratio);
  const std::string contact_solimp = SolimpText(settings.contact_solimp);

  std::ostringstream x;
  x << "<mujoco model=\"tippick\">\n";
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x << "  <option timestep=\"" << Num(settings.timestep) << "\" gravity=\""
    << Vec3Text(spec.gravity.x(), 0, spec.gravity.y()) << "\" cone=\"elliptic\" solver=\"Newton\""
    << " jacobian=\"dense\" impratio=\"" << Num(settings.impratio) << "\" iterations=\""
    << settings.iterations << "\" tolerance=\"" << Num(settings.tolerance)
    << "\" noslip_iterations=\"" << settings.noslip_iterations << "\" noslip_tolerance=\""
    << Num(settings.noslip_tolerance) << "\"/>\n";
  // Room for 100 contacts and 400 constraint rows: the Table I replays use at most 5
  // and 15. mj_makeData clears the whole arena, so these sizes are paid in every trial
  // (njmax 2000 touched 47 MB, about half the suite's time); PhysicsScene::Step fails
  // loudly if a replay ever needs more.
  x << "  <size nconmax=\"100\" njmax=\"400\"/>\n";
  x << "  <asset>\n";
  for (std::size_t k = 0; k < parts.size(); ++k) {
    x << "    <mesh name=\"piece" << k << "\" vertex=\"";
    for (const Vec2& v : parts[k])
      x << Vec3Text(v.x(), -half, v.y()) << " " << Vec3Text(v.x(), half, v.y()) << " ";
    x << "\"/>\n";
  }
  x << "  </asset>\n";
  x << "  <worldbody>\n";
  if (spec.ground)
    x << "    <geom name=\"" << kGroundGeom
      << "\" type=\"plane\" size=\"0 0 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  x << "    <body name=\"" << kObjectBody << "\">\n";
  x << "      <joint name=\"object_x\" type=\"slide\" axis=\"1 0 0\" limited=\"false\"/>\n";
  x << "      <joint name=\"object_y\" type=\"slide\" axis=\"0 0 1\" limited=\"false\"/>\n";
  x << "      <joint name=\"object_theta\" type=\"hinge\" axis=\"0 -1 0\" limited=\"false\"/>\n";
  const std::array<double, 6> inertia =
      PrismInertia(polygon, spec.object.com, spec.object.mass, settings.thickness);
  x << "      <inertial pos=\"" << Vec3Text(spec.object.com.x(), 0, spec.object.com.y())
    << "\" mass=\"" << Num(spec.object.mass) << "\" fullinertia=\"";
  for (std::size_t i = 0; i < inertia.size(); ++i) x << (i ? " " : "") << Num(inertia[i]);
  x << "\"/>\n";
  for (std::size_t k = 0; k < parts.size(); ++k)
    x << "      <geom name=\"piece" << k << "\" type=\"mesh\" mesh=\"piece" << k
      << "\" contype=\"0\" conaffinity=\"0\"/>\n";
  x << "    </body>\n";
  const bool kinematic = settings.finger_drive == FingerDrive::kKinematic;
  const double mf = kinematic ? settings.kinematic_finger_mass
                   : settings.finger_drive == FingerDrive::kCompliant ? settings.mount_mass
                                                                      : settings.finger_mass;
  const double r = spec.finger_radius;
  const double finger_inertia = mf * r * r / 2 + mf * settings.thickness * settings.thickness / 3;
  for (std::size_t i = 0; i < spec.fingers.size(); ++i) {
    const Vec2& p = spec.fingers[i];
    const bool mocap = settings.finger_drive == FingerDrive::kMocapWeld;
    if (mocap)
      x << "    <body name=\"target" << i << "\" mocap=\"true\" pos=\"" << Vec3Text(p.x(), 0, p.y())
        << "\"/>\n";
    x << "    <body name=\"finger" << i << "\" pos=\"" << Vec3Text(p.x(), 0, p.y()) << "\">\n";
    const bool servo = settings.finger_drive == FingerDrive::kPositionServo;
    const std::string damping = servo ? Num(settings.servo_kv) : "0";
    x << "      <joint name=\"finger" << i << "_x\" type=\"slide\" axis=\"1 0 0\" limited=\"false\" damping=\"" << damping << "\"/>\n";
    if (mocap)
      x << "      <joint name=\"finger" << i << "_out\" type=\"slide\" axis=\"0 1 0\" limited=\"false\"/>\n";
    x << "      <joint name=\"finger" << i << "_y\" type=\"slide\" axis=\"0 0 1\" limited=\"false\" damping=\"" << damping << "\"/>\n";
    if (settings.finger_drive == FingerDrive::kCompliant && settings.fingers_turn)
      // Turned with the gripper by PhysicsScene::Step, which sets its velocity each step:
      // the rotor inertia makes the contacts' torque change it by a few 1e-5 rad/s per
      // step, from which Step reads that torque.
      x << "      <joint name=\"finger" << i << "_turn\" type=\"hinge\" axis=\"0 -1 0\" limited=\"false\" armature=\""
        << Num(sim::kFingerTurnArmature) << "\"/>\n";
    x << "      <inertial pos=\"0 0 0\" mass=\"" << Num(mf) << "\" diaginertia=\""
      << Vec3Text(finger_inertia, mf * r * r / 2, finger_inertia) << "\"/>\n";
    FingerGeom(x, "      ", i, Vec2::Zero(), r, settings.thickness);
    x << "    </body>\n";
  }
  if (spec.arm) ArmBodies(x, *spec.arm, r, settings.thickness);
  x << "  </worldbody>\n";
  if (spec.arm) ArmDrive(x, *spec.arm);
  if (settings.finger_drive == FingerDrive::kMocapWeld && !spec.fingers.empty()) {
    x << "  <equality>\n";
    for (std::size_t i = 0; i < spec.fingers.size(); ++i)
      x << "    <connect body1=\"finger" << i << "\" body2=\"target" << i
        << "\" anchor=\"0 0 0\" solref=\"" << SolrefText(settings.drive_timeconst, 1.0)
        << "\" solimp=\"" << SolimpText(settings.drive_solimp) << "\"/>\n";
    x << "  </equality>\n";
  }
  if (settings.finger_drive == FingerDrive::kPositionServo && !spec.fingers.empty()) {
    x << "  <actuator>\n";
    const std::string kp = Num(settings.servo_kp);
    for (std::size_t i = 0; i < spec.fingers.size(); ++i)
      for (const char* axis : {"_x", "_y"})
        x << "    <general joint=\"finger" << i << axis << "\" ctrllimited=\"false\" gainprm=\""
          << kp << "\" biastype=\"affine\" biasprm=\"0 -" << kp << " 0\"/>\n";
    x << "  </actuator>\n";
  }
  const std::size_t fingers = spec.arm ? 2 : spec.fingers.size();
  x << "  <contact>\n";
  auto pair = [&](const std::string& a, const std::string& b, double mu) {
    x << "    <pair geom1=\"" << a << "\" geom2=\"" << b << "\" condim=\"3\" friction=\""
      << Num(mu) << " " << Num(mu) << " 0.005 0.0001 0.0001\" solref=\"" << contact_solref
      << "\" solimp=\"" << contact_solimp << "\"/>\n";
  };
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string piece = "piece" + std::to_string(k);
    if (spec.ground) pair(kGroundGeom, piece, spec.mu_ground);
    for (std::size_t i = 0; i < fingers; ++i) pair("finger" + std::to_string(i), piece, spec.mu_finger);
  }
  x << "  </contact>\n";
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace tippick::sim
