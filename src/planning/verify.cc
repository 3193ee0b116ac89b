#include "tippick/planning/verify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "tippick/errors.h"
#include "tippick/geometry/polygon.h"
#include "tippick/mechanics/equilibrium.h"
#include "planning/number_text.h"
#include "planning/verify_steps.h"
#include "tippick/planning/printable.h"

namespace tippick {
namespace {

std::string Num(double v) { return NumberText(v, 9); }

std::string Pt(const Vec2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

double AngleBetween(const Vec2& a, const Vec2& b) {
  return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
}

// A first violation, carried out of the nested checks.
struct Violation {
  std::string rule;
  std::string what;
};

class PlanChecker {
 public:
  PlanChecker(const Plan& plan, const VerifyTolerances& tol) : plan_(plan), tol_(tol) {}

  VerifyReport Run() {
    VerifyReport report;
    report.waypoints = static_cast<int>(plan_.waypoints.size());
    if (plan_.status != PlanStatus::kSolved) {
      return Fail(report, -1, Violation{"plan", "status is '" + std::string(ToString(plan_.status)) +
                                                    "': " + PrintableText(plan_.reason)});
    }
    if (auto v = CheckRanges(plan_)) return Fail(report, v->waypoint, Violation{"plan", v->what});
    if (auto v = CheckPlanLevel()) return Fail(report, -1, *v);
    if (auto v = CheckSteps(plan_, tol_.length)) return Fail(report, v->waypoint, Violation{"steps", v->what});
    for (std::size_t k = 0; k < plan_.waypoints.size(); ++k) {
      if (auto v = CheckWaypoint(k)) return Fail(report, static_cast<int>(k), *v);
    }
    if (auto v = CheckStart()) return Fail(report, 0, *v);
    if (auto v = CheckEnd()) return Fail(report, report.waypoints - 1, *v);
    report.valid = true;
    return report;
  }

 private:
  static VerifyReport Fail(VerifyReport report, int waypoint, const Violation& v) {
    report.valid = false;
    report.waypoint = waypoint;
    report.rule = v.rule;
    report.violation = (waypoint >= 0 ? "waypoint " + std::to_string(waypoint) + ": " : "") + "rule " +
                       v.rule + ": " + v.what;
    return report;
  }

  std::optional<Violation> CheckPlanLevel() {
    // The numbers are in range (CheckRanges); now the shapes.
    try {
      polygon_.emplace(plan_.polygon);
    } catch (const InputError& e) {
      return Violation{"plan", std::string("object.polygon: ") + e.what()};
    }
    if (polygon_->vertices() != plan_.polygon) {
      return Violation{"plan", "object.polygon is not listed CCW with distinct corners"};
    }
    PrepareEdgeRejects();
    if (!Polygon(ConvexHull(plan_.polygon)).ContainsStrictly(plan_.com, 0.0)) {
      return Violation{"plan", "object.com " + Pt(plan_.com) + " lies outside the object's convex hull"};
    }
    return std::nullopt;
  }

  // ToWorld of every vertex, with one cosine and sine for the lot: the same arithmetic
  // as ToWorld, so the same numbers.
  std::vector<Vec2> WorldVertices(const Waypoint& w) const {
    const Vec3& pose = w.object_pose;
    const double c = std::cos(pose.z()), s = std::sin(pose.z());
    std::vector<Vec2> out;
    out.reserve(plan_.polygon.size());
    for (const Vec2& p : plan_.polygon) {
      out.emplace_back(c * p.x() - s * p.y() + pose.x(), s * p.x() + c * p.y() + pose.y());
    }
    return out;
  }

  // The edge loop of CheckFingerNormal skips an edge when the distance from p_B to it
  // exceeds tol_.length. When the polygon and p_B are of sane size (no overflow, no
  // edge so short that its squared length underflows) that distance is never NaN, and
  // an edge whose bounding box is more than edge_reach_ from p_B along x or y is
  // provably farther than tol_.length however the distance rounds (the slack is 1e-9
  // relative, ~10^6 times the rounding), so it can be skipped without computing it.
  void PrepareEdgeRejects() {
    double max_abs = 0.0, min_length2 = INFINITY;
    const std::size_t n = plan_.polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = plan_.polygon[i];
      max_abs = std::max({max_abs, std::abs(a.x()), std::abs(a.y())});
      min_length2 = std::min(min_length2, (plan_.polygon[i + 1 == n ? 0 : i + 1] - a).squaredNorm());
    }
    edge_rejects_ = max_abs < 1e100 && min_length2 > 1e-200 && std::isfinite(tol_.length) &&
                    tol_.length >= 0.0 && tol_.length < 1e100;
    edge_reach_ = tol_.length + 1e-9 * (max_abs + tol_.length) + 1e-150;
  }

  bool EdgeBoxFarFrom(const Vec2& p, const Vec2& a, const Vec2& b) const {
    return p.x() - std::max(a.x(), b.x()) > edge_reach_ || std::min(a.x(), b.x()) - p.x() > edge_reach_ ||
           p.y() - std::max(a.y(), b.y()) > edge_reach_ || std::min(a.y(), b.y()) - p.y() > edge_reach_;
  }

  Vec2 ToBody(const Waypoint& w, const Vec2& p_W) const {
    const double c = std::cos(w.object_pose.z()), s = std::sin(w.object_pose.z());
    const Vec2 d = p_W - w.object_pose.head<2>();
    return Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  }

  double Rotate(const Vec2& v, double theta, int component) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return component == 0 ? c * v.x() - s * v.y() : s * v.x() + c * v.y();
  }

