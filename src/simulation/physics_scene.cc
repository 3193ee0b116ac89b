#include "tippick/simulation/physics_scene.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "simulation/mjcf_builder.h"
#include "tippick/errors.h"

namespace tippick {
namespace {

// Scenes are built on several threads at once (RunTrials). mj_loadXML keeps the last
// parsed model in a global (for mj_saveLastXML); MuJoCo 2.2.2 itself holds a mutex over
// the whole parse and compile, this one makes that explicit for any build. The VFS
// calls and mj_makeData touch only their arguments, and stepping needs no lock: every
// scene has its own mjModel and mjData.
std::mutex& LoaderMutex() {
  static std::mutex mutex;
  return mutex;
}

// MuJoCo's default warning handler prints to stdout and appends to MUJOCO_LOG.TXT in
// the working directory. Its warnings are also counted in mjData::warning, which
// PhysicsScene::Step checks and turns into an error, so the handler stays silent.
void SilentWarning(const char* /*message*/) {}

mjModel* LoadFromMemory(const std::string& xml) {
  static std::once_flag silence;
  std::call_once(silence, [] { mju_user_warning = SilentWarning; });
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "tippick_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("simulation: cannot create the in-memory model file");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* model = nullptr;
  {
    std::lock_guard<std::mutex> lock(LoaderMutex());
    model = mj_loadXML(name, vfs.get(), error, sizeof error);
  }
  mj_deleteVFS(vfs.get());
  if (!model) throw std::runtime_error(std::string("simulation: MuJoCo rejected the model: ") + error);
  return model;
}

int Id(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("simulation: model has no " + name);
  return id;
}

}  // namespace

struct PhysicsScene::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::string xml;
  int pieces = 0;
  int object_body = -1;
  int object_qpos = -1;  // x, y, theta in a row
  int object_dof = -1;
  int ground_geom = -1;
  int first_piece = -1;  // piece geoms are consecutive
  int nfingers = 0;
  std::array<int, 2> finger_body{-1, -1};  // with an arm: the end-effector, for both
  std::array<int, 2> finger_geom{-1, -1};
  std::array<int, 2> finger_dof_x{-1, -1};  // plane x; plane y follows in the servo model
  std::array<int, 2> finger_dof_y{-1, -1};
  std::array<int, 2> finger_dof_turn{-1, -1};  // SimulationSettings::fingers_turn
  double turn_rate = 0;       // rad/s: the gripper's turn rate the fingers were given this step
  double finger_torque = 0;   // N m: the contacts' torque on both fingers about their centres, last step
  std::array<int, 2> mocap{-1, -1};
  std::array<int, 2> actuator{-1, -1};  // x; y is the next one
  bool kinematic = false;
  bool compliant = false;
  bool arm = false;
  int theta1_qpos = -1, psi_qpos = -1, theta1_dof = -1, psi_dof = -1;
  std::array<int, 2> motor{-1, -1};  // actuators M1, M2
  double phi_offset = 0;
  std::array<Vec2, 2> finger_force{Vec2::Zero(), Vec2::Zero()};  // SetFingerForce, world, N
  double mount_k = 0, mount_c = 0;        // per finger, N/m and N s/m
  double coupling_k = 0, coupling_c = 0;  // on the relative displacement along the finger line
  double rotation_k = 0;                  // N m/rad: the mount's stiffness against turning the gripper
  double mount_dampratio = 0;
  std::array<Vec2, 2> target{Vec2::Zero(), Vec2::Zero()};
  std::array<Vec2, 2> target_velocity{Vec2::Zero(), Vec2::Zero()};
  std::array<Vec2, 2> finger_start{Vec2::Zero(), Vec2::Zero()};
  // The spring-damper on the fingers' relative displacement across their line that
  // makes the mount resist a turn with rotation_k for fingers d apart: stiffness
  // (rotation_k - mount_k d^2 / 2) / d^2, negative for wide grippers, so that the
  // relative mode across has mount_k + 2 k = 2 rotation_k / d^2; damped at
  // mount_dampratio like the others. Zero for rotation_k = 0 (the finger springs alone).
  struct Spring {
    double k = 0, c = 0;
  };
  Spring TurnSpring(double spacing) const {
    if (nfingers != 2 || !(spacing > 1e-9) || !(rotation_k > 0)) return {};
    const double k = (rotation_k - mount_k * spacing * spacing / 2) / (spacing * spacing);
    return {k, (2 * mount_dampratio * std::sqrt((mount_k + 2 * k) * finger_mass) - mount_c) / 2};
  }
  bool has_force = false;
  Vec2 force_point_B = Vec2::Zero();
  Vec2 force_W = Vec2::Zero();
  Vec2 gravity = Vec2::Zero();
  double finger_mass = 0;

  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  // Centre of finger i in MuJoCo's world coordinates.
  const mjtNum* FingerCentre(int i) const { return arm ? d->geom_xpos + 3 * finger_geom[i] : d->xpos + 3 * finger_body[i]; }
  void RequireArm() const {
    if (!arm) throw std::logic_error("simulation: the scene has no arm");
  }
  void ArmSetup(const ArmSpec& spec);
  void DriveFingers();

