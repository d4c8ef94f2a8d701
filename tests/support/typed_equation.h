// SPDX-License-Identifier: MIT
#pragma once
// Reusable checks for an equation written once and templated on the scalar (issue 8 §1): an
// equation is given as a generic callable `f(const std::vector<S>& x) -> std::vector<S>` and is
// evaluated on double, qc::AutoDiff, qc::Interval and qc::MpfiInterval. The checks:
//  - expect_ad_matches_fd: AD value equals the double value, AD derivatives match central
//    finite differences of the double evaluation;
//  - expect_interval_encloses: the Interval enclosure over a box overlaps the 128-bit MPFI
//    enclosure of the value at random points of the box (both are sound, so they must meet);
//  - expect_widths_shrink: the enclosure width falls as the box shrinks.
// tests/core/equations_typed_test.cc uses it; other equations (the ESO error system (18)-(19),
// PD (24)) add their own test files with the same three calls.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/autodiff.h"
#include "core/interval.h"
#include "core/mpfi_interval.h"

namespace qc::typed_equation {

/// Precision of the reference evaluations. [bits]
inline constexpr long kReferenceBits = 128;

/// AD value == double value (to rounding) and ∂f_j/∂x_i == central difference with step h.
template <class F>
void expect_ad_matches_fd(const std::string& name, F f, const std::vector<double>& x0, double h,
                          double tol) {
  const int n = static_cast<int>(x0.size());
  std::vector<AutoDiff> xa;
  for (int i = 0; i < n; ++i) xa.push_back(make_variable(x0[i], n, i));
  const std::vector<AutoDiff> ya = f(xa);
  const std::vector<double> y0 = f(x0);
  ASSERT_EQ(ya.size(), y0.size()) << name;
  for (std::size_t j = 0; j < y0.size(); ++j) {
    EXPECT_NEAR(ya[j].value(), y0[j], 1e-12 * (1.0 + std::fabs(y0[j]))) << name << " out " << j;
  }
  for (int i = 0; i < n; ++i) {
    std::vector<double> xp = x0, xm = x0;
    xp[i] += h;
    xm[i] -= h;
    const std::vector<double> yp = f(xp), ym = f(xm);
    for (std::size_t j = 0; j < y0.size(); ++j) {
      const double fd = (yp[j] - ym[j]) / (2.0 * h);
      const auto& d = ya[j].derivatives();
      const double ad = d.size() > i ? d(i) : 0.0;  // a constant output has no derivatives
      EXPECT_NEAR(ad, fd, tol * (1.0 + std::fabs(fd))) << name << " d out " << j << " / d in " << i;
    }
  }
}

/// The Interval enclosure over `box` meets the MPFI enclosure at `samples` random points.
template <class F>
void expect_interval_encloses(const std::string& name, F f, const std::vector<Interval>& box,
                              int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::vector<Interval> enc = f(box);
  for (int k = 0; k < samples; ++k) {
    std::vector<MpfiInterval> p;
    for (const Interval& b : box) {
      const double v = std::uniform_real_distribution<>(b.lo(), b.hi())(rng);
      p.emplace_back(v, v, kReferenceBits);
    }
    const std::vector<MpfiInterval> ref = f(p);
    ASSERT_EQ(ref.size(), enc.size()) << name;
    for (std::size_t j = 0; j < enc.size(); ++j) {
      ASSERT_TRUE(enc[j].lo() <= ref[j].hi() && ref[j].lo() <= enc[j].hi())
          << name << " out " << j << ": [" << enc[j].lo() << ", " << enc[j].hi() << "] misses ["
          << ref[j].lo() << ", " << ref[j].hi() << "]";
    }
  }
}

/// Relative width below which an enclosure is rounding error, not dependence on the box.
inline constexpr double kRoundingWidth = 1e-12;

/// Boxes of radius r and r/16 about `center`: every output's width falls by at least 4×.
template <class F>
void expect_widths_shrink(const std::string& name, F f, const std::vector<double>& center,
                          double r) {
  auto box = [&](double rad) {
    std::vector<Interval> b;
    for (double c : center) b.emplace_back(c - rad, c + rad);
    return b;
  };
  const std::vector<Interval> big = f(box(r)), small = f(box(r / 16.0));
  for (std::size_t j = 0; j < big.size(); ++j) {
    // An output that does not depend on the box (its width is rounding only) cannot shrink.
    if (big[j].width() <= kRoundingWidth * (1.0 + big[j].mag())) continue;
    EXPECT_LE(small[j].width(), big[j].width() / 4.0) << name << " out " << j;
  }
}

}  // namespace qc::typed_equation
