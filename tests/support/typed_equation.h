// SPDX-License-Identifier: MIT
#pragma once
// Reusable checks for an equation written once and templated on the scalar (issue 8 §1): an
// equation is given as a generic callable `f(const std::vector<S>& x) -> std::vector<S>` and is
// evaluated on double, qc::AutoDiff, qc::Interval and qc::MpfiInterval. Gains that are to vary
// over boxes are entries of x like the states (the gain structs are templates of the scalar).
// The checks:
//  - expect_ad_matches_fd: AD value equals the double value, AD derivatives match central
//    finite differences of the double evaluation;
//  - expect_interval_encloses: containment over a box B (see "What containment means" below);
//    expect_encloses_around runs it on boxes of three sizes about a double point x0, the
//    smallest the point box [x0, x0];
//  - expect_widths_shrink: the enclosure width falls as the box shrinks.
// tests/core/equations_typed_test.cc uses it, and shows there that the containment check
// reports a wrong enclosure (TypedEquationCheckerTest).
//
// What containment means. For the points p of B (the midpoint and `samples` seeded random
// points; the point itself for a point box), with f_I(B) the Interval enclosure and f_M(B) the
// MPFI enclosure at kReferenceBits over B, and f_M(p) the MPFI enclosure at p (it contains the
// exact f(p); the inputs are exact at kReferenceBits, an operation on two double constants of
// the equation runs at their 53 bits, still enclosing the exact value):
//  1. f_M(p) ⊆ f_I(B), decided exactly: f_M(p)'s bounds rounded outward to doubles compare with
//     the double bounds of f_I(B) as the exact bounds do (no double lies strictly between a
//     number and its outward rounding);
//  2. f_M(p) ⊆ f_M(B) (mpfi_is_inside, exact);
//  3. the double result f(p) ∈ f_I(B), with no allowance, and f(p) ∈ f_I([p, p]). Reason: the
//     double evaluation performs the Interval evaluation's operations rounding to nearest,
//     which is monotone, so a correctly rounded double operation (+, -, ×, ÷, sqrt) on operands
//     inside the operand intervals lies between the Interval's directed-rounded bounds, and a
//     glibc call on such an operand lies within the 4 ulp by which the Interval widens the
//     same glibc calls (glibc errs by 1-2 ulp). By induction over the expression f(p) lies in
//     f_I([p, p]) and in f_I(B) for every box B that contains p. The interval overloads that
//     take a range from the bounds (fal, Φ of V1) evaluate, on the point box, the double's own
//     formula at p (Φ at |p|: the same numbers, glibc's atan being odd); on a larger box they
//     bound f at points inside, where the check tests them rather than follows from the above;
//  4. f(p) ∈ f_M(B) widened outward by the rounding allowance w(p) = width(f_I([p, p])). The
//     128-bit enclosure can be narrower than the double's rounding error (at the point box it
//     is ~2^-128 relative), so the double needs an allowance, and this one is derived, not
//     chosen: by 3 and by soundness both f(p) in double and the exact f(p) lie in f_I([p, p]),
//     so they differ by at most its width, and the exact f(p) lies in f_M(B). w(p) is the
//     rounding error the outward-rounded evaluation accumulates over the operations of f at p:
//     a few ulps of the magnitudes of the intermediate terms (more under cancellation).
// A check call reports all its violations as ONE gtest failure (how many, and the first of each
// kind and output with the box, the point and the bounds), so gtest-spi's
// EXPECT_NONFATAL_FAILURE can assert that a wrong enclosure is caught.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iomanip>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "quadcert/core/autodiff.h"
#include "quadcert/core/interval.h"
#include "quadcert/core/mpfi_interval.h"

namespace qc::typed_equation {

/// Precision of the reference evaluations. [bits]
inline constexpr long kReferenceBits = 128;

/// AD value == double value (to rounding) and ∂f_j/∂x_i == central difference with step h[i].
template <class F>
void expect_ad_matches_fd(const std::string& name, F f, const std::vector<double>& x0,
                          const std::vector<double>& h, double tol) {
  const int n = static_cast<int>(x0.size());
  ASSERT_EQ(h.size(), x0.size()) << name << ": one finite-difference step per input";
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
    xp[i] += h[i];
    xm[i] -= h[i];
    const std::vector<double> yp = f(xp), ym = f(xm);
    for (std::size_t j = 0; j < y0.size(); ++j) {
      const double fd = (yp[j] - ym[j]) / (xp[i] - xm[i]);  // the step actually taken
      const auto& d = ya[j].derivatives();
      const double ad = d.size() > i ? d(i) : 0.0;  // a constant output has no derivatives
      EXPECT_NEAR(ad, fd, tol * (1.0 + std::fabs(fd))) << name << " d out " << j << " / d in " << i;
    }
  }
}

