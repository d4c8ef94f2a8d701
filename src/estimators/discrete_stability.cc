// SPDX-License-Identifier: MIT
#include "estimators/discrete_stability.h"

#include <cmath>

namespace qc {

namespace {

Matrix2d multiply(const Matrix2d& a, const Matrix2d& b) {
  Matrix2d c{};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
  }
  return c;
}

}  // namespace

std::array<std::complex<double>, 2> eigenvalues_2x2(const Matrix2d& m) {
  const double half_trace = 0.5 * (m[0][0] + m[1][1]);
  const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  const std::complex<double> root = std::sqrt(std::complex<double>(half_trace * half_trace - det));
  std::complex<double> l1 = half_trace + root;
  std::complex<double> l2 = half_trace - root;
  if (std::abs(l2) > std::abs(l1)) std::swap(l1, l2);
  return {l1, l2};
}

DiscreteStability linearised_error_map(const EstimatorOptions& o) {
  o.validate();
  DiscreteStability s;
  const double t = o.sample_period_s;
  double beta1 = 0.0;
  if (is_nonlinear(o.kind)) {
    if (o.nonlinear.delta1 == 0.0) return s;  // fal has no linear region: slope unbounded at 0
    beta1 = o.nonlinear.beta1;
    s.k2_effective = o.nonlinear.beta2 * std::pow(o.nonlinear.delta1, o.nonlinear.alpha - 1.0);
  } else {
    beta1 = o.linear.beta1();
    s.k2_effective = o.linear.beta2();
  }
  s.defined = true;
  s.continuous = {{{-beta1, 1.0}, {-s.k2_effective, 0.0}}};
  const Matrix2d ta = {{{t * s.continuous[0][0], t}, {t * s.continuous[1][0], 0.0}}};
  switch (o.kind) {
    case EstimatorKind::kNonlinearEuler:
    case EstimatorKind::kLinearEuler:
      s.map = {{{1.0 + ta[0][0], ta[0][1]}, {ta[1][0], 1.0 + ta[1][1]}}};
      break;
    case EstimatorKind::kNonlinearHeun: {
      const Matrix2d ta2 = multiply(ta, ta);
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) s.map[i][j] = (i == j ? 1.0 : 0.0) + ta[i][j] + 0.5 * ta2[i][j];
      }
      break;
    }
    case EstimatorKind::kLinearZoh:
      s.map = zoh_transition(o.linear, t);
      break;
  }
  s.continuous_eigenvalues = eigenvalues_2x2(s.continuous);
  s.eigenvalues = eigenvalues_2x2(s.map);
  s.spectral_radius = std::abs(s.eigenvalues[0]);
  s.stable = s.spectral_radius < 1.0;
  return s;
}

}  // namespace qc
