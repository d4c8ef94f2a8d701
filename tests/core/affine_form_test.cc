// SPDX-License-Identifier: MIT
#include "quadcert/core/affine_form.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "quadcert/model/fal_affine.h"

namespace qc {
namespace {

/// A form over three symbols: centre c, coefficients g, private radius e.
AffineForm make_form(double c, const std::array<double, 3>& g, double e) {
  std::vector<std::array<double, 1>> gens;
  for (double v : g) gens.push_back({v});
  return AffineForm::of(c, gens, 0) + AffineForm(Interval(-e, e));
}

/// The form's value at symbols eps, as an interval of the private part: [c + g·eps ± e].
Interval value_at(const AffineForm& f, const std::array<double, 3>& eps) {
  Interval v(f.centre());
  for (std::size_t j = 0; j < 3; ++j) v += Interval(f.coefficient(j)) * Interval(eps[j]);
  return v + Interval(-f.private_radius(), f.private_radius());
}

TEST(AffineFormTest, DifferenceOfAFormWithItselfHasNoSymbolsLeft) {
  const AffineForm x = make_form(2.0, {0.5, -0.25, 0.125}, 0.0);
  const AffineForm d = x - x;
  EXPECT_EQ(d.centre(), 0.0);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(d.coefficient(j), 0.0);
  // Rounding slack only: kRoundingSlack·u·(|c| + Σ|g|) per operation (make_form's sum and the
  // difference; terms about 6 here): below 10·4·2^-53·6 ≈ 3e-14.
  EXPECT_LT(d.private_radius(), 3e-14);
  // (2x + 3y) - x keeps x and 3y exactly.
  const AffineForm y = make_form(-1.0, {0.0, 1.0, 0.0}, 0.0);
  const AffineForm e = (2.0 * x + 3.0 * y) - x;
  EXPECT_DOUBLE_EQ(e.coefficient(0), 0.5);
  EXPECT_DOUBLE_EQ(e.coefficient(1), -0.25 + 3.0);
  EXPECT_LT(e.private_radius(), 1e-13);  // five operations of the same slack
}

// The soundness property of every operation: at every point of the operands (symbols ε in
// [-1, 1]³ shared, each private part anywhere in its radius) the exact result lies in the
// result form at the same ε. Checked on random forms and points; expected values are the
// double functions at the point (their rounding is far below the forms' radii here).
TEST(AffineFormTest, EveryOperationEnclosesItsValueAtEverySharedPoint) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  struct Op {
    std::string name;
    std::function<AffineForm(const AffineForm&, const AffineForm&)> form;
    std::function<double(double, double)> point;
  };
  const std::vector<Op> ops = {
      {"add", [](auto& a, auto& b) { return a + b; }, [](double a, double b) { return a + b; }},
      {"sub", [](auto& a, auto& b) { return a - b; }, [](double a, double b) { return a - b; }},
      {"mul", [](auto& a, auto& b) { return a * b; }, [](double a, double b) { return a * b; }},
      {"div", [](auto& a, auto& b) { return a / b; }, [](double a, double b) { return a / b; }},
      {"sqrt", [](auto& a, auto&) { return sqrt(a); },
       [](double a, double) { return std::sqrt(a); }},
      {"sin", [](auto& a, auto&) { return sin(a); }, [](double a, double) { return std::sin(a); }},
      {"cos", [](auto& a, auto&) { return cos(a); }, [](double a, double) { return std::cos(a); }},
      {"atan", [](auto& a, auto&) { return atan(a); },
       [](double a, double) { return std::atan(a); }},
      {"asin", [](auto& a, auto&) { return asin(a * 0.3); },
       [](double a, double) { return std::asin(a * 0.3); }},
      {"atan2", [](auto& a, auto& b) { return atan2(a, b); },
       [](double a, double b) { return std::atan2(a, b); }},
      {"square", [](auto& a, auto&) { return square(a - 2.0); },
       [](double a, double) { return (a - 2.0) * (a - 2.0); }},
      {"clamp", [](auto& a, auto&) { return clamp(a, 2.0, 2.5); },
       [](double a, double) { return std::min(std::max(a, 2.0), 2.5); }},
      {"fal", [](auto& a, auto&) { return fal(a - 2.0, 0.5, 0.05); },
       [](double a, double) { return fal(a - 2.0, 0.5, 0.05); }},
  };
  for (const Op& op : ops) {
    for (int trial = 0; trial < 200; ++trial) {
      // a in about [1.4, 2.6] (positive, straddling fal's and the clamp's kinks), b positive.
      const std::array<double, 3> ga{0.2 * unit(rng), 0.2 * unit(rng), 0.1 * unit(rng)};
      const std::array<double, 3> gb{0.2 * unit(rng), 0.1 * unit(rng), 0.1 * unit(rng)};
      const double ea = 0.05 * std::fabs(unit(rng)), eb = 0.05 * std::fabs(unit(rng));
      const double ca = 2.0 + 0.1 * unit(rng), cb = 1.5 + 0.1 * unit(rng);
      const AffineForm a = make_form(ca, ga, ea), b = make_form(cb, gb, eb);
      const AffineForm r = op.form(a, b);
      for (int p = 0; p < 50; ++p) {
        const std::array<double, 3> eps{unit(rng), unit(rng), unit(rng)};
        double xa = ca + ea * unit(rng), xb = cb + eb * unit(rng);
        for (std::size_t j = 0; j < 3; ++j) {
          xa += ga[j] * eps[j];
          xb += gb[j] * eps[j];
        }
        const double exact = op.point(xa, xb);
        const Interval in = value_at(r, eps);
        ASSERT_TRUE(in.lo() - 1e-12 <= exact && exact <= in.hi() + 1e-12)
            << op.name << " trial " << trial << ": " << exact << " not in [" << in.lo() << ", "
            << in.hi() << "]";
      }
    }
  }
}

// The linearisation is first-order tight: sin of a form of radius r has a private radius of
// order r² (the mean-value remainder), not r.
TEST(AffineFormTest, ElementaryFunctionRemainderIsSecondOrder) {
  for (double r : {1e-2, 1e-3, 1e-4}) {
    const AffineForm x = make_form(0.7, {r, 0.0, 0.0}, 0.0);
    const AffineForm y = sin(x);
    EXPECT_NEAR(y.coefficient(0), std::cos(0.7) * r, 2.0 * r * r);
    EXPECT_LT(y.private_radius(), 2.0 * r * r);
  }
}

TEST(AffineFormTest, DomainErrorsThrowAndPointsHaveValues) {
  const AffineForm x = make_form(0.0, {1.0, 0.0, 0.0}, 0.0);
  EXPECT_THROW(sqrt(x), NumericalFailure);
  EXPECT_THROW(AffineForm(1.0) / x, NumericalFailure);
  EXPECT_THROW(asin(x * 2.0), NumericalFailure);
  EXPECT_THROW(atan2(x, x), NumericalFailure);
  EXPECT_THROW(value_of(x), InvalidInput);
  EXPECT_EQ(value_of(AffineForm(3.5)), 3.5);
}

}  // namespace
}  // namespace qc