/// The same with one step h for every input.
template <class F>
void expect_ad_matches_fd(const std::string& name, F f, const std::vector<double>& x0, double h,
                          double tol) {
  expect_ad_matches_fd(name, f, x0, std::vector<double>(x0.size(), h), tol);
}

namespace detail {

/// A double in full (17 significant digits round-trip).
inline std::string full(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}
inline std::string bounds_text(double lo, double hi) {
  return "[" + full(lo) + ", " + full(hi) + "]";
}
inline std::string point_text(const std::vector<double>& p) {
  std::string s = "(";
  for (std::size_t i = 0; i < p.size(); ++i) s += (i ? ", " : "") + full(p[i]);
  return s + ")";
}
inline std::string box_text(const std::vector<Interval>& box) {
  std::string s = "(";
  for (std::size_t i = 0; i < box.size(); ++i) {
    s += (i ? ", " : "") + bounds_text(box[i].lo(), box[i].hi());
  }
  return s + ")";
}

/// The kinds of violation, numbered as in the file comment.
enum class Kind : int {
  kMpfiPointInInterval,  // 1
  kMpfiPointInMpfiBox,   // 2
  kDoubleInInterval,     // 3, f_I(B)
  kDoubleInPointBox,     // 3, f_I([p, p])
  kDoubleInMpfiBox,      // 4
};
inline const char* kind_text(Kind k) {
  switch (k) {
    case Kind::kMpfiPointInInterval:
      return "the 128-bit MPFI value f_M(p) is not inside the Interval enclosure f_I(B)";
    case Kind::kMpfiPointInMpfiBox:
      return "the 128-bit MPFI value f_M(p) is not inside the MPFI enclosure f_M(B)";
    case Kind::kDoubleInInterval:
      return "the double value f(p) is not inside the Interval enclosure f_I(B)";
    case Kind::kDoubleInPointBox:
      return "the double value f(p) is not inside the Interval enclosure f_I([p, p])";
    case Kind::kDoubleInMpfiBox:
      return "the double value f(p) is not inside the MPFI enclosure f_M(B) widened by "
             "w(p) = width(f_I([p, p]))";
  }
  return "";
}

/// The violations of one check call: counted, the first of each (kind, output) described.
class Violations {
 public:
  void add(Kind kind, std::size_t out, const std::string& detail) {
    ++count_;
    if (seen_.insert({static_cast<int>(kind), out}).second) {
      first_.push_back("out " + std::to_string(out) + ": " + kind_text(kind) + "; " + detail);
    }
  }
  /// Reports everything as one nonfatal gtest failure (none if there is nothing to report).
  void report(const std::string& name) const {
    if (count_ == 0) return;
    std::string text = name + ": " + std::to_string(count_) + " containment violation(s); first ";
    text += "of each kind and output:";
    for (const std::string& s : first_) text += "\n  " + s;
    ADD_FAILURE() << text;
  }

 private:
  int count_ = 0;
  std::set<std::pair<int, std::size_t>> seen_;
  std::vector<std::string> first_;
};

/// Checks 1-4 of the file comment on `box` at `points` (each a point of the box).
template <class F>
void check_box(const std::string& name, F f, const std::vector<Interval>& box,
               const std::vector<std::vector<double>>& points, Violations& violations) {
  const std::vector<Interval> enc = f(box);
  std::vector<MpfiInterval> mbox;
  for (const Interval& b : box) mbox.emplace_back(b, kReferenceBits);
  const std::vector<MpfiInterval> menc = f(mbox);
  ASSERT_EQ(menc.size(), enc.size()) << name;
  for (const std::vector<double>& p : points) {
    std::vector<MpfiInterval> mp;
    std::vector<Interval> ip;
    for (double v : p) {
      mp.emplace_back(v, v, kReferenceBits);
      ip.emplace_back(v);
    }
    const std::vector<MpfiInterval> ref = f(mp);
    const std::vector<Interval> at_p = f(ip);
    const std::vector<double> d = f(p);
    ASSERT_EQ(ref.size(), enc.size()) << name;
    ASSERT_EQ(at_p.size(), enc.size()) << name;
    ASSERT_EQ(d.size(), enc.size()) << name;
    const std::string where = "B = " + box_text(box) + ", p = " + point_text(p) + ": ";
    for (std::size_t j = 0; j < enc.size(); ++j) {
      const std::string ref_text = "f_M(p) = " + bounds_text(ref[j].lo(), ref[j].hi());
      const std::string enc_text = "f_I(B) = " + bounds_text(enc[j].lo(), enc[j].hi());
      const std::string menc_text = "f_M(B) = " + bounds_text(menc[j].lo(), menc[j].hi());
      const std::string d_text = "f(p) = " + full(d[j]);
      // 1: exact on the outward-rounded bounds (see the file comment). `!(a <= b)` also
      // counts a NaN bound as a violation.
      if (!(enc[j].lo() <= ref[j].lo() && ref[j].hi() <= enc[j].hi())) {
        violations.add(Kind::kMpfiPointInInterval, j, where + ref_text + ", " + enc_text);
      }
      if (!menc[j].contains(ref[j])) {  // 2
        violations.add(Kind::kMpfiPointInMpfiBox, j, where + ref_text + ", " + menc_text);
      }
      if (!enc[j].contains(d[j])) {  // 3
        violations.add(Kind::kDoubleInInterval, j, where + d_text + ", " + enc_text);
      }
      if (!at_p[j].contains(d[j])) {  // 3 at the point box
        violations.add(
            Kind::kDoubleInPointBox, j,
            where + d_text + ", f_I([p, p]) = " + bounds_text(at_p[j].lo(), at_p[j].hi()));
      }
      // 4: f_M(B)'s bounds rounded outward to doubles, then widened by w(p) rounding outward.
      const double w = at_p[j].width();
      const double lo = interval_detail::add_down(menc[j].lo(), -w);
      const double hi = interval_detail::add_up(menc[j].hi(), w);
      if (!(lo <= d[j] && d[j] <= hi)) {
        violations.add(Kind::kDoubleInMpfiBox, j,
                       where + d_text + ", " + menc_text + ", w(p) = " + full(w));
      }
    }
  }
}

/// The box's midpoint and `samples` uniform random points of it; the point alone for a point
/// box.
inline std::vector<std::vector<double>> points_of(const std::vector<Interval>& box, int samples,
                                                  std::mt19937_64& rng) {
  bool point_box = true;
  std::vector<double> mid;
  for (const Interval& b : box) {
    point_box = point_box && b.degenerate();
    mid.push_back(b.mid());
  }
  std::vector<std::vector<double>> points{mid};
  if (point_box) return points;
  for (int k = 0; k < samples; ++k) {
    std::vector<double> p;
    for (const Interval& b : box) {
      p.push_back(b.degenerate() ? b.lo() : std::uniform_real_distribution<>(b.lo(), b.hi())(rng));
    }
    points.push_back(std::move(p));
  }
  return points;
}

}  // namespace detail

