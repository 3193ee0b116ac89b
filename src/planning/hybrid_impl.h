#pragma once
// The hybrid model's state (hybrid_model.h): its geometry, certification, recording
// and operations, one file each (hybrid_geometry.cc, hybrid_certify.cc,
// hybrid_record.cc, hybrid_operations.cc). Private to src/planning.

#include <array>
#include <optional>
#include <vector>

#include "planning/hybrid_model.h"
#include "tippick/geometry/polygon.h"
#include "tippick/kinematics/dd_arm.h"
#include "tippick/mechanics/contact.h"
#include "tippick/planning/collision.h"

namespace tippick::hybrid {

inline constexpr double kSame = 1e-9;  // m: two boundary points this close are one

/// s with grasp kBroken: the result of an impossible operation.
inline State Broken(const State& s) {
  State out = s;
  out.grasp = kBroken;
  return out;
}

/// Which contacts a recorded waypoint lists.
enum class Phase { kResting, kBoth, kOnlyFinger1, kOnlyFinger2, kLifted };

struct Model::Impl {
  /// A point on the boundary: body frame, edge, arc length from vertex 0.
  struct BoundaryPoint {
    Vec2 p_B = Vec2::Zero();
    int edge = 0;
    double s = 0.0;
    bool usable = false;  ///< at least ContactInset from both ends of its edge
  };

  /// Both fingers of a grasped state, body frame.
  struct Fingers {
    BoundaryPoint f1, f2;
  };

  Impl(const PlanningProblem& p, const ModelOptions& o)
      : problem(p), options(o), poly(p.object.polygon), com_B(p.object.com), n(poly.size()),
        world(p.scene), obstacles(world.obstacle_count() > 0), arm(p.arm) {
    cumulative.push_back(0.0);
    for (int i = 0; i < n; ++i) cumulative.push_back(cumulative.back() + poly.EdgeLength(i));
    perimeter = cumulative.back();
    alpha = std::atan(p.mu_finger);
  }

  PlanningProblem problem;
  ModelOptions options;
  Polygon poly;
  Vec2 com_B;
  int n;
  std::vector<double> cumulative;  // arc length at vertex i, i = 0..n
  double perimeter = 0.0;
  double alpha = 0.0;              // half-angle of the finger friction cone
  CollisionWorld world;
  bool obstacles;
  std::optional<DdArm> arm;

  // --- geometry of states ---------------------------------------------------------

  BoundaryPoint Point(int edge, double t) const;

  BoundaryPoint AtArc(double u) const;

  // Boundary points at distance delta from c_B, in boundary order after arc length u.
  std::vector<BoundaryPoint> Circle(const Vec2& c_B, double u) const;

  // Boundary points at distance r from c_B, in boundary order after arc length u.
  std::vector<BoundaryPoint> Hits(const Vec2& c_B, double r, double u) const;

  std::optional<Fingers> FingersOf(const State& s) const;

  // The grasp: the midpoint of the finger contacts, world frame (where the hold turns
  // the object, HoldTurn and LiftRise).
  Vec2 GraspW(const Fingers& f, const Vec3& pose) const;

  Vec3 Pose(const State& s) const;

  // --- the arm ------------------------------------------------------------------------

  // The arm's motor axis for state s: the given point, or (first_pole) the pivot,
  // which never moves while the arm holds the object (tips turn about the axis only).
  Vec2 Base(const State& s) const;

  // A joint angle on the branch [min, min + 2 pi) of its range. A joint cannot pass
  // min + 2 pi k (for a range of 2 pi or less that is outside it or its end; wider
  // ranges are used only up to min + 2 pi), so along a motion this branch is
  // continuous, and a jump in it means the motion would pass the joint's end.
  static double Branch(double angle, const JointLimits& j);

  // (theta1, theta2) holding finger 1 at f1_W and finger 2 at f2_W: theta1 = the angle
  // of finger 1 about the axis, theta2 = phi - phi_offset.
  Vec2 Joints(const Vec2& base, const Vec2& f1_W, const Vec2& f2_W) const;

  // The arm holds finger 1 at f1_W and finger 2 at f2_W: finger 1 on the circle of
  // radius link_a about the axis (within the reach tolerance), both joints in range.
  // True without an arm.
  bool ArmTakes(const Vec2& base, const Vec2& f1_W, const Vec2& f2_W) const;

