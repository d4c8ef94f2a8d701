// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Forward-mode automatic differentiation scalars for the templated equations: qc::AutoDiff,
/// with a derivative vector sized at run time (empty = a constant, see the class), and
/// qc::AutoDiffN<N>, Eigen's AutoDiffScalar with a fixed-size one (no heap allocation per
/// operation: for long horizons). Include this header where gradients are needed
/// (falsification with Ipopt, the ESO's linearisation, tests); the rest of the library does
/// not see it.
///
/// Both provide +, -, *, / (with each other and with double), comparisons of values, abs,
/// sqrt, sin, cos, tan, asin, acos, atan, atan2, exp, log, log1p and pow(x, double) (an int
/// exponent converts to double); for AutoDiffN Eigen 3.4 provides all but atan and log1p,
/// which this header adds. square() is qc::square of core/scalar.h (x·x).

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <utility>

#include "quadcert/core/error.h"
#include "quadcert/core/scalar.h"

// For AutoDiffN: atan and log1p are added in Eigen's namespace so that argument-dependent lookup
// finds them from the templated equations; only code that includes this header sees them.
namespace Eigen {
template <typename DerType>
AutoDiffScalar<typename internal::remove_all<DerType>::type::PlainObject> atan(
    const AutoDiffScalar<DerType>& x) {
  using Plain = typename internal::remove_all<DerType>::type::PlainObject;
  const double v = x.value();
  return AutoDiffScalar<Plain>(std::atan(v), x.derivatives() * (1.0 / (1.0 + v * v)));
}
/// log1p(x), derivative 1/(1 + x).
template <typename DerType>
AutoDiffScalar<typename internal::remove_all<DerType>::type::PlainObject> log1p(
    const AutoDiffScalar<DerType>& x) {
  using Plain = typename internal::remove_all<DerType>::type::PlainObject;
  const double v = x.value();
  return AutoDiffScalar<Plain>(std::log1p(v), x.derivatives() * (1.0 / (1.0 + v)));
}
}  // namespace Eigen

namespace qc {

/// AD scalar with a derivative vector sized at run time (heap-allocated). An EMPTY derivative
/// vector means "all derivatives zero": a constant (`AutoDiff(2.0)`, a gain, a held input)
/// mixes with seeded variables in every operation and function below, whatever their size.
/// (Eigen's AutoDiffScalar<VectorXd> asserts, or reads out of bounds in Release, when an empty
/// vector meets a sized one inside an expression.) Two non-empty vectors of different sizes in
/// one operation are a programming error: qc::InvalidInput. The formulas are Eigen's, operation
/// for operation, so a value or derivative computed before this type existed is bit-identical.
class AutoDiff {
 public:
  using Vector = Eigen::VectorXd;
  AutoDiff() = default;
  /// A constant (implicit: constants mix with variables in the templated equations).
  AutoDiff(double v) : v_(v) {}  // NOLINT(google-explicit-constructor)
  /// Value `v` with derivatives `d` (empty: a constant).
  AutoDiff(double v, Vector d) : v_(v), d_(std::move(d)) {}
  /// The `index`-th of `count` independent variables, with value `v`.
  AutoDiff(double v, int count, int index) : v_(v), d_(Vector::Unit(count, index)) {}

  double value() const { return v_; }
  double& value() { return v_; }
  /// The derivative vector: empty for a constant.
  const Vector& derivatives() const { return d_; }
  Vector& derivatives() { return d_; }
  bool is_constant() const { return d_.size() == 0; }
  /// ∂/∂x_i (0 for a constant).
  double derivative(int i) const { return is_constant() ? 0.0 : d_(i); }

  AutoDiff& operator+=(const AutoDiff& o) { return *this = *this + o; }
  AutoDiff& operator-=(const AutoDiff& o) { return *this = *this - o; }
  AutoDiff& operator*=(const AutoDiff& o) { return *this = *this * o; }
  AutoDiff& operator/=(const AutoDiff& o) { return *this = *this / o; }