  // Inward normals (world) a finger at body point p_B may have: the edge's normal, or
  // at a corner anything between the two edges' normals.
  std::optional<Violation> CheckFingerNormal(const Waypoint& w, const PlanContact& c) const {
    const Polygon& poly = *polygon_;
    const Vec2 p_B = ToBody(w, c.point);
    const double theta = w.object_pose.z();
    const Vec2 n_B(Rotate(c.normal, -theta, 0), Rotate(c.normal, -theta, 1));
    const int n = poly.size();
    const bool rejects = edge_rejects_ && std::abs(p_B.x()) < 1e100 && std::abs(p_B.y()) < 1e100;
    for (int i = 0; i < n; ++i) {
      const Vec2& a = poly.vertex(i);
      const Vec2& b = poly.vertex(i + 1);
      if (rejects && EdgeBoxFarFrom(p_B, a, b)) continue;  // farther than tol_.length
      const Vec2 ab = b - a;
      const double t = std::clamp((p_B - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((a + t * ab - p_B).norm() > tol_.length) continue;
      if ((n_B - poly.InwardNormal(i)).norm() <= tol_.normal) return std::nullopt;
      // At a corner: between the normals of the two edges that meet there.
      const bool at_start = (p_B - a).norm() <= tol_.length;
      const bool at_end = (p_B - b).norm() <= tol_.length;
      if (at_start || at_end) {
        const Vec2 n1 = poly.InwardNormal(at_start ? i - 1 : i);
        const Vec2 n2 = poly.InwardNormal(at_start ? i : i + 1);
        const double span = AngleBetween(n1, n2);
        const double to_n = AngleBetween(n1, n_B);
        const bool inside = span >= 0.0 ? (to_n >= -1e-9 && to_n <= span + 1e-9)
                                        : (to_n <= 1e-9 && to_n >= span - 1e-9);
        if (inside) return std::nullopt;
      }
    }
    return Violation{"2", std::string(ToString(c.with)) + " normal " + Pt(c.normal) + " at " + Pt(c.point) +
                              " is not the inward normal of the boundary there"};
  }

  std::optional<Violation> CheckContact(const Waypoint& w, const std::vector<Vec2>& verts,
                                        const PlanContact& c) const {
    if (std::abs(c.normal.norm() - 1.0) > tol_.normal) {
      return Violation{"2", std::string(ToString(c.with)) + " normal " + Pt(c.normal) + " is not a unit vector"};
    }
    const bool ground = c.with == Body::kGround;
    const double mu_allowed = ground ? plan_.mu_ground : plan_.mu_finger;
    if (!(c.mu >= 0.0) || c.mu > mu_allowed + 1e-12) {
      return Violation{"2", std::string(ToString(c.with)) + " contact mu " + Num(c.mu) + " exceeds the plan's friction " +
                                Num(mu_allowed)};
    }
    if (ground) {
      if (std::abs(c.point.y()) > tol_.length) {
        return Violation{"2", "ground contact at " + Pt(c.point) + " is not on the ground (y = 0)"};
      }
      if ((c.normal - Vec2(0, 1)).norm() > tol_.normal) {
        return Violation{"2", "ground contact normal " + Pt(c.normal) + " is not (0, 1)"};
      }
      if (!NearAVertex(verts, c.point)) {
        double nearest = INFINITY;
        for (const Vec2& v : verts) nearest = std::min(nearest, (v - c.point).norm());
        return Violation{"2", "ground contact at " + Pt(c.point) + " is " + Num(nearest) +
                                  " m from the nearest object vertex"};
      }
      return std::nullopt;
    }
    const int finger = c.with == Body::kFinger1 ? 0 : 1;
    const double off = (c.point - w.fingers[finger]).norm();
    if (off > tol_.length) {
      return Violation{"2", std::string(ToString(c.with)) + " contact at " + Pt(c.point) + " is " + Num(off) +
                                " m from the finger at " + Pt(w.fingers[finger])};
    }
    const Vec2 p_B = ToBody(w, c.point);
    if (polygon_->BoundaryFartherThan(p_B, tol_.length)) {
      const double gap = polygon_->BoundaryDistance(p_B);
      return Violation{"2", std::string(ToString(c.with)) + " contact at " + Pt(c.point) + " is " + Num(gap) +
                                " m off the object's boundary"};
    }
    return CheckFingerNormal(w, c);
  }

  std::optional<Violation> CheckWaypoint(std::size_t k) const {
    const Waypoint& w = plan_.waypoints[k];
    if (!w.object_pose.allFinite()) return Violation{"plan", "object pose is not finite"};
    // Rule 1: a rigid end-effector.
    const double distance = (w.fingers[0] - w.fingers[1]).norm();
    if (std::abs(distance - plan_.delta) > tol_.length) {
      return Violation{"1", "fingers are " + Num(distance) + " m apart, delta is " + Num(plan_.delta)};
    }
    // Rule 2: every contact is real.
    const std::vector<Vec2> verts = WorldVertices(w);
    int finger_contacts[2] = {0, 0};
    for (const PlanContact& c : w.contacts) {
      if (c.with != Body::kGround && ++finger_contacts[c.with == Body::kFinger1 ? 0 : 1] > 1) {
        return Violation{"2", std::string(ToString(c.with)) + " is listed twice"};
      }
      if (auto v = CheckContact(w, verts, c)) return v;
    }
    // Rule 3: nothing penetrates.
    for (std::size_t i = 0; i < verts.size(); ++i) {
      if (verts[i].y() < -tol_.length) {
        return Violation{"3", "object vertex " + std::to_string(i) + " is " + Num(-verts[i].y()) +
                                  " m below the ground"};
      }
    }
    for (int f = 0; f < 2; ++f) {
      if (w.fingers[f].y() < -tol_.length) {
        return Violation{"3", "finger" + std::to_string(f + 1) + " is below the ground"};
      }
      const Vec2 p_B = ToBody(w, w.fingers[f]);
      if (polygon_->ContainsStrictly(p_B, tol_.length)) {
        return Violation{"3", "finger" + std::to_string(f + 1) + " is " +
                                  Num(polygon_->BoundaryDistance(p_B)) + " m inside the object"};
      }
    }
    // Rule 4: static equilibrium with the listed contacts.
    std::vector<Contact> contacts;
    for (const PlanContact& c : w.contacts) contacts.push_back(Contact{c.point, c.normal, c.mu});
    const Vec2 com_W = ToWorld(w.object_pose, plan_.com);
    const EquilibriumResult eq = CheckEquilibrium(contacts, plan_.mass, com_W, plan_.gravity);
    if (!(eq.margin >= -tol_.equilibrium)) {
      return Violation{"4", "not in static equilibrium with its " + std::to_string(contacts.size()) +
                                " contacts (CoM would have to move " +
                                (std::isfinite(eq.margin) ? Num(-eq.margin) + " m" : std::string("without bound")) +
                                ")"};
    }
    // Rule 5: close enough to the previous waypoint.
    if (k > 0) {
      const Waypoint& p = plan_.waypoints[k - 1];
      const double rotation = std::abs(w.object_pose.z() - p.object_pose.z());
      if (rotation > tol_.max_rotation + 1e-12) {
        return Violation{"5", "object turns " + Num(rotation * 180.0 / M_PI) + " deg since the last waypoint"};
      }
      const double travel = (w.object_pose.head<2>() - p.object_pose.head<2>()).norm();
      if (travel > tol_.max_travel + 1e-12) {
        return Violation{"5", "object moves " + Num(travel) + " m since the last waypoint"};
      }
      for (int f = 0; f < 2; ++f) {
        const double d = (w.fingers[f] - p.fingers[f]).norm();
        if (d > tol_.max_travel + 1e-12) {
          return Violation{"5", "finger" + std::to_string(f + 1) + " moves " + Num(d) +
                                    " m since the last waypoint"};
        }
      }
    }
    return std::nullopt;
  }

  // Resting stably on an edge: two or more vertices on the ground with the CoM's foot
  // strictly between the outermost of them.
  std::optional<Violation> CheckResting(const Waypoint& w, const char* rule) const {
    const std::vector<Vec2> verts = WorldVertices(w);
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec2& v : verts) {
      if (v.y() <= tol_.length) {
        lo = std::min(lo, v.x());
        hi = std::max(hi, v.x());
      }
    }
    const double x = ToWorld(w.object_pose, plan_.com).x();
    if (!(hi - lo > tol_.length) || !(x > lo + tol_.length && x < hi - tol_.length)) {
      return Violation{rule, "the object does not rest stably on an edge (CoM x " + Num(x) +
                                 ", ground support [" + Num(lo) + ", " + Num(hi) + "])"};
    }
    return std::nullopt;
  }

  // A pick starts resting on an edge; a place starts with the object held in the air.
  std::optional<Violation> CheckStart() const {
    const Waypoint& w = plan_.waypoints.front();
    if (plan_.task == Task::kPick) return CheckResting(w, "start");
    for (const PlanContact& c : w.contacts) {
      if (c.with == Body::kGround) return Violation{"start", "a place must start with the object held, off the ground"};
    }
    return std::nullopt;
  }

  std::optional<Violation> CheckEnd() const {
    const Waypoint& w = plan_.waypoints.back();
    if (plan_.task == Task::kPlace) {
      for (const PlanContact& c : w.contacts) {
        if (c.with != Body::kGround) return Violation{"end", "a placed object still touches " + std::string(ToString(c.with))};
      }
      return CheckResting(w, "end");
    }
    bool finger_under = false;
    for (const PlanContact& c : w.contacts) {
      if (c.with == Body::kGround) return Violation{"end", "the lifted object still has a ground contact"};
      // The gravity-loaded finger: its normal within its friction cone around vertical.
      const double tilt = std::abs(AngleBetween(Vec2(0, 1), c.normal));
      if (tilt <= std::atan(c.mu) + 1e-9) finger_under = true;
    }
    double lowest = INFINITY;
    for (const Vec2& v : WorldVertices(w)) lowest = std::min(lowest, v.y());
    if (lowest < tol_.lift_clearance - tol_.length) {
      return Violation{"end", "the lowest vertex is " + Num(lowest) + " m above the ground, less than " +
                                  Num(tol_.lift_clearance)};
    }
    if (!finger_under) {
      return Violation{"end", "no finger is under the object (no finger normal inside its friction cone "
                              "around the vertical): the lift would hang on squeezing"};
    }
    return std::nullopt;
  }

  // Same as "the nearest vertex is at most tol_.length from p", i.e. not
  // (min over vertices of |v - p|, NaN skipped as std::min does, > tol_.length),
  // stopping at the first vertex within tol_.length. |v - p| >= |dx| (1 - 2 eps) as
  // rounded, so a vertex with |dx| or |dy| above tol_.length (1 + 1e-9) is farther.
  bool NearAVertex(const std::vector<Vec2>& verts, const Vec2& p) const {
    const double tol = tol_.length;
    const double reach = tol * (1.0 + 1e-9) + 1e-150;
    for (const Vec2& v : verts) {
      const Vec2 d = v - p;
      if (std::abs(d.x()) > reach || std::abs(d.y()) > reach) continue;
      if (d.norm() <= tol) return true;
    }
    return !(INFINITY > tol);
  }

  const Plan& plan_;
  const VerifyTolerances& tol_;
  std::optional<Polygon> polygon_;
  bool edge_rejects_ = false;
  double edge_reach_ = 0.0;
};

}  // namespace

VerifyReport VerifyPlan(const Plan& plan, const VerifyTolerances& tol) {
  return PlanChecker(plan, tol).Run();
}

}  // namespace tippick
