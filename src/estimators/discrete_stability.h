// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Small-signal stability of the discrete ESOs of estimators/estimator.h.
///
/// With the plant at rest (x1 constant, f constant, u held) the estimation error
/// e = (z1 - x1, z2 - f) of every estimator obeys, for |e1| <= δ1 (the linear region of fal,
/// where fal(e1, α, δ1) = e1·δ1^(α-1)), the linear map e[k+1] = M·e[k] with
///
///   A = [[-β1, 1], [-k2, 0]],   k2 = β2·δ1^(α-1) (nonlinear ESO) or ω0² (linear ESO),
///   M = I + T·A                    forward Euler,
///   M = I + T·A + (T·A)²/2         Heun (RK2),
///   M = exp(T·A)                   exact zero-order hold (linear ESO only).
///
/// The continuous observer is stable for all β1, k2 > 0 (A is Hurwitz), but the discrete one
/// is stable only if the spectral radius ρ(M) < 1. For forward Euler the Jury conditions on
/// λ² - (2 - a)·λ + (1 - a + b), a = T·β1, b = T²·k2, are b > 0, b < a and 2a - b < 4.
/// Outside the linear region fal's slope is smaller than δ1^(α-1), so b only shrinks: for
/// forward Euler the condition 2a - b < 4 gets harder, not easier.

#include <array>
#include <complex>

#include "quadcert/estimators/estimator.h"

namespace qc {

struct DiscreteStability {
  bool defined = false;       ///< false for a nonlinear ESO with δ1 = 0 (no linear region)
  double k2_effective = 0.0;  ///< k2 of the linearised error system [1/s²]
  Matrix2d continuous{};      ///< A
  Matrix2d map{};             ///< M
  std::array<std::complex<double>, 2> continuous_eigenvalues{};  ///< of A [1/s]
  std::array<std::complex<double>, 2> eigenvalues{};             ///< of M
  double spectral_radius = 0.0;                                  ///< ρ(M) = max |λ|
  bool stable = false;                                           ///< ρ(M) < 1
};

/// Eigenvalues of a real 2x2 matrix: tr/2 ± sqrt(tr²/4 - det), larger modulus first.
std::array<std::complex<double>, 2> eigenvalues_2x2(const Matrix2d& m);

/// The linearised error map of `options` (see the file comment). Throws InvalidInput on bad
/// options.
DiscreteStability linearised_error_map(const EstimatorOptions& options);

}  // namespace qc