  // Which of the scene's parts geom g is: 0 ground, 1 + i finger i, -1 object or other.
  int PartOf(int g) const {
    if (g == ground_geom) return 0;
    for (int i = 0; i < nfingers; ++i)
      if (g == finger_geom[i]) return 1 + i;
    return -1;
  }
};

PhysicsScene::PhysicsScene(const SceneSpec& spec, const SimulationSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.xml = sim::BuildMjcf(spec, settings, &s.pieces);
  s.m = LoadFromMemory(s.xml);
  s.d = mj_makeData(s.m);
  if (!s.d) throw std::runtime_error("simulation: cannot allocate MuJoCo data");
  s.object_body = Id(s.m, mjOBJ_BODY, sim::kObjectBody);
  const int jx = Id(s.m, mjOBJ_JOINT, "object_x");
  s.object_qpos = s.m->jnt_qposadr[jx];
  s.object_dof = s.m->jnt_dofadr[jx];
  if (spec.ground) s.ground_geom = Id(s.m, mjOBJ_GEOM, sim::kGroundGeom);
  s.first_piece = Id(s.m, mjOBJ_GEOM, "piece0");
  s.nfingers = spec.arm ? 2 : static_cast<int>(spec.fingers.size());
  s.arm = spec.arm.has_value();
  s.gravity = spec.gravity;
  s.kinematic = settings.finger_drive == FingerDrive::kKinematic;
  s.compliant = settings.finger_drive == FingerDrive::kCompliant;
  s.finger_mass = s.kinematic ? settings.kinematic_finger_mass
                              : s.compliant ? settings.mount_mass : settings.finger_mass;
  if (s.compliant && !s.arm) {
    // Each finger on a spring-damper to its target (the arm: translation and rotation of
    // the gripper), plus a spring on the fingers' distance (the gripper's structure):
    // a change s of that distance meets mount_k / 2 + coupling_k = spacing_stiffness.
    // Each mode is damped at mount_dampratio with the finger's mass.
    s.mount_k = settings.mount_stiffness;
    s.mount_c = 2 * settings.mount_dampratio * std::sqrt(s.mount_k * s.finger_mass);
    s.coupling_k = std::max(0.0, settings.spacing_stiffness - s.mount_k / 2);
    const double relative_k = s.mount_k + 2 * s.coupling_k;
    s.coupling_c = (2 * settings.mount_dampratio * std::sqrt(relative_k * s.finger_mass) - s.mount_c) / 2;
    s.rotation_k = settings.mount_rotation_stiffness;
    s.mount_dampratio = settings.mount_dampratio;
    // The springs act explicitly, with damping ratio mount_dampratio: a mode of angular
    // frequency w is integrated stably at timestep h only while 2 zeta w h < 2, so the
    // stiffest mode is kept to w h <= 0.75 (the default model's spacing mode: 0.71).
    // That mode is the fingers' distance, or, for a stiff wrist on close fingers, the
    // turn across their line (TurnSpring, at the fingers' first distance).
    const double d0 = s.nfingers == 2 ? (spec.fingers[1] - spec.fingers[0]).norm() : 0.0;
    const double relative_across = s.mount_k + 2 * s.TurnSpring(d0).k;
    const double stiffest = std::max({s.mount_k, relative_k, relative_across});
    const double wh = std::sqrt(stiffest / s.finger_mass) * settings.timestep;
    if (wh > 0.75) {
      std::ostringstream why;
      why.precision(3);
      why << "simulation: the finger mount is too stiff for the " << settings.timestep * 1e3 << " ms step: its "
          << "stiffest mode (" << stiffest << " N/m on " << s.finger_mass << " kg fingers) has w h = " << wh
          << ", at most 0.75 is stable; lower the mount's rotation stiffness or its stiffness";
      ThrowInvalidData(why.str());
    }
  }
  for (int i = 0; i < s.nfingers && s.arm; ++i) s.finger_geom[i] = Id(s.m, mjOBJ_GEOM, "finger" + std::to_string(i));
  if (s.arm) s.ArmSetup(*spec.arm);
  for (int i = 0; i < s.nfingers && !s.arm; ++i) {
    const std::string name = "finger" + std::to_string(i);
    s.finger_body[i] = Id(s.m, mjOBJ_BODY, name);
    s.finger_geom[i] = Id(s.m, mjOBJ_GEOM, name);
    s.finger_dof_x[i] = s.m->jnt_dofadr[Id(s.m, mjOBJ_JOINT, name + "_x")];
    s.finger_dof_y[i] = s.m->jnt_dofadr[Id(s.m, mjOBJ_JOINT, name + "_y")];
    if (s.compliant && settings.fingers_turn)
      s.finger_dof_turn[i] = s.m->jnt_dofadr[Id(s.m, mjOBJ_JOINT, name + "_turn")];
    s.finger_start[i] = spec.fingers[i];
    s.target[i] = spec.fingers[i];
    if (s.kinematic || s.compliant) continue;
    if (settings.finger_drive == FingerDrive::kMocapWeld)
      s.mocap[i] = s.m->body_mocapid[Id(s.m, mjOBJ_BODY, "target" + std::to_string(i))];
    else
      s.actuator[i] = 2 * i;
  }
  s.d->qpos[s.object_qpos + 0] = spec.object.pose.x();
  s.d->qpos[s.object_qpos + 1] = spec.object.pose.y();
  s.d->qpos[s.object_qpos + 2] = spec.object.pose.z();
  mj_forward(s.m, s.d);
}

