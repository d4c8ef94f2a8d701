// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Forward-mode automatic differentiation scalar for the templated equations: Eigen's
/// AutoDiffScalar with a dynamic derivative vector. Include this header where gradients are
/// needed (falsification with Ipopt, tests); the rest of the library does not see it.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "core/scalar.h"

namespace qc {

using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

inline double value_of(const AutoDiff& x) { return x.value(); }

/// An AD variable with value `v`, seeded as the `index`-th of `count` independent variables.
inline AutoDiff make_variable(double v, int count, int index) {
  return AutoDiff(v, count, index);
}

}  // namespace qc