  /// d·s (empty stays empty).
  static Vector scaled(const Vector& d, double s) {
    return d.size() == 0 ? Vector() : Vector(d * s);
  }
  /// a + b with an empty vector as zero. Throws InvalidInput for two sizes.
  static Vector sum(const Vector& a, const Vector& b) {
    if (a.size() == 0) return b;
    if (b.size() == 0) return a;
    check_sizes(a, b);
    return a + b;
  }
  /// a - b with an empty vector as zero.
  static Vector difference(const Vector& a, const Vector& b) {
    if (b.size() == 0) return a;
    if (a.size() == 0) return -b;
    check_sizes(a, b);
    return a - b;
  }
  /// a·sa + b·sb with an empty vector as zero.
  static Vector combination(const Vector& a, double sa, const Vector& b, double sb) {
    if (a.size() == 0) return scaled(b, sb);
    if (b.size() == 0) return scaled(a, sa);
    check_sizes(a, b);
    return a * sa + b * sb;
  }

  friend AutoDiff operator+(const AutoDiff& a) { return a; }
  friend AutoDiff operator-(const AutoDiff& a) { return {-a.v_, scaled(a.d_, -1.0)}; }
  friend AutoDiff operator+(const AutoDiff& a, const AutoDiff& b) {
    return {a.v_ + b.v_, sum(a.d_, b.d_)};
  }
  friend AutoDiff operator+(const AutoDiff& a, double b) { return {a.v_ + b, a.d_}; }
  friend AutoDiff operator+(double a, const AutoDiff& b) { return {a + b.v_, b.d_}; }
  friend AutoDiff operator-(const AutoDiff& a, const AutoDiff& b) {
    return {a.v_ - b.v_, difference(a.d_, b.d_)};
  }
  friend AutoDiff operator-(const AutoDiff& a, double b) { return {a.v_ - b, a.d_}; }
  friend AutoDiff operator-(double a, const AutoDiff& b) { return {a - b.v_, scaled(b.d_, -1.0)}; }
  friend AutoDiff operator*(const AutoDiff& a, const AutoDiff& b) {
    return {a.v_ * b.v_, combination(a.d_, b.v_, b.d_, a.v_)};
  }
  friend AutoDiff operator*(const AutoDiff& a, double b) { return {a.v_ * b, scaled(a.d_, b)}; }
  friend AutoDiff operator*(double a, const AutoDiff& b) { return {a * b.v_, scaled(b.d_, a)}; }
  /// (a'·b - b'·a)·(1/b²), as Eigen.
  friend AutoDiff operator/(const AutoDiff& a, const AutoDiff& b) {
    const double inv_b2 = 1.0 / (b.v_ * b.v_);
    Vector d;
    if (a.d_.size() == 0 && b.d_.size() != 0) {
      d = (b.d_ * a.v_) * -inv_b2;
    } else if (b.d_.size() == 0) {
      d = scaled(scaled(a.d_, b.v_), inv_b2);
    } else {
      check_sizes(a.d_, b.d_);
      d = (a.d_ * b.v_ - b.d_ * a.v_) * inv_b2;
    }
    return {a.v_ / b.v_, std::move(d)};
  }
  friend AutoDiff operator/(const AutoDiff& a, double b) {
    return {a.v_ / b, scaled(a.d_, 1.0 / b)};
  }
  friend AutoDiff operator/(double a, const AutoDiff& b) {
    return {a / b.v_, scaled(b.d_, -a / (b.v_ * b.v_))};
  }

  // Comparisons compare values (as Eigen's AutoDiffScalar does).
  friend bool operator==(const AutoDiff& a, const AutoDiff& b) { return a.v_ == b.v_; }
  friend bool operator<(const AutoDiff& a, const AutoDiff& b) { return a.v_ < b.v_; }
  friend bool operator>(const AutoDiff& a, const AutoDiff& b) { return a.v_ > b.v_; }
  friend bool operator<=(const AutoDiff& a, const AutoDiff& b) { return a.v_ <= b.v_; }
  friend bool operator>=(const AutoDiff& a, const AutoDiff& b) { return a.v_ >= b.v_; }