// The arm's joints and motors, and its start at q0: theta1 = q0[0], psi = phi - theta1.
void PhysicsScene::Impl::ArmSetup(const ArmSpec& spec) {
  const int body = Id(m, mjOBJ_BODY, sim::kArmEndEffector);
  finger_body = {body, body};
  const int j1 = Id(m, mjOBJ_JOINT, sim::kArmTheta1), j2 = Id(m, mjOBJ_JOINT, sim::kArmPsi);
  theta1_qpos = m->jnt_qposadr[j1];
  psi_qpos = m->jnt_qposadr[j2];
  theta1_dof = m->jnt_dofadr[j1];
  psi_dof = m->jnt_dofadr[j2];
  motor = {Id(m, mjOBJ_ACTUATOR, sim::kArmMotor1), Id(m, mjOBJ_ACTUATOR, sim::kArmMotor2)};
  phi_offset = spec.arm.phi_offset;
  d->qpos[theta1_qpos] = spec.q0[0];
  d->qpos[psi_qpos] = spec.q0[1] + phi_offset - spec.q0[0];
}

PhysicsScene::~PhysicsScene() = default;
PhysicsScene::PhysicsScene(PhysicsScene&&) noexcept = default;
PhysicsScene& PhysicsScene::operator=(PhysicsScene&&) noexcept = default;

void PhysicsScene::SetFingerTarget(int i, const Vec2& p_W, const Vec2& v_W) {
  Impl& s = *impl_;
  if (s.arm) throw std::logic_error("simulation: the arm's fingers follow its motors, not targets");
  if (i < 0 || i >= s.nfingers) throw std::out_of_range("simulation: no finger " + std::to_string(i));
  s.target[i] = p_W;
  s.target_velocity[i] = v_W;
  if (s.kinematic || s.compliant) return;
  if (s.mocap[i] >= 0) {
    s.d->mocap_pos[3 * s.mocap[i] + 0] = p_W.x();
    s.d->mocap_pos[3 * s.mocap[i] + 2] = p_W.y();
  } else {
    s.d->ctrl[s.actuator[i] + 0] = p_W.x() - s.finger_start[i].x();
    s.d->ctrl[s.actuator[i] + 1] = p_W.y() - s.finger_start[i].y();
  }
}

