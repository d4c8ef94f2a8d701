// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Forward-mode automatic differentiation scalars for the templated equations: Eigen's
/// AutoDiffScalar with a dynamic derivative vector (qc::AutoDiff) or a fixed-size one
/// (qc::AutoDiffN<N>, no heap allocation per operation: for long horizons). Include this header
/// where gradients are needed (falsification with Ipopt, tests); the rest of the library does
/// not see it.
///
/// Eigen 3.4 provides abs, sqrt, sin, cos, tan, asin, acos, exp, log, pow(x, double), atan2;
/// this header adds atan and log1p (the position law (9) and V1 need them). square() is
/// qc::square of core/scalar.h (x·x); pow(x, int) converts the exponent to double.

#include <Eigen/Core>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "core/scalar.h"

// atan and log1p are added in Eigen's namespace so that argument-dependent lookup finds them
// from the templated equations; only code that includes this header sees them.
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

/// AD scalar with a derivative vector sized at run time (heap-allocated).
using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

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
