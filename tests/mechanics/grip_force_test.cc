#include "tippick/mechanics/grip_force.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "tippick/errors.h"
#include "tippick/mechanics/equilibrium.h"

namespace tippick {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMass = 0.19;
constexpr double kWeight = kMass * kStandardGravity;

Contact At(double px, double py, double nx, double ny, double mu) {
  return Contact{Vec2(px, py), Vec2(nx, ny), mu};
}

// A seeded random case: 1 to 4 contacts (a quarter frictionless, as the planners'
// finger 2 can be), some counted, and a CoM; normals of length 0.5, 1.5 or 2.5 when
// `scaled_normals`, else unit.
struct GripCase {
  std::vector<Contact> contacts;
  std::vector<bool> counted;
  Vec2 com;
};
GripCase RandomCase(std::mt19937_64& rng, bool scaled_normals) {
  std::uniform_real_distribution<double> coord(-0.05, 0.05), angle(-M_PI, M_PI), mu(0.0, 0.9);
  std::uniform_int_distribution<int> count(1, 4);
  GripCase out;
  const int n = count(rng);
  for (int c = 0; c < n; ++c) {
    const double a = angle(rng);
    const double m = c % 4 == 3 ? 0.0 : mu(rng);
    const double len = scaled_normals ? 0.5 + (c % 3) : 1.0;
    out.contacts.push_back(At(coord(rng), coord(rng), len * std::cos(a), len * std::sin(a), m));
    out.counted.push_back(c % 2 == 0 || c == n - 1);
  }
  out.com = Vec2(coord(rng), coord(rng));
  return out;
}

// Both solvers on the same input.
void CheckBoth(const std::vector<Contact>& contacts, const std::vector<bool>& counted, const Vec2& com,
               double expected) {
  const double fast = MinimumNormalForce(contacts, counted, kMass, com);
  const double lp = MinimumNormalForceLP(contacts, counted, kMass, com);
  if (std::isinf(expected)) {
    CHECK(std::isinf(fast));
    CHECK(std::isinf(lp));
  } else {
    CHECK(fast == Approx(expected).epsilon(1e-9).margin(1e-12));
    CHECK(lp == Approx(expected).epsilon(1e-9).margin(1e-12));
  }
}

TEST_CASE("grip force: a block resting on its base needs none from the fingers", "[mechanics][grip]") {
  // Two ground corners plus a finger on the side: the ground can carry it all.
  const std::vector<Contact> contacts{At(0, 0, 0, 1, 0.6), At(0.05, 0, 0, 1, 0.6), At(0, 0.05, 1, 0, 0.5)};
  CheckBoth(contacts, {false, false, true}, Vec2(0.025, 0.05), 0.0);
  // Counting the ground too: its normal forces must carry the weight.
  CheckBoth(contacts, {true, true, true}, Vec2(0.025, 0.05), kWeight);
}

TEST_CASE("grip force: a finger right under the CoM carries the weight alone", "[mechanics][grip]") {
  const std::vector<Contact> contacts{At(0.02, 0, 0, 1, 0.5), At(0.0, 0.03, 0, -1, 0.5)};
  CheckBoth(contacts, {true, true}, Vec2(0.02, 0.01), kWeight);
}

TEST_CASE("grip force: a frictionless cantilever matches the lever rule", "[mechanics][grip]") {
  // Finger 1 under the object at x = d pushes up, finger 2 on top at x = 0 pushes
  // down, the CoM at x = L > d. Moments about finger 1: N2 d = W (L - d), and the
  // vertical balance N1 = W + N2; total W (2L - d) / d.
  const double d = 0.005, L = 0.06;
  const std::vector<Contact> contacts{At(d, 0, 0, 1, 0.0), At(0, 0.01, 0, -1, 0.0)};
  CheckBoth(contacts, {true, true}, Vec2(L, 0.02), kWeight * (2 * L - d) / d);
  // With friction the fingers can share the moment by tangential forces too, which
  // can only lower the minimum; it still cannot go below the weight.
  const std::vector<Contact> rough{At(d, 0, 0, 1, 0.5), At(0, 0.01, 0, -1, 0.5)};
  const double with_friction = MinimumNormalForce(rough, {true, true}, kMass, Vec2(L, 0.02));
  CHECK(with_friction <= kWeight * (2 * L - d) / d);
  CHECK(with_friction >= kWeight * (1 - 1e-12));
}

TEST_CASE("grip force: no distribution gives infinity", "[mechanics][grip]") {
  // One frictionless finger on a vertical face cannot hold anything up.
  CheckBoth({At(0, 0.02, 1, 0, 0.0)}, {true}, Vec2(0.02, 0.02), kInf);
  // A finger under the object but far from the CoM, frictionless: it would topple.
  CheckBoth({At(0, 0, 0, 1, 0.0)}, {true}, Vec2(0.02, 0.02), kInf);
}

TEST_CASE("grip force: rejects bad input", "[mechanics][grip]") {
  const std::vector<Contact> one{At(0, 0, 0, 1, 0.5)};
  CHECK_THROWS_AS(MinimumNormalForce(one, {true, false}, kMass, Vec2(0, 0)), InputError);
  CHECK_THROWS_AS(MinimumNormalForce({At(0, 0, 0, 1, -0.1)}, {true}, kMass, Vec2(0, 0)), InputError);
  CHECK_THROWS_AS(MinimumNormalForce(one, {true}, std::nan(""), Vec2(0, 0)), InputError);
}

TEST_CASE("grip force: basic-solution enumeration agrees with CGAL's exact LP", "[mechanics][grip]") {
  std::mt19937_64 rng(20261213);
  int feasible = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto [contacts, counted, com] = RandomCase(rng, /*scaled_normals=*/false);
    const double fast = MinimumNormalForce(contacts, counted, kMass, com);
    const double lp = MinimumNormalForceLP(contacts, counted, kMass, com);
    INFO("trial " << trial);
    if (std::isinf(lp)) {
      // The equilibrium test must agree that nothing balances gravity.
      CHECK(std::isinf(fast));
      CHECK_FALSE(CheckEquilibriumLP(contacts, kMass, com).in_equilibrium);
    } else {
      ++feasible;
      CHECK(fast == Approx(lp).epsilon(1e-7).margin(1e-9));
    }
  }
  CHECK(feasible >= 50);  // the sample exercises the minimisation, not only infeasibility
}