  // The arm moves from one finger pose to the next, a small step apart, without
  // passing a joint's end. True without an arm.
  bool ArmMoves(const Vec2& base, const Vec2& f1_from, const Vec2& f2_from, const Vec2& f1_to,
                const Vec2& f2_to) const;

  // How far the lift raises the object of state s (lifted or not): from its pose on
  // the ground until it clears it by lift_height, also turned in the hold (LiftRise).
  double LiftRiseOf(const State& s) const;

  // The arm's lift: motor 1 alone turns finger 1 about the axis (phi fixed), from
  // angle a0 to a1 on the circle of radius r, towards the circle's top, until the
  // object has risen LiftRiseOf(s). None when the circle does not rise that far or finger
  // 1 is straight above the axis (the motion would start sideways).
  struct LiftArc {
    Vec2 centre = Vec2::Zero();
    double r = 0.0, a0 = 0.0, a1 = 0.0;
    Vec2 At(double f) const {
      const double a = a0 + f * (a1 - a0);
      return centre + r * Vec2(std::cos(a), std::sin(a));
    }
  };
  std::optional<LiftArc> ArmLiftArc(const State& s) const;

  // The lifted pose's translation from the pose on the ground.
  std::optional<Vec2> LiftOffset(const State& s) const;

  std::vector<Vec2> VerticesW(const Vec3& pose) const;

  // --- mechanics --------------------------------------------------------------------

  std::vector<Contact> GroundContacts(const std::vector<Vec2>& vertices_W) const;

  Contact FingerContact(const BoundaryPoint& f, const Vec3& pose, double mu) const;

  double Margin(const std::vector<Contact>& contacts, const Vec3& pose) const;

  double WithOneFinger(const std::vector<Contact>& ground, const BoundaryPoint& f, const Vec3& pose) const;


  double TipMargin(const std::vector<Contact>& ground, const Fingers& f, const Vec3& pose) const;

  double Tilt(const BoundaryPoint& f, const Vec3& pose) const;


  // `fraction` of the friction cone's half-angle bounds the under finger's tilt, as
  // held and as turned in the hold (HoldTurn); the turn, which rolls the object about
  // the grasp, must leave both fingers on their faces; and the fingers must hold the
  // object as held and as swung by kHoldOvershoot times the turn (SwungPose).
  double LiftMargin(const Fingers& f, const Vec3& pose, double fraction) const;

  bool AboveGround(const Vec2& finger_W) const;

  // Object, fingers and gripper body against the obstacles, and the gripper's bar
  // and shafts against the ground (also on a bare table).
  bool Collides(const Vec3& pose, const Vec2& f1_W, const Vec2& f2_W, bool with_object = true) const;

  // The certifying margin of a grasped state, or -infinity when a geometric
  // condition fails.
  double GraspedMargin(const State& s, const Fingers& f) const;

  bool IsValid(const State& s) const;

  // --- recording --------------------------------------------------------------------

  void AddStep(Trace* trace, const PlanStep& step) const;

  void Record(Trace* trace, const Vec3& pose, const Fingers& f, const Vec2& f1_W, const Vec2& f2_W, Phase phase,
              double margin) const;

  void RecordAt(Trace* trace, const State& s, const Fingers& f, Phase phase, double margin) const;

  // --- the idle finger standing off while tipping (ModelOptions::tip_clearance) --------
  // The recording: the search's states have both fingers on the object, and the
  // ground and one finger certify every tip increment (whose size allows for where
  // the idle finger would stand, StandoffTurnsOf). The trace stands the finger
  // the object does not need off its face (standoff.h), as the analytic planner's
  // does: from the start of a tip (or the first increment that allows it) until the
  // holder gives out, an obstacle or the ground is in the idle finger's way, or a lift
  // or a regrasp needs both fingers (a swing about the holder goes on from the standoff).

  // Ground and finger i (0, 1) alone hold the object at `pose`: the margin, or -inf.
  double HolderMargin(const Fingers& f, int i, const Vec3& pose) const;

  // The idle finger, with the gripper turned by `turn` about `holder`, is above the
  // ground and clear of the obstacles, and the arm takes the fingers.
  bool StandoffClear(const State& s, const Vec3& pose, const Fingers& f, int holder, double turn) const;

