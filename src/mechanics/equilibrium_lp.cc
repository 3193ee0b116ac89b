// The reference solutions on CGAL's exact LP solver. Kept apart from the fast tests
// because the QP headers are heavy to compile; only tests are meant to call these.

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <cmath>
#include <limits>
#include <vector>

#include "tippick/errors.h"
#include "tippick/mechanics/equilibrium.h"
#include "tippick/mechanics/grip_force.h"

namespace tippick {
namespace {

using Program = CGAL::Quadratic_program<double>;
// Gmpzf represents every double exactly, so the solver works on the exact inputs.
using Solution = CGAL::Quadratic_program_solution<CGAL::Gmpzf>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Bland's rule: slow but simple and cycle-free. The default partial pricing trips a
// precondition of CGAL 5.5 (QP__partial_base.h, "it >= active_set_begin()") on cones
// with duplicated columns, and a reference must not rest on a violated precondition.
Solution Solve(const Program& lp) {
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(CGAL::QP_BLAND);
  return CGAL::solve_linear_program(lp, CGAL::Gmpzf(), options);
}

bool AllFinite(const std::vector<Wrench>& generators) {
  for (const Wrench& g : generators) {
    if (!g.allFinite()) return false;
  }
  return true;
}

// Equality rows sum_j G(r, j) lambda_j = rhs(r) with lambda >= 0 (the default bounds).
Program ConeProgram(const std::vector<Wrench>& generators, const Wrench& rhs) {
  Program lp(CGAL::EQUAL, true, 0.0, false, 0.0);
  for (int j = 0; j < static_cast<int>(generators.size()); ++j) {
    for (int r = 0; r < 3; ++r) {
      if (generators[j][r] != 0.0) lp.set_a(j, r, generators[j][r]);
    }
  }
  for (int r = 0; r < 3; ++r) lp.set_b(r, rhs[r]);
  return lp;
}

// Optimises +-s over the cone program with one extra free column -e_tau for s.
// Returns the optimal s, +-infinity when unbounded, NaN when infeasible.
double ExtremeShift(const std::vector<Wrench>& generators, const Wrench& rhs, bool maximise) {
  Program lp = ConeProgram(generators, rhs);
  const int s = static_cast<int>(generators.size());
  lp.set_a(s, 2, -1.0);
  lp.set_l(s, false);
  lp.set_c(s, maximise ? -1.0 : 1.0);
  const Solution solution = Solve(lp);
  if (solution.is_infeasible()) return std::numeric_limits<double>::quiet_NaN();
  if (solution.is_unbounded()) return maximise ? kInfinity : -kInfinity;
  const double value = CGAL::to_double(solution.objective_value());
  return maximise ? -value : value;
}

}  // namespace

bool IsInConeLP(const std::vector<Wrench>& generators, const Wrench& w) {
  if (!w.allFinite() || !AllFinite(generators)) return false;
  if (generators.empty()) return w.isZero(0.0);
  const Program lp = ConeProgram(generators, w);
  return !Solve(lp).is_infeasible();
}

// Same target as the fast test: (0, 1, c_x + s) in the cone of sign(m g) * generators.
EquilibriumResult CheckEquilibriumLP(const std::vector<Contact>& contacts, double mass,
                                     const Vec2& com_W, double g) {
  EquilibriumResult result;
  const double weight = mass * g;
  if (weight == 0.0) {
    result.shifts = {false, -kInfinity, kInfinity};
  } else if (!contacts.empty()) {
    std::vector<Wrench> generators = WrenchConeGenerators(contacts);
    if (weight < 0.0) {
      for (Wrench& w : generators) w = -w;
    }
    const Wrench rhs(0.0, 1.0, com_W.x());
    const double high = ExtremeShift(generators, rhs, true);
    if (!std::isnan(high)) {
      result.shifts = {false, ExtremeShift(generators, rhs, false), high};
    }
  }
  result.margin = MarginOf(result.shifts);
  result.in_equilibrium = result.margin >= 0.0;
  return result;
}

// min sum cost_k lambda_k subject to the cone program with rhs -W_gravity.
double MinimumNormalForceLP(const std::vector<Contact>& contacts, const std::vector<bool>& counted,
                            double mass, const Vec2& com_W, double g) {
  if (counted.size() != contacts.size()) ThrowInvalidData("grip force: one counted flag per contact");
  const Wrench target = -GravityWrench(mass, com_W, g);
  if (target.isZero(0.0)) return 0.0;
  std::vector<Contact> unit = contacts;
  for (Contact& c : unit) {
    if (c.n_W.norm() > 0) c.n_W.normalize();
  }
  const std::vector<Wrench> generators = WrenchConeGenerators(unit);
  if (!AllFinite(generators) || !target.allFinite()) ThrowInvalidData("grip force: input is not finite");
  if (generators.empty()) return kInfinity;
  Program lp = ConeProgram(generators, target);
  for (std::size_t k = 0; k < generators.size(); ++k) {
    if (counted[k / 2]) lp.set_c(static_cast<int>(k), 1.0);
  }
  const Solution solution = Solve(lp);
  if (solution.is_infeasible()) return kInfinity;
  return CGAL::to_double(solution.objective_value());
}

}  // namespace tippick
