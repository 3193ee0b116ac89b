// Certification of the hybrid model's states: contacts, equilibrium margins, validity.

#include "planning/hybrid_impl.h"

#include <algorithm>
#include <cmath>

#include "planning/certify.h"
#include "planning/grasp_geometry.h"
#include "planning/quasistatic.h"
#include "planning/standoff.h"
#include "planning/timing.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/mechanics/equilibrium.h"

namespace tippick::hybrid {

using namespace quasistatic;  // NOLINT: the shared tolerances and angle helpers

std::vector<Contact> Model::Impl::GroundContacts(const std::vector<Vec2>& vertices_W) const {
  return quasistatic::GroundContacts(vertices_W, problem.mu_ground);
}

Contact Model::Impl::FingerContact(const BoundaryPoint& f, const Vec3& pose, double mu) const {
  return Contact{ToWorld(pose, f.p_B), Rotate(pose.z(), poly.InwardNormal(f.edge)), mu};
}

double Model::Impl::Margin(const std::vector<Contact>& contacts, const Vec3& pose) const {
  return CheckEquilibrium(contacts, problem.object.mass, ToWorld(pose, com_B), problem.gravity).margin;
}

double Model::Impl::WithOneFinger(const std::vector<Contact>& ground, const BoundaryPoint& f, const Vec3& pose) const {
  return OneFingerMargin(ground, FingerContact(f, pose, problem.mu_finger), problem.object.mass, ToWorld(pose, com_B),
                         problem.gravity);
}

double Model::Impl::TipMargin(const std::vector<Contact>& ground, const Fingers& f, const Vec3& pose) const {
  return std::max(WithOneFinger(ground, f.f1, pose), WithOneFinger(ground, f.f2, pose));
}

double Model::Impl::Tilt(const BoundaryPoint& f, const Vec3& pose) const {
  return std::abs(Wrap(Angle(Rotate(pose.z(), poly.InwardNormal(f.edge))) - kPi / 2));
}


double Model::Impl::LiftMargin(const Fingers& f, const Vec3& pose, double fraction) const {
  const HoldModel hold{&poly,
                       com_B,
                       problem.object.mass,
                       problem.gravity,
                       problem.gripper.delta,
                       problem.mu_finger,
                       problem.gripper.hold_stiffness,
                       problem.gripper.max_grip_force};
  const auto face = [&](const BoundaryPoint& b) {
    return FaceContact{b.p_B, b.edge, b.s - cumulative[static_cast<std::size_t>(b.edge)]};
  };
  const double max_tilt = fraction * alpha + kRoundoff;
  // Either finger may be the one under the object.
  return std::max(LiftHoldMargin(hold, pose, face(f.f1), face(f.f2), max_tilt, true, true),
                  LiftHoldMargin(hold, pose, face(f.f2), face(f.f1), max_tilt, true, true));
}

bool Model::Impl::AboveGround(const Vec2& finger_W) const { return finger_W.y() >= problem.gripper.finger_radius - kRoundoff; }

bool Model::Impl::Collides(const Vec3& pose, const Vec2& f1_W, const Vec2& f2_W, bool with_object) const {
  const double r = problem.gripper.finger_radius;
  if (!obstacles) return world.GripperBodyCollides({f1_W, f2_W}, ToWorld(pose, com_B), r, problem.gripper_body);
  if (with_object && world.ObjectCollides(poly, pose)) return true;
  if (world.FingerCollides(f1_W, r) || world.FingerCollides(f2_W, r)) return true;
  return world.GripperBodyCollides({f1_W, f2_W}, ToWorld(pose, com_B), r, problem.gripper_body);
}

double Model::Impl::GraspedMargin(const State& s, const Fingers& f) const {
  if (!f.f1.usable || !f.f2.usable) return -INFINITY;
  const Vec3 pose = Pose(s);
  const Vec2 f1_W = ToWorld(pose, f.f1.p_B), f2_W = ToWorld(pose, f.f2.p_B);
  if (!AboveGround(f1_W) || !AboveGround(f2_W)) return -INFINITY;
  if (arm && ((s.pivot >= n && !LiftOffset(s)) || !ArmTakes(Base(s), f1_W, f2_W))) return -INFINITY;
  const std::vector<Vec2> vertices = VerticesW(pose);
  for (const Vec2& v : vertices) {
    if (v.y() < -kOnGround) return -INFINITY;
  }
  const double margin =
      s.pivot >= n ? LiftMargin(f, pose, options.lift_cone_fraction) : TipMargin(GroundContacts(vertices), f, pose);
  if (margin < -kMarginTol) return margin;
  if (Collides(pose, f1_W, f2_W)) return -INFINITY;
  return margin;
}

bool Model::Impl::IsValid(const State& s) const {
  if (s.grasp == kBroken || s.pivot < 0 || s.pivot >= 2 * n) return false;
  if (s.grasp == kNoGrasp) {
    if (s.pivot >= n) return false;
    const Vec3 pose = Pose(s);
    const std::vector<Vec2> vertices = VerticesW(pose);
    for (const Vec2& v : vertices) {
      if (v.y() < -kOnGround) return false;
    }
    if (Margin(GroundContacts(vertices), pose) < -kMarginTol) return false;
    return !(obstacles && world.ObjectCollides(poly, pose));
  }
  const std::optional<Fingers> f = FingersOf(s);
  return f && GraspedMargin(s, *f) >= -kMarginTol;
}

}  // namespace tippick::hybrid
