#include "planning/certify.h"

#include <cmath>

#include "tippick/mechanics/equilibrium.h"

namespace tippick::quasistatic {

bool PushesWithGravity(const std::vector<Contact>& ground, const Contact& finger, const Vec2& com_W) {
  constexpr double kBalance = 1e-4;  // m
  if (ground.size() != 1) return false;
  const Vec2& pivot = ground[0].p_W;
  const double lean = com_W.x() - pivot.x();  // gravity turns the object by -sign(lean)
  const double push = Cross(finger.p_W - pivot, finger.n_W);
  return std::abs(lean) > kBalance && push * -lean > 0;
}

double OneFingerMargin(const std::vector<Contact>& ground, const Contact& finger, double mass, const Vec2& com_W,
                       double g) {
  if (PushesWithGravity(ground, finger, com_W)) return -INFINITY;
  std::vector<Contact> contacts = ground;
  contacts.push_back(finger);
  return CheckEquilibrium(contacts, mass, com_W, g).margin;
}

std::optional<Handover> FindHandover(const std::function<bool(double)>& old_holds,
                                     const std::function<bool(double)>& new_holds, double turn) {
  double old_lo = 0.0, old_hi = turn, new_lo = 0.0, new_hi = turn;  // bands [0, old_lo], [new_hi, turn]
  for (int it = 0; it < 50; ++it) {
    const double a = 0.5 * (old_lo + old_hi), b = 0.5 * (new_lo + new_hi);
    (old_holds(a) ? old_lo : old_hi) = a;
    (new_holds(b) ? new_hi : new_lo) = b;
  }
  const double mid = 0.5 * (old_lo + new_hi);
  // The switch: off no farther into the turn than the old band's end or the middle,
  // on no nearer than the new band's start or the middle.
  const double off = std::abs(old_lo) < std::abs(mid) ? old_lo : mid;
  const double on = std::abs(new_hi) > std::abs(mid) ? new_hi : mid;
  if (std::abs(off) > 1e-9 && std::abs(on - off) < 1e-6 && old_holds(off) && new_holds(on)) return Handover{off, on};
  return std::nullopt;
}

}  // namespace tippick::quasistatic