/// Containment over `box` (checks 1-4 of the file comment) at its midpoint and `samples`
/// seeded random points; one gtest failure listing the violations if there are any.
template <class F>
void expect_interval_encloses(const std::string& name, F f, const std::vector<Interval>& box,
                              int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  detail::Violations violations;
  detail::check_box(name, f, box, detail::points_of(box, samples, rng), violations);
  violations.report(name);
}

/// Containment (checks 1-4) on the boxes x0 ± s·radii for s = 1, 1/16 and 0 (the point box
/// [x0, x0], whose enclosures are as narrow as the rounding): at x0 and at `samples` seeded
/// random points of each box. One gtest failure for all boxes together.
template <class F>
void expect_encloses_around(const std::string& name, F f, const std::vector<double>& x0,
                            const std::vector<double>& radii, int samples, std::uint64_t seed) {
  ASSERT_EQ(radii.size(), x0.size()) << name << ": one radius per input";
  std::mt19937_64 rng(seed);
  detail::Violations violations;
  for (double s : {1.0, 1.0 / 16.0, 0.0}) {
    std::vector<Interval> box;
    for (std::size_t i = 0; i < x0.size(); ++i) {
      box.emplace_back(x0[i] - s * radii[i], x0[i] + s * radii[i]);
    }
    std::vector<std::vector<double>> points = detail::points_of(box, samples, rng);
    points.front() = x0;  // x0 itself rather than the (rounded) midpoint
    detail::check_box(name, f, box, points, violations);
  }
  violations.report(name);
}

/// Relative width below which an enclosure is rounding error, not dependence on the box.
inline constexpr double kRoundingWidth = 1e-12;

/// Boxes of radius radii and radii/16 about `center`: every output's width falls by at least 4×.
template <class F>
void expect_widths_shrink(const std::string& name, F f, const std::vector<double>& center,
                          const std::vector<double>& radii) {
  ASSERT_EQ(radii.size(), center.size()) << name << ": one radius per input";
  auto box = [&](double scale) {
    std::vector<Interval> b;
    for (std::size_t i = 0; i < center.size(); ++i) {
      b.emplace_back(center[i] - scale * radii[i], center[i] + scale * radii[i]);
    }
    return b;
  };
  const std::vector<Interval> big = f(box(1.0)), small = f(box(1.0 / 16.0));
  for (std::size_t j = 0; j < big.size(); ++j) {
    // An output that does not depend on the box (its width is rounding only) cannot shrink.
    if (big[j].width() <= kRoundingWidth * (1.0 + big[j].mag())) continue;
    EXPECT_LE(small[j].width(), big[j].width() / 4.0) << name << " out " << j;
  }
}

/// The same with radius r on every input.
template <class F>
void expect_widths_shrink(const std::string& name, F f, const std::vector<double>& center,
                          double r) {
  expect_widths_shrink(name, f, center, std::vector<double>(center.size(), r));
}

}  // namespace qc::typed_equation
