// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// qc::TaylorSeries<S, P>: a truncated power series Σ_{k<n} c_k t^k in time, n <= P + 1, with
/// coefficients of scalar type S (qc::Interval, qc::IntervalJet<N>, double). The operations
/// are the recurrences of automatic Taylor differentiation (Moore 1966; Griewank and Walther,
/// "Evaluating Derivatives", ch. 13): evaluated on a series, a templated vector field f gives
/// the Taylor coefficients of f(x(t)), from which the flow's coefficients follow by
/// x_{k+1} = (f(x))_k / (k + 1) (reach/flowpipe.h).
///
/// Each result has as many coefficients as its longest operand (a constant has one): the
/// coefficients below that order are exact for the truncated operands. On interval S every
/// coefficient is an enclosure (the recurrences are identities of real numbers).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

namespace qc {

template <class S, std::size_t P>
class TaylorSeries {
 public:
  static constexpr std::size_t kMaxCoefficients = P + 1;

  TaylorSeries() : n_(1) { c_[0] = S(0.0); }
  /// A constant from a double (for S other than double, whose own constructor serves).
  template <class D>
  requires(std::is_same_v<D, double> && !std::is_same_v<S, double>) TaylorSeries(D v)
      : n_(1) {  // NOLINT: constants convert implicitly
    c_[0] = S(v);
  }
  TaylorSeries(const S& v) : n_(1) { c_[0] = v; }  // NOLINT: a constant series

  /// The series with coefficients c_0..c_{n-1}, n <= P + 1.
  static TaylorSeries with_coefficients(const std::array<S, P + 1>& c, std::size_t n) {
    TaylorSeries s;
    s.n_ = std::min(n, kMaxCoefficients);
    for (std::size_t k = 0; k < s.n_; ++k) s.c_[k] = c[k];
    return s;
  }

  std::size_t size() const { return n_; }
  /// Coefficient k (0 beyond size()).
  S operator[](std::size_t k) const { return k < n_ ? c_[k] : S(0.0); }

  friend TaylorSeries operator+(const TaylorSeries& a, const TaylorSeries& b) {
    TaylorSeries r;
    r.n_ = std::max(a.n_, b.n_);
    for (std::size_t k = 0; k < r.n_; ++k) r.c_[k] = a.coeff(k) + b.coeff(k);
    return r;
  }
  friend TaylorSeries operator-(const TaylorSeries& a, const TaylorSeries& b) {
    TaylorSeries r;
    r.n_ = std::max(a.n_, b.n_);
    for (std::size_t k = 0; k < r.n_; ++k) r.c_[k] = a.coeff(k) - b.coeff(k);
    return r;
  }
  friend TaylorSeries operator-(const TaylorSeries& a) {
    TaylorSeries r;
    r.n_ = a.n_;
    for (std::size_t k = 0; k < r.n_; ++k) r.c_[k] = -a.c_[k];
    return r;
  }
  friend TaylorSeries operator+(const TaylorSeries& a) { return a; }
  /// Cauchy product: (ab)_k = Σ_{j<=k} a_j b_{k-j}.
  friend TaylorSeries operator*(const TaylorSeries& a, const TaylorSeries& b) {
    TaylorSeries r;
    r.n_ = std::max(a.n_, b.n_);
    for (std::size_t k = 0; k < r.n_; ++k) {
      const std::size_t lo = k + 1 > b.n_ ? k + 1 - b.n_ : 0;
      const std::size_t hi = std::min(k, a.n_ - 1);
      S s(0.0);
      for (std::size_t j = lo; j <= hi; ++j) s += a.c_[j] * b.c_[k - j];
      r.c_[k] = s;
    }
    return r;
  }
  /// q = a/b: q_k = (a_k - Σ_{j<k} q_j b_{k-j}) / b_0.
  friend TaylorSeries operator/(const TaylorSeries& a, const TaylorSeries& b) {
    TaylorSeries r;
    r.n_ = std::max(a.n_, b.n_);
    for (std::size_t k = 0; k < r.n_; ++k) {
      S s = a.coeff(k);
      for (std::size_t j = (k + 1 > b.n_ ? k + 1 - b.n_ : 0); j < k; ++j)
        s -= r.c_[j] * b.c_[k - j];
      r.c_[k] = s / b.c_[0];
    }
    return r;
  }
  TaylorSeries& operator+=(const TaylorSeries& b) { return *this = *this + b; }
  TaylorSeries& operator-=(const TaylorSeries& b) { return *this = *this - b; }
  TaylorSeries& operator*=(const TaylorSeries& b) { return *this = *this * b; }
  TaylorSeries& operator/=(const TaylorSeries& b) { return *this = *this / b; }

  /// sin and cos together: s' = c·u', c' = -s·u', i.e. for k >= 1
  /// s_k = (1/k) Σ_{j=1..k} j u_j c_{k-j},  c_k = -(1/k) Σ_{j=1..k} j u_j s_{k-j}.
  friend void sin_cos(const TaylorSeries& u, TaylorSeries& s, TaylorSeries& c) {
    using std::cos;
    using std::sin;
    s.n_ = c.n_ = u.n_;
    s.c_[0] = sin(u.c_[0]);
    c.c_[0] = cos(u.c_[0]);
    for (std::size_t k = 1; k < u.n_; ++k) {
      S ss(0.0), cc(0.0);
      for (std::size_t j = 1; j <= k; ++j) {
        const S ju = S{static_cast<double>(j)} * u.c_[j];
        ss += ju * c.c_[k - j];
        cc += ju * s.c_[k - j];
      }
      const S kk{static_cast<double>(k)};
      s.c_[k] = ss / kk;
      c.c_[k] = -(cc / kk);
    }
  }
  friend TaylorSeries sin(const TaylorSeries& u) {
    TaylorSeries s, c;
    sin_cos(u, s, c);
    return s;
  }
  friend TaylorSeries cos(const TaylorSeries& u) {
    TaylorSeries s, c;
    sin_cos(u, s, c);
    return c;
  }
  friend TaylorSeries tan(const TaylorSeries& u) {
    TaylorSeries s, c;
    sin_cos(u, s, c);
    return s / c;
  }

 private:
  S coeff(std::size_t k) const { return k < n_ ? c_[k] : S(0.0); }
  std::array<S, P + 1> c_{};
  std::size_t n_;
};

}  // namespace qc