  // A tip waypoint at `pose`: both fingers on the object, or the holder alone with the
  // other standing off.
  void RecordTip(Trace* trace, const Vec3& pose, const Fingers& f, double margin) const;

  // Records a turn of the gripper about the holder from trace->turn to `to`, the
  // object still (Recorder::TurnIdle).
  void TurnIdle(Trace* trace, const Vec3& pose, const Fingers& f, double to) const;

  // The gripper's turn about finger `holder` (0, 1) that stands the other off its face
  // (standoff.h), for both holders: a property of the grasp alone (found in the body
  // frame; the ground is checked where a standoff is made), so that a tip's increments
  // can allow for where the idle finger will be recorded whether or not a trace is
  // kept. None for a holder without one, and for both with tip_clearance 0.
  using StandoffTurns = std::array<std::optional<double>, 2>;
  StandoffTurns StandoffTurnsOf(const Fingers& f) const;

  // With both fingers on the object at state s, before the increment to `next`: the
  // finger the object needs least stands off, where it can (the other holds it alone,
  // here and at `next`, with the larger margin).
  void StandOff(Trace* trace, const State& s, const State& next, const Fingers& f, const StandoffTurns& turns) const;

  // Both fingers back on the object at `pose`.
  void StandBack(Trace* trace, const Vec3& pose, const Fingers& f) const;

  // The holder cannot go on through the increment that turns state `cur` by `turn`
  // about its pivot. Returns the state the recording then stands at, both fingers on
  // the object or the other holding alone. As the analytic planner's handover: where a
  // band of poses has both fingers holding alone (margins > 0), they switch in its
  // middle with the object still; where the bands only meet (a box at the balance,
  // both margins 0) the object turns across the meeting point with both on it, by at
  // most 1 urad. Otherwise both turn back onto the object at `cur`, and the increment
  // is made with both on it unless the other can hold it alone.
  State HandOver(Trace* trace, const State& cur, double turn, const Fingers& f) const;

  // The standoff can go on to state `next`: the holder still holds there alone and
  // the idle finger stays clear.
  bool StandoffHolds(const Trace& trace, const State& next, const Fingers& f) const;

  // --- operations -------------------------------------------------------------------

  // Where the arm can put finger 1 on a resting object: a boundary point link_a
  // from the motor axis; with first_pole the axis is either end of the resting edge
  // (the pole of the first tip), and the state's pivot names that end.
  struct ArmSpot {
    double u = 0.0;
    int pivot = 0;
    double x = 0.0;
  };
  std::vector<ArmSpot> ArmSpots(const State& s) const;

  State Approach(const State& s, const Control& c, Trace* trace) const;

  // A grasped resting state as the end of an approach: valid, and recorded.
  bool Approached(const State& out, Trace* trace) const;

  // Largest rotation about pivot_W that keeps the object's origin, the fingers and
  // where either would stand off (`turns`) within max_travel.
  double MaxIncrement(const Vec3& pose, const Vec2& pivot_W, const Fingers& f, const StandoffTurns& turns) const;

  State Tip(const State& s, const Control& c, Trace* trace) const;

  // Lowest y of the arc of radius delta about a centre at height cy, from world angle
  // a0 through the signed angle swing.
  double LowestOnArc(double cy, double a0, double swing) const;

  // A boundary point the moving finger reaches, swinging about the staying one.
  struct Landing {
    BoundaryPoint point;
    double swing = 0.0;  ///< signed angle about the staying finger, rad
  };

  std::optional<Landing> SwingTarget(const BoundaryPoint& stay, const BoundaryPoint& move, double dir) const;

  // The arc of radius delta about `stay` from angle `start` through `swing` (body frame)
  // passes no corner of the object nearer than options.swing_clearance, but those that
  // near its ends `from` and `to`. A corner's nearest point on the circle is on its ray
  // from the centre; off the arc, an end of the arc is nearer, and the ends are exempt.
  bool SwingClearsCorners(const Vec2& stay, const Vec2& from, const Vec2& to, double start, double swing) const;

  State Regrasp(const State& s, const Control& c, bool about_finger1, Trace* trace) const;

  State Lift(const State& s, Trace* trace) const;
};

}  // namespace tippick::hybrid