// The forces' checks: they balance gravity (closed form: the contacts' total force is
// (0, m g) and their moment about the origin m g com_x), each lies in its cone, and
// the counted normal parts sum to the reported total.
void CheckForces(const std::vector<Contact>& contacts, const std::vector<bool>& counted, const Vec2& com,
                 const GripForces& grip) {
  Vec2 total = Vec2::Zero();
  double moment = 0.0, normal_sum = 0.0;
  REQUIRE(grip.f_W.size() == contacts.size());
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const Vec2 n = contacts[c].n_W.normalized(), t(-n.y(), n.x());
    const Vec2& f = grip.f_W[c];
    total += f;
    moment += Cross(contacts[c].p_W, f);
    CHECK(f.dot(n) >= -1e-9 * kWeight);
    CHECK(std::abs(f.dot(t)) <= contacts[c].mu * f.dot(n) + 1e-9 * kWeight);
    if (counted[c]) normal_sum += f.dot(n);
  }
  CHECK(total.x() == Approx(0.0).margin(1e-9 * kWeight));
  CHECK(total.y() == Approx(kWeight).epsilon(1e-9));
  CHECK(moment == Approx(kWeight * com.x()).margin(1e-9 * kWeight));
  CHECK(normal_sum == Approx(grip.normal_total).epsilon(1e-9).margin(1e-12));
}

TEST_CASE("grip forces: a finger right under the CoM pushes straight up with the weight", "[mechanics][grip]") {
  const std::vector<Contact> contacts{At(0.02, 0, 0, 1, 0.5), At(0.0, 0.03, 0, -1, 0.5)};
  const GripForces grip = MinimumNormalForces(contacts, {true, true}, kMass, Vec2(0.02, 0.01));
  REQUIRE(grip.balanced);
  CHECK(grip.f_W[0].x() == Approx(0.0).margin(1e-12));
  CHECK(grip.f_W[0].y() == Approx(kWeight).epsilon(1e-12));
  CHECK(grip.f_W[1].norm() == Approx(0.0).margin(1e-12));
}

TEST_CASE("grip forces: the frictionless cantilever's forces are the lever rule's", "[mechanics][grip]") {
  // As above: N2 = W (L - d) / d down at finger 2, N1 = W + N2 up at finger 1.
  const double d = 0.005, L = 0.06;
  const std::vector<Contact> contacts{At(d, 0, 0, 1, 0.0), At(0, 0.01, 0, -1, 0.0)};
  const GripForces grip = MinimumNormalForces(contacts, {true, true}, kMass, Vec2(L, 0.02));
  REQUIRE(grip.balanced);
  const double n2 = kWeight * (L - d) / d;
  CHECK(grip.f_W[0].y() == Approx(kWeight + n2).epsilon(1e-9));
  CHECK(grip.f_W[1].y() == Approx(-n2).epsilon(1e-9));
  CHECK(grip.f_W[0].x() == Approx(0.0).margin(1e-12));
  CHECK(grip.f_W[1].x() == Approx(0.0).margin(1e-12));
}

TEST_CASE("grip forces: no distribution gives no forces", "[mechanics][grip]") {
  const GripForces grip = MinimumNormalForces({At(0, 0.02, 1, 0, 0.0)}, {true}, kMass, Vec2(0.02, 0.02));
  CHECK_FALSE(grip.balanced);
  CHECK(std::isinf(grip.normal_total));
  CHECK(grip.f_W[0].isZero(0.0));
}

TEST_CASE("grip forces balance gravity inside their cones at the LP's minimum", "[mechanics][grip]") {
  std::mt19937_64 rng(20261222);
  int feasible = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Unnormalised normals too: the forces are measured along the unit normal.
    const auto [contacts, counted, com] = RandomCase(rng, /*scaled_normals=*/true);
    const GripForces grip = MinimumNormalForces(contacts, counted, kMass, com);
    const double lp = MinimumNormalForceLP(contacts, counted, kMass, com);
    INFO("trial " << trial);
    CHECK(grip.normal_total == MinimumNormalForce(contacts, counted, kMass, com));
    if (std::isinf(lp)) {
      CHECK_FALSE(grip.balanced);
      continue;
    }
    ++feasible;
    REQUIRE(grip.balanced);
    CHECK(grip.normal_total == Approx(lp).epsilon(1e-7).margin(1e-9));
    CheckForces(contacts, counted, com, grip);
  }
  CHECK(feasible >= 50);
}

}  // namespace
}  // namespace tippick
