// SPDX-License-Identifier: MIT
// CMA-ES (Hansen's 2016 tutorial) on known functions: the sphere and Rosenbrock's valley reach
// their minima inside a box, a minimum on the box's corner is reached by the repair, a seed
// reproduces its run and another seed changes it, and the budget is kept.
#include "quadcert/falsify/cmaes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "quadcert/core/error.h"

namespace qc {
namespace {

CmaesBatchObjective batch_of(double (*f)(const std::vector<double>&)) {
  return [f](const std::vector<std::vector<double>>& xs) {
    std::vector<double> v;
    for (const auto& x : xs) v.push_back(f(x));
    return v;
  };
}

/// Sphere centred at c_i = 0.1·(i+1): minimum 0 there.
double shifted_sphere(const std::vector<double>& x) {
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) s += std::pow(x[i] - 0.1 * double(i + 1), 2);
  return s;
}

/// Rosenbrock: minimum 0 at (1, ..., 1).
double rosenbrock(const std::vector<double>& x) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    s += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
  return s;
}

/// Linear, decreasing in every coordinate: on [-1, 2]^n its minimum is the corner (2, ..., 2).
double linear(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s -= v;
  return s;
}

TEST(Cmaes, ReachesTheMinimumOfAShiftedSphere) {
  CmaesOptions o;
  o.max_evaluations = 3000;
  const std::vector<double> lo(5, -2.0), hi(5, 3.0);
  const CmaesResult r = cmaes_minimize(batch_of(shifted_sphere), lo, hi, o);
  EXPECT_LT(r.best_f, 1e-10);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(r.best_x[i], 0.1 * double(i + 1), 1e-5);
  EXPECT_LE(r.evaluations, o.max_evaluations);
}

TEST(Cmaes, FollowsRosenbrocksValleyToItsMinimum) {
  CmaesOptions o;
  o.max_evaluations = 20000;
  const std::vector<double> lo(4, -2.0), hi(4, 2.0);
  const CmaesResult r = cmaes_minimize(batch_of(rosenbrock), lo, hi, o);
  EXPECT_LT(r.best_f, 1e-8);
  for (double v : r.best_x) EXPECT_NEAR(v, 1.0, 1e-3);
}

TEST(Cmaes, ReachesAMinimumOnTheBoxCornerAndNeverLeavesTheBox) {
  CmaesOptions o;
  o.max_evaluations = 400;
  const std::vector<double> lo(3, -1.0), hi(3, 2.0);
  bool inside = true;
  const CmaesBatchObjective f = [&](const std::vector<std::vector<double>>& xs) {
    std::vector<double> v;
    for (const auto& x : xs) {
      for (double e : x) inside = inside && e >= -1.0 && e <= 2.0;
      v.push_back(linear(x));
    }
    return v;
  };
  const CmaesResult r = cmaes_minimize(f, lo, hi, o);
  EXPECT_TRUE(inside);
  // The corner's value is -6; the projection puts samples exactly on it.
  EXPECT_EQ(r.best_f, -6.0);
}

TEST(Cmaes, ASeedReproducesItsRunAndAnotherSeedChangesIt) {
  CmaesOptions o;
  o.max_evaluations = 200;
  const std::vector<double> lo(3, -2.0), hi(3, 2.0);
  const CmaesResult a = cmaes_minimize(batch_of(rosenbrock), lo, hi, o);
  const CmaesResult b = cmaes_minimize(batch_of(rosenbrock), lo, hi, o);
  EXPECT_EQ(a.best_x, b.best_x);
  EXPECT_EQ(a.best_f, b.best_f);
  o.seed = 2;
  const CmaesResult c = cmaes_minimize(batch_of(rosenbrock), lo, hi, o);
  EXPECT_NE(a.best_x, c.best_x);
}

TEST(Cmaes, KeepsTheBudgetAndStopsWhenTheObjectiveSaysSo) {
  CmaesOptions o;
  o.max_evaluations = 37;  // not a multiple of λ = 4 + floor(3 ln 2) = 6
  long calls = 0;
  const CmaesBatchObjective count = [&](const std::vector<std::vector<double>>& xs) {
    calls += long(xs.size());
    return std::vector<double>(xs.size(), 1.0);
  };
  const std::vector<double> lo(2, 0.0), hi(2, 1.0);
  EXPECT_EQ(cmaes_minimize(count, lo, hi, o).evaluations, 37);
  EXPECT_EQ(calls, 37);
  // An objective that returns fewer values than points stops the search after them.
  const CmaesBatchObjective stop = [](const std::vector<std::vector<double>>& xs) {
    return std::vector<double>(xs.size() - 1, 1.0);
  };
  const CmaesResult r = cmaes_minimize(stop, lo, hi, o);
  EXPECT_EQ(r.evaluations, 5);
  EXPECT_EQ(r.stop_reason, "stopped by the objective");
}

TEST(Cmaes, BadOptionsAndBoxesAreRejectedNamingTheKey) {
  CmaesOptions o;
  o.initial_sigma = 0.0;
  const std::vector<double> lo(2, 0.0), hi(2, 1.0);
  try {
    cmaes_minimize(batch_of(linear), lo, hi, o);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cmaes.initial_sigma = 0", 0), 0u) << e.what();
  }
  EXPECT_THROW(cmaes_minimize(batch_of(linear), {0.0, 1.0}, {1.0, 1.0}, CmaesOptions{}),
               InvalidInput);
}

}  // namespace
}  // namespace qc
