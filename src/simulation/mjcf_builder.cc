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
    x << "      <geom name=\"finger" << i << "\" type=\"capsule\" fromto=\""
      << Vec3Text(0, -settings.thickness, 0) << " " << Vec3Text(0, settings.thickness, 0)
      << "\" size=\"" << Num(r) << "\" contype=\"0\" conaffinity=\"0\"/>\n";
    x << "    </body>\n";
  }
  x << "  </worldbody>\n";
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
  x << "  <contact>\n";
  auto pair = [&](const std::string& a, const std::string& b, double mu) {
    x << "    <pair geom1=\"" << a << "\" geom2=\"" << b << "\" condim=\"3\" friction=\""
      << Num(mu) << " " << Num(mu) << " 0.005 0.0001 0.0001\" solref=\"" << contact_solref
      << "\" solimp=\"" << contact_solimp << "\"/>\n";
  };
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string piece = "piece" + std::to_string(k);
    if (spec.ground) pair(kGroundGeom, piece, spec.mu_ground);
    for (std::size_t i = 0; i < spec.fingers.size(); ++i)
      pair("finger" + std::to_string(i), piece, spec.mu_finger);
  }
  x << "  </contact>\n";
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace tippick::sim