void PhysicsScene::SetObjectForce(const Vec2& p_B, const Vec2& f_W) {
  impl_->has_force = f_W.x() != 0 || f_W.y() != 0;
  impl_->force_point_B = p_B;
  impl_->force_W = f_W;
}

void PhysicsScene::SetFingerForce(int i, const Vec2& f_W) {
  Impl& s = *impl_;
  if (i < 0 || i >= s.nfingers) throw std::out_of_range("simulation: no finger " + std::to_string(i));
  if (!std::isfinite(f_W.x()) || !std::isfinite(f_W.y())) throw std::invalid_argument("simulation: finger forces must be finite");
  s.finger_force[i] = f_W;
}

bool PhysicsScene::has_arm() const { return impl_->arm; }

void PhysicsScene::SetMotorTorques(const Vec2& tau) {
  Impl& s = *impl_;
  s.RequireArm();
  if (!std::isfinite(tau.x()) || !std::isfinite(tau.y()))
    throw std::invalid_argument("simulation: motor torques must be finite");
  s.d->ctrl[s.motor[0]] = tau.x();
  s.d->ctrl[s.motor[1]] = tau.y();
}

Vec2 PhysicsScene::MotorAngles() const {
  const Impl& s = *impl_;
  s.RequireArm();
  const double theta1 = s.d->qpos[s.theta1_qpos];
  return Vec2(theta1, theta1 + s.d->qpos[s.psi_qpos] - s.phi_offset);
}

Vec2 PhysicsScene::MotorVelocities() const {
  const Impl& s = *impl_;
  s.RequireArm();
  const double rate1 = s.d->qvel[s.theta1_dof];
  return Vec2(rate1, rate1 + s.d->qvel[s.psi_dof]);
}

Vec2 PhysicsScene::AppliedMotorTorques() const {
  const Impl& s = *impl_;
  s.RequireArm();
  return Vec2(s.d->actuator_force[s.motor[0]], s.d->actuator_force[s.motor[1]]);
}

void PhysicsScene::Step() {
  Impl& s = *impl_;
  mju_zero(s.d->qfrc_applied, s.m->nv);
  if (s.has_force) {
    const Vec3 pose = ObjectPose();
    const Vec2 p_W = Rotate(pose.z(), s.force_point_B) + pose.head<2>();
    const mjtNum force[3] = {s.force_W.x(), 0, s.force_W.y()};
    const mjtNum torque[3] = {0, 0, 0};
    const mjtNum point[3] = {p_W.x(), 0, p_W.y()};
    mj_applyFT(s.m, s.d, force, torque, point, s.object_body, s.d->qfrc_applied);
  }
  for (int i = 0; i < s.nfingers; ++i) {
    if (s.finger_force[i].isZero()) continue;
    const mjtNum force[3] = {s.finger_force[i].x(), 0, s.finger_force[i].y()};
    const mjtNum torque[3] = {0, 0, 0};
    const mjtNum* centre = s.FingerCentre(i);
    const mjtNum point[3] = {centre[0], centre[1], centre[2]};
    mj_applyFT(s.m, s.d, force, torque, point, s.finger_body[i], s.d->qfrc_applied);
  }
  if (!s.arm) s.DriveFingers();
  mj_step(s.m, s.d);
  if (s.finger_dof_turn[0] >= 0) {
    s.finger_torque = 0;
    for (int i = 0; i < s.nfingers; ++i)
      s.finger_torque += sim::kFingerTurnArmature * (s.d->qvel[s.finger_dof_turn[i]] - s.turn_rate) / s.m->opt.timestep;
  }
  // MuJoCo drops what does not fit and only counts a warning: that would be a wrong
  // answer, not a slow one.
  if (s.d->warning[mjWARN_CONTACTFULL].number > 0 || s.d->warning[mjWARN_CNSTRFULL].number > 0) {
    throw std::runtime_error("simulation: more contacts or constraint rows than the model has room for (" +
                             std::to_string(s.m->nconmax) + " contacts, " + std::to_string(s.m->njmax) + " rows)");
  }
}

