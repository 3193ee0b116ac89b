#include "tippick/mechanics/grip_force.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tippick/errors.h"

namespace tippick {
namespace {

void CheckInputs(const std::vector<Contact>& contacts, const std::vector<bool>& counted, double mass,
                 const Vec2& com_W, double g) {
  auto demand = [](double v, const char* what) {
    if (!std::isfinite(v)) ThrowInvalidData(std::string("grip force: ") + what + " is not finite");
  };
  demand(mass, "mass");
  demand(g, "gravity");
  demand(com_W.x(), "CoM x");
  demand(com_W.y(), "CoM y");
  if (counted.size() != contacts.size()) ThrowInvalidData("grip force: one counted flag per contact");
  for (const Contact& c : contacts) {
    demand(c.p_W.x(), "contact point x");
    demand(c.p_W.y(), "contact point y");
    demand(c.n_W.x(), "contact normal x");
    demand(c.n_W.y(), "contact normal y");
    demand(c.mu, "friction coefficient");
    if (c.mu < 0) ThrowInvalidData("grip force: negative friction coefficient");
  }
}

}  // namespace

// Unknowns: a weight lambda_k >= 0 on each cone edge g_k = (n +- mu t) as a wrench;
// sum lambda_k g_k = -W_gravity (three rows). A contact's normal force is the sum of
// its two weights (each edge has a unit normal part), so the objective is
// sum_k cost_k lambda_k with cost 1 on counted contacts' edges. The feasible set is a
// polyhedron in lambda >= 0 and the objective is bounded below (by 0), so when it is
// feasible its minimum is attained at a vertex: a solution whose non-zero weights sit
// on linearly independent columns, at most three of them. A contact's force is the
// force part of its edges' weighted sum.
GripForces MinimumNormalForces(const std::vector<Contact>& contacts, const std::vector<bool>& counted,
                               double mass, const Vec2& com_W, double g) {
  CheckInputs(contacts, counted, mass, com_W, g);
  GripForces out;
  out.f_W.assign(contacts.size(), Vec2::Zero());
  const Wrench target = -GravityWrench(mass, com_W, g);
  if (target.isZero(0.0)) {
    out.balanced = true;
    out.normal_total = 0.0;
    return out;
  }
  std::vector<Wrench> edges;
  std::vector<double> cost;
  std::vector<std::size_t> owner;  // the contact of each edge
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    Contact unit = contacts[c];
    const double len = unit.n_W.norm();
    if (len > 0) unit.n_W /= len;  // forces are measured along the unit normal
    for (const Wrench& e : FrictionConeEdges(unit)) {
      edges.push_back(e);
      cost.push_back(counted[c] ? 1.0 : 0.0);
      owner.push_back(c);
    }
  }
  const int n = static_cast<int>(edges.size());
  const double scale = target.norm();
  std::vector<int> best_support;
  Eigen::VectorXd best_weights;
  // Weights on the edges `support` that reproduce the target, if independent, exact
  // (to rounding) and non-negative; kept when their cost is the least so far.
  auto try_support = [&](const int* support, int k) {
    Eigen::Matrix<double, 3, Eigen::Dynamic> a(3, k);
    for (int j = 0; j < k; ++j) a.col(j) = edges[static_cast<std::size_t>(support[j])];
    const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 3, Eigen::Dynamic>> qr(a);
    if (qr.rank() < k) return;
    Eigen::VectorXd x = qr.solve(target);
    if (!((a * x - target).norm() <= 1e-9 * scale)) return;
    double total = 0;
    for (int j = 0; j < k; ++j) {
      if (x[j] < -1e-12 * scale) return;
      x[j] = std::max(0.0, x[j]);
      total += cost[static_cast<std::size_t>(support[j])] * x[j];
    }
    if (!(total < out.normal_total)) return;
    out.normal_total = total;
    best_support.assign(support, support + k);
    best_weights = x;
  };
  for (int i = 0; i < n; ++i) {
    const int one[1] = {i};
    try_support(one, 1);
    for (int j = i + 1; j < n; ++j) {
      const int two[2] = {i, j};
      try_support(two, 2);
      for (int l = j + 1; l < n; ++l) {
        const int three[3] = {i, j, l};
        try_support(three, 3);
      }
    }
  }
  out.balanced = !best_support.empty();
  for (std::size_t j = 0; j < best_support.size(); ++j) {
    const std::size_t e = static_cast<std::size_t>(best_support[j]);
    out.f_W[owner[e]] += best_weights[static_cast<Eigen::Index>(j)] * edges[e].head<2>();
  }
  return out;
}

double MinimumNormalForce(const std::vector<Contact>& contacts, const std::vector<bool>& counted,
                          double mass, const Vec2& com_W, double g) {
  return MinimumNormalForces(contacts, counted, mass, com_W, g).normal_total;
}

}  // namespace tippick
