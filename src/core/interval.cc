// SPDX-License-Identifier: MIT
#include "quadcert/core/interval.h"

#include <string>

namespace qc {

using interval_detail::down_ulps;
using interval_detail::kInf;
using interval_detail::kMax;
using interval_detail::next_up;
using interval_detail::up_ulps;

Interval::Interval(double lo, double hi) : lo_(lo), hi_(hi) {
  if (!(lo <= hi)) {
    throw InvalidInput("Interval [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "]: must have lo <= hi");
  }
}

double Interval::mid() const {
  if (lo_ == -kInf && hi_ == kInf) return 0.0;
  if (lo_ == -kInf) return -kMax;
  if (hi_ == kInf) return kMax;
  const double s = lo_ + hi_;
  const double m = std::isfinite(s) ? 0.5 * s : 0.5 * lo_ + 0.5 * hi_;
  return std::clamp(m, lo_, hi_);  // rounding of a subnormal half cannot leave the interval
}

double Interval::rad() const {
  const double m = mid();
  return std::max(interval_detail::add_up(m, -lo_), interval_detail::add_up(hi_, -m));
}

Interval operator*(const Interval& a, const Interval& b) {
  using interval_detail::mul_down;
  using interval_detail::mul_up;
  // Operands of one sign each (gains, widths, squares: the common case) have their bounds at
  // known corners; rounding is monotone, so this is the four-corner result below bit for bit.
  const bool a_pos = a.lo_ >= 0.0, a_neg = a.hi_ <= 0.0, b_pos = b.lo_ >= 0.0, b_neg = b.hi_ <= 0.0;
  if ((a_pos || a_neg) && (b_pos || b_neg)) {
    if (a_pos && b_pos) return Interval::unchecked(mul_down(a.lo_, b.lo_), mul_up(a.hi_, b.hi_));
    if (a_pos) return Interval::unchecked(mul_down(a.hi_, b.lo_), mul_up(a.lo_, b.hi_));
    if (b_pos) return Interval::unchecked(mul_down(a.lo_, b.hi_), mul_up(a.hi_, b.lo_));
    return Interval::unchecked(mul_down(a.hi_, b.hi_), mul_up(a.lo_, b.lo_));
  }
  const double lo = std::min(std::min(mul_down(a.lo_, b.lo_), mul_down(a.lo_, b.hi_)),
                             std::min(mul_down(a.hi_, b.lo_), mul_down(a.hi_, b.hi_)));
  const double hi = std::max(std::max(mul_up(a.lo_, b.lo_), mul_up(a.lo_, b.hi_)),
                             std::max(mul_up(a.hi_, b.lo_), mul_up(a.hi_, b.hi_)));
  return Interval::unchecked(lo, hi);
}

Interval operator/(const Interval& a, const Interval& b) {
  using interval_detail::div_down;
  using interval_detail::div_up;
  if (b.lo_ <= 0.0 && b.hi_ >= 0.0) {
    throw NumericalFailure("Interval division by an interval containing zero");
  }
  // b has one sign: the quotient is monotone in each operand, so its range is at the corners.
  const double lo = std::min(std::min(div_down(a.lo_, b.lo_), div_down(a.lo_, b.hi_)),
                             std::min(div_down(a.hi_, b.lo_), div_down(a.hi_, b.hi_)));
  const double hi = std::max(std::max(div_up(a.lo_, b.lo_), div_up(a.lo_, b.hi_)),
                             std::max(div_up(a.hi_, b.lo_), div_up(a.hi_, b.hi_)));
  return Interval::unchecked(lo, hi);
}

namespace {

/// x ∩ [lo, hi], throwing when they are disjoint (the natural domain of `what`).
Interval restrict_to(const Interval& x, double lo, double hi, const char* what) {
  const auto d = intersect(x, Interval::unchecked(lo, hi));
  if (!d) {
    throw NumericalFailure(std::string("Interval ") + what + " of [" + std::to_string(x.lo()) +
                           ", " + std::to_string(x.hi()) + "]: outside the domain [" +
                           std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return *d;
}

/// A libm value widened by kTranscendentalUlps (the file comment of interval.h says why).
double libm_down(double v) { return down_ulps(v, kTranscendentalUlps); }
double libm_up(double v) { return up_ulps(v, kTranscendentalUlps); }

/// Enclosure of a libm value f(x) at a point where the exact value is not known to be a double.
Interval libm_point(double v) { return Interval::unchecked(libm_down(v), libm_up(v)); }

/// An increasing function from libm on x, with f(exact_at) = exact_value known exactly.
template <class F>
Interval increasing(const Interval& x, F f, double exact_at, double exact_value) {
  const double lo = x.lo() == exact_at ? exact_value : libm_down(f(x.lo()));
  const double hi = x.hi() == exact_at ? exact_value : libm_up(f(x.hi()));
  return Interval::unchecked(lo, hi);
}

/// x^n for x >= 0 rounded down (`up` false) or up, by binary powering with directed
/// multiplication (sound: every factor is >= 0, so rounding a factor down/up lowers/raises the
/// product).
double pown_directed(double x, int n, bool up) {
  double result = 1.0, base = x;
  while (n > 0) {
    if (n & 1) {
      result = up ? interval_detail::mul_up(result, base) : interval_detail::mul_down(result, base);
    }
    n >>= 1;
    if (n > 0) {
      base = up ? interval_detail::mul_up(base, base) : interval_detail::mul_down(base, base);
    }
  }
  return result;
}

/// x^α for x >= 0, α ∉ {0, 1}, rounded outward; 0^α and 1^α are exact.
double powd_down(double x, double alpha) {
  if (x == 0.0 || x == 1.0) return alpha > 0.0 || x == 1.0 ? x : kInf;
  return std::max(0.0, libm_down(std::pow(x, alpha)));
}
double powd_up(double x, double alpha) {
  if (x == 0.0 || x == 1.0) return alpha > 0.0 || x == 1.0 ? x : kInf;
  return libm_up(std::pow(x, alpha));
}

/// π/2 enclosed by [double(π)/2, next]; halving is exact.
constexpr double kHalfPiLo = kPi / 2.0;
double half_pi_hi() { return next_up(kHalfPiLo); }
double clamp_half_pi(double v) { return std::clamp(v, -half_pi_hi(), half_pi_hi()); }
double clamp_pi(double v) { return std::clamp(v, -next_up(kPi), next_up(kPi)); }

/// Beyond |x|/(π/2) > 2^50 the quadrant of a bound is not resolved: sin and cos give [-1, 1].
constexpr double kQuadrantLimit = 0x1p50;

/// sin or cos on a non-degenerate x: the hull of the bounds' images, plus +1 / -1 where an
/// integer j ≡ j_max / j_min (mod 4) lies in an enclosure of x / (π/2) (the maxima and minima
/// are at x = j·π/2).
template <class F>
Interval sin_cos_range(const Interval& x, F f, int j_max, int j_min) {
  const Interval full = Interval::unchecked(-1.0, 1.0);
  if (!x.is_bounded()) return full;
  const double lo = x.lo(), hi = x.hi();
  // Lower bound of lo / (π/2) and upper bound of hi / (π/2), with the π/2 bound that makes
  // each quotient extreme.
  const double ta = interval_detail::div_down(lo, lo >= 0.0 ? half_pi_hi() : kHalfPiLo);
  const double tb = interval_detail::div_up(hi, hi >= 0.0 ? kHalfPiLo : half_pi_hi());
  if (!(tb - ta < 4.0) || std::fabs(ta) > kQuadrantLimit || std::fabs(tb) > kQuadrantLimit) {
    return full;
  }
  const double a = f(lo), b = f(hi);
  double rlo = std::max(-1.0, libm_down(std::min(a, b)));
  double rhi = std::min(1.0, libm_up(std::max(a, b)));
  for (double j = std::ceil(ta); j <= std::floor(tb); j += 1.0) {
    const int r = static_cast<int>(j - 4.0 * std::floor(j / 4.0));  // j mod 4 in [0, 4)
    if (r == j_max) rhi = 1.0;
    if (r == j_min) rlo = -1.0;
  }
  return Interval::unchecked(rlo, rhi);
}

}  // namespace

Interval sqrt(const Interval& x) {
  const Interval d = restrict_to(x, 0.0, kInf, "sqrt");
  return Interval::unchecked(interval_detail::sqrt_down(d.lo()), interval_detail::sqrt_up(d.hi()));
}

Interval pow(const Interval& x, int n) {
  if (n == 0) return Interval(1.0);
  if (n < 0) return Interval(1.0) / pow(x, -n);
  if (n % 2 == 0) {
    const Interval a = abs(x);
    return Interval::unchecked(pown_directed(a.lo(), n, false), pown_directed(a.hi(), n, true));
  }
  // Odd n: increasing; a negative bound is the negated power of its magnitude.
  const double lo =
      x.lo() >= 0.0 ? pown_directed(x.lo(), n, false) : -pown_directed(-x.lo(), n, true);
  const double hi =
      x.hi() >= 0.0 ? pown_directed(x.hi(), n, true) : -pown_directed(-x.hi(), n, false);
  return Interval::unchecked(lo, hi);
}

Interval pow(const Interval& x, double alpha) {
  const Interval d = restrict_to(x, 0.0, kInf, "pow");
  if (alpha == 0.0) return Interval(1.0);
  if (alpha == 1.0) return d;
  if (alpha == 0.5) return sqrt(d);
  if (alpha == 2.0) return square(d);
  if (alpha > 0.0) return Interval::unchecked(powd_down(d.lo(), alpha), powd_up(d.hi(), alpha));
  return Interval::unchecked(powd_down(d.hi(), alpha), powd_up(d.lo(), alpha));
}

Interval exp(const Interval& x) {
  const Interval r = increasing(
      x, [](double v) { return std::exp(v); }, 0.0, 1.0);
  return Interval::unchecked(std::max(0.0, r.lo()), r.hi());
}

Interval log(const Interval& x) {
  const Interval d = restrict_to(x, 0.0, kInf, "log");
  return increasing(
      d, [](double v) { return std::log(v); }, 1.0, 0.0);
}

Interval log1p(const Interval& x) {
  const Interval d = restrict_to(x, -1.0, kInf, "log1p");
  return increasing(
      d, [](double v) { return std::log1p(v); }, 0.0, 0.0);
}

Interval sin(const Interval& x) {
  if (x.degenerate()) {
    if (x.lo() == 0.0) return x;
    const Interval r = libm_point(std::sin(x.lo()));
    return Interval::unchecked(std::max(-1.0, r.lo()), std::min(1.0, r.hi()));
  }
  return sin_cos_range(
      x, [](double v) { return std::sin(v); }, 1, 3);
}

Interval cos(const Interval& x) {
  if (x.degenerate()) {
    if (x.lo() == 0.0) return Interval(1.0);
    const Interval r = libm_point(std::cos(x.lo()));
    return Interval::unchecked(std::max(-1.0, r.lo()), std::min(1.0, r.hi()));
  }
  return sin_cos_range(
      x, [](double v) { return std::cos(v); }, 0, 2);
}

Interval asin(const Interval& x) {
  const Interval d = restrict_to(x, -1.0, 1.0, "asin");
  const Interval r = increasing(
      d, [](double v) { return std::asin(v); }, 0.0, 0.0);
  return Interval::unchecked(clamp_half_pi(r.lo()), clamp_half_pi(r.hi()));
}

Interval atan(const Interval& x) {
  const Interval r = increasing(
      x, [](double v) { return std::atan(v); }, 0.0, 0.0);
  return Interval::unchecked(clamp_half_pi(r.lo()), clamp_half_pi(r.hi()));
}

Interval atan2(const Interval& y, const Interval& x) {
  const Interval whole_circle = Interval::unchecked(-next_up(kPi), next_up(kPi));
  const bool has_origin = x.contains(0.0) && y.contains(0.0);
  const bool meets_cut_from_below = x.lo() < 0.0 && y.lo() < 0.0 && y.hi() >= 0.0;
  if (has_origin || meets_cut_from_below || !x.is_bounded() || !y.is_bounded()) {
    return whole_circle;
  }
  // The directions from the origin to a convex box that avoids it form an arc whose ends are
  // at corners; away from the cut atan2 is continuous there, so the range is the corners' hull.
  // +0.0 turns a -0 bound into +0: y = 0 with x < 0 is the arc's end at +π.
  double lo = kInf, hi = -kInf;
  for (double yv : {y.lo() + 0.0, y.hi() + 0.0}) {
    for (double xv : {x.lo() + 0.0, x.hi() + 0.0}) {
      if (yv == 0.0 && xv > 0.0) {  // atan2(0, x > 0) = 0 exactly
        lo = std::min(lo, 0.0);
        hi = std::max(hi, 0.0);
        continue;
      }
      const double v = std::atan2(yv, xv);
      lo = std::min(lo, libm_down(v));
      hi = std::max(hi, libm_up(v));
    }
  }
  return Interval::unchecked(clamp_pi(lo), clamp_pi(hi));
}

}  // namespace qc
