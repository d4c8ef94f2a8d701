// SPDX-License-Identifier: MIT
#include "quadcert/estimators/discrete_stability.h"

#include <cmath>

#include "quadcert/core/autodiff.h"

namespace qc {

std::array<std::complex<double>, 2> eigenvalues_2x2(const Matrix2d& m) {
  const double half_trace = 0.5 * (m[0][0] + m[1][1]);
  const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  const std::complex<double> root = std::sqrt(std::complex<double>(half_trace * half_trace - det));
  std::complex<double> l1 = half_trace + root;
  std::complex<double> l2 = half_trace - root;
  if (std::abs(l2) > std::abs(l1)) std::swap(l1, l2);
  return {l1, l2};
}

namespace {

/// Jacobian of a 2-vector of AD scalars with respect to its 2 seeded variables.
Matrix2d jacobian(const std::array<AutoDiff, 2>& r) {
  Matrix2d j{};
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 2; ++k) {
      j[i][k] = r[i].derivatives().size() > k ? r[i].derivatives()[k] : 0.0;
    }
  }
  return j;
}

}  // namespace

DiscreteStability linearised_error_map(const EstimatorOptions& o) {
  o.validate();
  DiscreteStability s;
  const double t = o.sample_period_s;
  // fal has no linear region for δ1 = 0: its slope is unbounded at e1 = 0.
  if (is_nonlinear(o.kind) && o.nonlinear.delta1 == 0.0) return s;
  // The linearisation is the AD Jacobian of the observer's own right side (and of its own
  // step) at the rest point y = u = 0, z = 0, where e1 = 0 lies in fal's linear region: the
  // equations are written once (control/eso.h, estimators/estimator.h), not differentiated by
  // hand. The error e = z - (x1, f) has the same Jacobian as z.
  const AutoDiff zero(0.0);
  const auto rhs = [&o, &zero](const AutoDiff& z1, const AutoDiff& z2) {
    return is_nonlinear(o.kind) ? eso_rhs(o.nonlinear, z1, z2, zero, zero)
                                : linear_eso_rhs(o.linear, z1, z2, zero, zero);
  };
  const std::array<AutoDiff, 2> z{make_variable(0.0, 2, 0), make_variable(0.0, 2, 1)};
  s.defined = true;
  s.continuous = jacobian(rhs(z[0], z[1]));
  s.k2_effective = -s.continuous[1][0];
  switch (o.kind) {
    case EstimatorKind::kNonlinearEuler:
    case EstimatorKind::kLinearEuler:
      s.map = jacobian(observer_euler_step(rhs, z, t));
      break;
    case EstimatorKind::kNonlinearHeun:
      s.map = jacobian(observer_heun_step(rhs, z, t));
      break;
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