// The free fingers' drive (no arm): the compliant mount's springs, the kinematic
// drive's placement, and their weight carried.
void PhysicsScene::Impl::DriveFingers() {
  Impl& s = *this;  // Compliant mount: each finger pulled to its target by a spring-damper (the damper
  // acts on the velocity error, so a finger moving with its path has no lag), plus an
  // optional spring on the two fingers' relative displacement.
  std::array<Vec2, 2> error{Vec2::Zero(), Vec2::Zero()}, rate{Vec2::Zero(), Vec2::Zero()};
  std::array<Vec2, 2> position{Vec2::Zero(), Vec2::Zero()}, velocity{Vec2::Zero(), Vec2::Zero()};
  if (s.compliant) {
    for (int i = 0; i < s.nfingers; ++i) {
      const Vec2 q(s.d->qpos[s.m->jnt_qposadr[s.m->dof_jntid[s.finger_dof_x[i]]]],
                   s.d->qpos[s.m->jnt_qposadr[s.m->dof_jntid[s.finger_dof_y[i]]]]);
      velocity[i] = Vec2(s.d->qvel[s.finger_dof_x[i]], s.d->qvel[s.finger_dof_y[i]]);
      position[i] = s.finger_start[i] + q;
      error[i] = s.target[i] - position[i];
      rate[i] = s.target_velocity[i] - velocity[i];
    }
    // The spacing spring measures the change of distance along the line between the two
    // targets and pushes along the line between the fingers as they are: the gripper's
    // structure, whose squeeze puts no moment on the arm. Across the targets' line,
    // a relative displacement r of the fingers turns the gripper by r / d (d the spacing): the two
    // mount springs alone resist that with mount_k d^2 / 2 N m/rad, and TurnSpring on r makes
    // it rotation_k.
    Vec2 u = s.nfingers == 2 ? Vec2(s.target[1] - s.target[0]) : Vec2::Zero();
    const double spacing = u.norm();
    if (spacing > 1e-9) u /= spacing; else u.setZero();
    const Vec2 n(-u.y(), u.x());
    Vec2 along = s.nfingers == 2 ? Vec2(position[1] - position[0]) : Vec2::Zero();
    if (along.norm() > 1e-9) along.normalize(); else along = u;
    const Impl::Spring turn = s.TurnSpring(spacing);
    const double turn_k = turn.k, turn_c = turn.c;
    for (int i = 0; i < s.nfingers; ++i) {
      Vec2 f = s.mount_k * error[i] + s.mount_c * rate[i];
      if (s.nfingers == 2 && s.coupling_k > 0) {
        const int j = 1 - i;
        f += (s.coupling_k * (error[i] - error[j]).dot(u) + s.coupling_c * (rate[i] - rate[j]).dot(u)) * along;
      }
      if (turn_k != 0) {
        const int j = 1 - i;
        f += (turn_k * (error[i] - error[j]).dot(n) + turn_c * (rate[i] - rate[j]).dot(n)) * n;
      }
      s.d->qfrc_applied[s.finger_dof_x[i]] += f.x();
      s.d->qfrc_applied[s.finger_dof_y[i]] += f.y();
    }
    // Fingers fixed to the gripper turn with it: a tip then rolls each contact instead
    // of dragging the finger's surface across the face by its radius times the turn.
    // The contacts' torque about the finger centres (last step's) goes to the gripper
    // as a couple across the fingers' line, which the mount resists as any other turn.
    if (s.finger_dof_turn[0] >= 0) {
      const Vec2 line = s.nfingers == 2 ? Vec2(position[1] - position[0]) : Vec2::Zero();
      const double d2 = line.squaredNorm();
      s.turn_rate = d2 > 1e-18 ? Cross(line, Vec2(velocity[1] - velocity[0])) / d2 : 0.0;
      for (int i = 0; i < s.nfingers; ++i) s.d->qvel[s.finger_dof_turn[i]] = s.turn_rate;
      if (d2 > 1e-18) {
        const Vec2 across = Vec2(-line.y(), line.x()) / d2;  // n / d
        const Vec2 f = s.finger_torque * across;
        s.d->qfrc_applied[s.finger_dof_x[1]] += f.x();
        s.d->qfrc_applied[s.finger_dof_y[1]] += f.y();
        s.d->qfrc_applied[s.finger_dof_x[0]] -= f.x();
        s.d->qfrc_applied[s.finger_dof_y[0]] -= f.y();
      }
    }
  }
  // The fingers' own weight is carried by the arm, not by their drive.
  for (int i = 0; i < s.nfingers; ++i) {
    if (s.kinematic) {
      // Exactly on the path, moving with it: the contacts see the true relative velocity.
      s.d->qpos[s.m->jnt_qposadr[s.m->dof_jntid[s.finger_dof_x[i]]]] = s.target[i].x() - s.finger_start[i].x();
      s.d->qpos[s.m->jnt_qposadr[s.m->dof_jntid[s.finger_dof_y[i]]]] = s.target[i].y() - s.finger_start[i].y();
      s.d->qvel[s.finger_dof_x[i]] = s.target_velocity[i].x();
      s.d->qvel[s.finger_dof_y[i]] = s.target_velocity[i].y();
    }
    s.d->qfrc_applied[s.finger_dof_x[i]] -= s.finger_mass * s.gravity.x();
    s.d->qfrc_applied[s.finger_dof_y[i]] -= s.finger_mass * s.gravity.y();
  }
}

