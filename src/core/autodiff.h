// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Forward-mode automatic differentiation scalar for the templated equations: Eigen's
/// AutoDiffScalar with a dynamic derivative vector. Include this header where gradients are
/// needed (falsification with Ipopt, tests); the rest of the library does not see it.

#include <Eigen/Core>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "core/scalar.h"

// Eigen 3.4's AutoDiffScalar provides sin, cos, asin, atan2, log, sqrt, ... but no atan, which
// the position law (9) and V1 need. It is added here, in Eigen's namespace so that argument-
// dependent lookup finds it from the templated equations; only code that includes this header
// sees it.
namespace Eigen {
template <typename DerType>
AutoDiffScalar<typename internal::remove_all<DerType>::type::PlainObject> atan(
    const AutoDiffScalar<DerType>& x) {
  using Plain = typename internal::remove_all<DerType>::type::PlainObject;
  const double v = x.value();
  return AutoDiffScalar<Plain>(std::atan(v), x.derivatives() * (1.0 / (1.0 + v * v)));
}
}  // namespace Eigen

namespace qc {

using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

template <class DerType>
struct ScalarTraits<Eigen::AutoDiffScalar<DerType>> {
  static double value(const Eigen::AutoDiffScalar<DerType>& x) { return x.value(); }
};

/// An AD variable with value `v`, seeded as the `index`-th of `count` independent variables.
inline AutoDiff make_variable(double v, int count, int index) { return AutoDiff(v, count, index); }

}  // namespace qc