  // The functions the equations use, f(x) with derivative x'·f'(x) (Eigen's formulas).
  friend AutoDiff abs(const AutoDiff& x) {
    return {std::abs(x.v_), scaled(x.d_, x.v_ < 0.0 ? -1.0 : 1.0)};
  }
  friend AutoDiff sqrt(const AutoDiff& x) {
    const double r = std::sqrt(x.v_);
    return {r, scaled(x.d_, 0.5 / r)};
  }
  friend AutoDiff sin(const AutoDiff& x) { return {std::sin(x.v_), scaled(x.d_, std::cos(x.v_))}; }
  friend AutoDiff cos(const AutoDiff& x) { return {std::cos(x.v_), scaled(x.d_, -std::sin(x.v_))}; }
  friend AutoDiff tan(const AutoDiff& x) {
    const double c = std::cos(x.v_);
    return {std::tan(x.v_), scaled(x.d_, 1.0 / (c * c))};
  }
  friend AutoDiff asin(const AutoDiff& x) {
    return {std::asin(x.v_), scaled(x.d_, 1.0 / std::sqrt(1.0 - x.v_ * x.v_))};
  }
  friend AutoDiff acos(const AutoDiff& x) {
    return {std::acos(x.v_), scaled(x.d_, -1.0 / std::sqrt(1.0 - x.v_ * x.v_))};
  }
  friend AutoDiff atan(const AutoDiff& x) {
    return {std::atan(x.v_), scaled(x.d_, 1.0 / (1.0 + x.v_ * x.v_))};
  }
  friend AutoDiff exp(const AutoDiff& x) {
    const double e = std::exp(x.v_);
    return {e, scaled(x.d_, e)};
  }
  friend AutoDiff log(const AutoDiff& x) { return {std::log(x.v_), scaled(x.d_, 1.0 / x.v_)}; }
  /// log1p(x), derivative 1/(1 + x).
  friend AutoDiff log1p(const AutoDiff& x) {
    return {std::log1p(x.v_), scaled(x.d_, 1.0 / (1.0 + x.v_))};
  }
  /// x^y for a constant exponent y (an int converts to double).
  friend AutoDiff pow(const AutoDiff& x, double y) {
    return {std::pow(x.v_, y), scaled(x.d_, y * std::pow(x.v_, y - 1.0))};
  }
  /// atan2(y, x): derivative (y'·x - y·x')/(x² + y²).
  friend AutoDiff atan2(const AutoDiff& y, const AutoDiff& x) {
    const double r2 = y.v_ * y.v_ + x.v_ * x.v_;
    Vector d;
    if (y.d_.size() == 0 && x.d_.size() == 0) {
    } else if (x.d_.size() == 0) {
      d = (y.d_ * x.v_) / r2;
    } else if (y.d_.size() == 0) {
      d = (-y.v_ * x.d_) / r2;
    } else {
      check_sizes(y.d_, x.d_);
      d = (y.d_ * x.v_ - y.v_ * x.d_) / r2;
    }
    return {std::atan2(y.v_, x.v_), std::move(d)};
  }

 private:
  static void check_sizes(const Vector& a, const Vector& b) {
    if (a.size() != b.size())
      throw InvalidInput("qc::AutoDiff: derivative vectors of sizes " + std::to_string(a.size()) +
                         " and " + std::to_string(b.size()) + " in one operation");
  }
  double v_ = 0.0;
  Vector d_;
};

template <>
struct ScalarTraits<AutoDiff> {
  static double value(const AutoDiff& x) { return x.value(); }
};

/// AD scalar with `N` derivatives in a fixed-size vector (on the stack: no allocation per
/// operation).
template <int N>
using AutoDiffN = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

template <class DerType>
struct ScalarTraits<Eigen::AutoDiffScalar<DerType>> {
  static double value(const Eigen::AutoDiffScalar<DerType>& x) { return x.value(); }
};

/// An AD variable with value `v`, seeded as the `index`-th of `count` independent variables.
inline AutoDiff make_variable(double v, int count, int index) { return AutoDiff(v, count, index); }

/// An AD variable with value `v`, seeded as the `index`-th of `N` independent variables.
template <int N>
AutoDiffN<N> make_variable_n(double v, int index) {
  return AutoDiffN<N>(v, N, index);
}

}  // namespace qc
