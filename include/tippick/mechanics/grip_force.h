#pragma once
/// How hard the fingers must press to hold a body: the least normal force over the
/// equilibrium force distributions.
///
/// With more than the three contact force components that balance requires, the
/// forces of a state are not determined by statics: any internal squeeze can be added.
/// The planners certify that SOME distribution inside the friction cones balances
/// gravity; this gives the gentlest one, the least total normal force the chosen
/// contacts (the fingers) must exert. A grasp that needs many times the object's
/// weight between the fingers (a cantilever) holds only while nothing yields.

#include <limits>
#include <vector>

#include "tippick/mechanics/contact.h"

namespace tippick {

/// The gentlest force distribution of a state: the forces that balance gravity with the
/// least total normal force on the counted contacts.
struct GripForces {
  bool balanced = false;  ///< some distribution inside the friction cones balances gravity
  double normal_total = std::numeric_limits<double>::infinity();  ///< N, counted contacts' sum
  std::vector<Vec2> f_W;  ///< N, the force each contact applies to the object (zero unless balanced)
};

/// The distribution MinimumNormalForce minimises over, with its forces: f_W[c] lies in
/// contact c's friction cone, sum f_W balances gravity (force and moment), and the
/// counted contacts' normal parts sum to normal_total. Several distributions can share
/// the minimum (the LP's optimum is then a face, not a vertex); this is the first basic
/// one in the enumeration order, the same for the same input. Throws as MinimumNormalForce.
GripForces MinimumNormalForces(const std::vector<Contact>& contacts, const std::vector<bool>& counted,
                               double mass, const Vec2& com_W, double g = kStandardGravity);

/// min sum_{c : counted[c]} N_c over contact forces f_c = N_c n_c + T_c t_c with
/// |T_c| <= mu_c N_c that balance gravity on a body of mass m at com_W; N; +infinity
/// when no distribution balances it. Exact up to rounding: the minimum of a linear
/// program is attained at a basic solution, forces on at most three linearly
/// independent cone edges, and every such support is tried (up to 56 for 4 contacts).
/// counted.size() must equal contacts.size(). Throws InputError(kInvalidData) for
/// non-finite inputs, a negative mu or mismatched sizes. MinimumNormalForces(...).normal_total.
double MinimumNormalForce(const std::vector<Contact>& contacts, const std::vector<bool>& counted,
                          double mass, const Vec2& com_W, double g = kStandardGravity);

/// The same minimum from CGAL's exact LP solver (reference for tests).
double MinimumNormalForceLP(const std::vector<Contact>& contacts, const std::vector<bool>& counted,
                            double mass, const Vec2& com_W, double g = kStandardGravity);

}  // namespace tippick