void PhysicsScene::Advance(double seconds) {
  const double end = time() + seconds - 0.5 * impl_->m->opt.timestep;
  while (time() < end) Step();
}

double PhysicsScene::time() const { return impl_->d->time; }

Vec3 PhysicsScene::ObjectPose() const {
  const mjtNum* q = impl_->d->qpos + impl_->object_qpos;
  return Vec3(q[0], q[1], q[2]);
}

Vec3 PhysicsScene::ObjectVelocity() const {
  const mjtNum* v = impl_->d->qvel + impl_->object_dof;
  return Vec3(v[0], v[1], v[2]);
}

Vec2 PhysicsScene::FingerPosition(int i) const {
  const Impl& s = *impl_;
  if (i < 0 || i >= s.nfingers) throw std::out_of_range("simulation: no finger " + std::to_string(i));
  const mjtNum* p = s.FingerCentre(i);
  return Vec2(p[0], p[2]);
}

int PhysicsScene::finger_count() const { return impl_->nfingers; }

ContactReport PhysicsScene::Contacts() const {
  const Impl& s = *impl_;
  ContactReport report;
  for (int c = 0; c < s.d->ncon; ++c) {
    const mjContact& con = s.d->contact[c];
    if (con.efc_address < 0) continue;
    mjtNum f[6];
    mj_contactForce(s.m, s.d, c, f);
    if (f[0] <= 1e-9) continue;
    // Contact frame rows: normal (geom1 -> geom2), two tangents; the force acts on geom2.
    const mjtNum* fr = con.frame;
    Vec2 w(f[0] * fr[0] + f[1] * fr[3] + f[2] * fr[6], f[0] * fr[2] + f[1] * fr[5] + f[2] * fr[8]);
    int part = s.PartOf(con.geom1);
    if (part < 0) {
      part = s.PartOf(con.geom2);
      w = -w;
    }
    const double depth = -con.dist;
    if (part == 0) {
      report.ground_depth = std::max(report.ground_depth, depth);
      report.ground_force += w;
      ++report.ground_contacts;
    } else if (part > 0) {
      report.finger_force[part - 1] += w;
      const mjtNum* centre = s.FingerCentre(part - 1);
      report.finger_torque[part - 1] += Cross(Vec2(con.pos[0] - centre[0], con.pos[2] - centre[2]), w);
      report.finger_depth[part - 1] = std::max(report.finger_depth[part - 1], depth);
      ++report.finger_contacts[part - 1];
    }
  }
  return report;
}

std::uint64_t PhysicsScene::StateHash() const {
  const Impl& s = *impl_;
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  mix(&s.d->time, sizeof(mjtNum));
  mix(s.d->qpos, sizeof(mjtNum) * s.m->nq);
  mix(s.d->qvel, sizeof(mjtNum) * s.m->nv);
  if (s.m->nmocap) mix(s.d->mocap_pos, sizeof(mjtNum) * 3 * s.m->nmocap);
  return h;
}

const std::string& PhysicsScene::mjcf() const { return impl_->xml; }

int PhysicsScene::piece_count() const { return impl_->pieces; }

}  // namespace tippick
