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

bool Model::Impl::OnFaceAfter(const BoundaryPoint& b, double slide) const {
  const double len = poly.EdgeLength(b.edge);
  const double along = b.s - cumulative[static_cast<std::size_t>(b.edge)];
  const double keep = ContactInset(len) + slide - 1e-12;
  return along >= keep && len - along >= keep;
}

double Model::Impl::LiftMargin(const Fingers& f, const Vec3& pose, double fraction) const {
  double best = -INFINITY;
  const double max_tilt = fraction * alpha + 1e-12;
  const Vec2 grasp = GraspW(f, pose), com_W = ToWorld(pose, com_B);
  const double turn = HoldTurn(grasp, com_W, problem.object.mass * problem.gravity, problem.gripper.hold_stiffness);
  const double slide = std::abs(turn) * 0.5 * problem.gripper.delta;
  if (!OnFaceAfter(f.f1, slide) || !OnFaceAfter(f.f2, slide)) return -INFINITY;
  const Vec3 turned(pose.x(), pose.y(), pose.z() + turn);
  for (int under = 0; under < 2; ++under) {
    const BoundaryPoint& a = under == 0 ? f.f1 : f.f2;
    const BoundaryPoint& b = under == 0 ? f.f2 : f.f1;
    if (Tilt(a, pose) > max_tilt || Tilt(a, turned) > max_tilt) continue;
    // The force bound as planned (GripForceNeeded, robustness.h, prices the plan so).
    if (!GripWithin(FingerContact(a, pose, problem.mu_finger), FingerContact(b, pose, 0.0), problem.mu_finger,
                    problem.object.mass, com_W, problem.gravity, problem.gripper.max_grip_force)) {
      continue;
    }
    // The hold must hold as planned and as the hold's give turns it (a hold that the
    // fingers' pushes alone carry, CoM between them, tips off one finger when the
    // turn carries the CoM past it). The ground lets go of the object at once, so the
    // turn swings to up to kHoldOvershoot times its static value.
    double margin = INFINITY;
    for (const Vec3& at : {pose, SwungPose(pose, turn)}) {
      const Contact c_under = FingerContact(a, at, problem.mu_finger), c_other = FingerContact(b, at, 0.0);
      // The push must hold with its contact a little to either side (quasistatic.h).
      for (const Contact& aside : LiftPushesAside(c_other)) {
        if (Margin({c_under, aside}, at) < -kMarginTol) margin = -INFINITY;
      }
      margin = std::min(margin, Margin({c_under, c_other}, at));
    }
    best = std::max(best, margin);
  }
  return best;
}

bool Model::Impl::AboveGround(const Vec2& finger_W) const { return finger_W.y() >= problem.gripper.finger_radius - 1e-12; }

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
