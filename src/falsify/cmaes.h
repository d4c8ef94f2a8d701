// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// CMA-ES, the covariance matrix adaptation evolution strategy, as written in N. Hansen, "The
/// CMA Evolution Strategy: A Tutorial" (arXiv:1604.00772, 2016), Fig. 6 / Table 1 with its
/// default parameters: λ = 4 + ⌊3 ln n⌋, μ = ⌊λ/2⌋, w_i ∝ ln((λ+1)/2) - ln i for i <= μ
/// (positive weights only: the variant without the active, negative-weight update), c_m = 1,
/// c_σ, d_σ, c_c, c_1, c_μ of Table 1 (α_cov = 2), the h_σ stall of the evolution path and
/// E‖N(0,I)‖ ≈ √n (1 - 1/(4n) + 1/(21n²)).
///
/// Box handling (the tutorial leaves it open): the search runs in the box normalised to
/// [0, 1]^n; every sample is repaired by projection onto the box and the REPAIRED point is
/// both evaluated and used in the update ("Lamarckian" repair), its step y = (x_rep - m) / σ
/// shortened, where its Mahalanobis length ‖C^{-1/2} y‖ exceeds √n + 2n/(n+2), to that length
/// (N. Hansen, "Injecting external solutions into CMA-ES", 2011, eq. (3)). With positive
/// weights summing to 1 the mean stays in the box.
///
/// Restarts: when σ·√(largest eigenvalue of C) falls below restart_tolerance (the search has
/// converged in normalised units) or C becomes ill-conditioned, the strategy restarts from a
/// new uniform random mean with the initial σ and C = I (same λ), until the budget is spent.
/// The mean starts at a uniform random point of the box (or its centre): seeds matter.
/// Deterministic for a seed; generations are evaluated as batches, so the caller may
/// evaluate a batch in parallel without changing the result.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace qc {

struct CmaesOptions {
  long max_evaluations = 500;  ///< budget (> 0)
  std::uint64_t seed = 1;
  /// σ0 as a share of the box's width in every coordinate (the tutorial suggests a quarter to
  /// a third of the search interval).
  double initial_sigma = 0.3;
  int population = 0;  ///< λ; 0: the default 4 + ⌊3 ln n⌋
  /// Restart when σ·√λ_max(C) < this (normalised coordinates).
  double restart_tolerance = 1e-7;
  /// Restart when λ_max(C) / λ_min(C) exceeds this (the tutorial's conditioning limit).
  double max_condition = 1e14;
  bool random_start = true;  ///< the first mean uniform in the box (false: its centre)
  void validate() const;     ///< throws InvalidInput naming the key
};

/// Evaluates one generation (points in the original box), returning one value to MINIMISE per
/// point; returning fewer values than points stops the search after those (the caller's
/// budget or a target was reached). A NaN ranks last.
using CmaesBatchObjective =
    std::function<std::vector<double>(const std::vector<std::vector<double>>&)>;

struct CmaesResult {
  std::vector<double> best_x;
  double best_f = 0.0;
  long evaluations = 0;
  long generations = 0;
  int restarts = 0;
  std::string stop_reason;
};

/// Minimises over the box [lo, hi] (lo < hi in every coordinate). Throws InvalidInput for bad
/// options or a bad box.
CmaesResult cmaes_minimize(const CmaesBatchObjective& f, const std::vector<double>& lo,
                           const std::vector<double>& hi, const CmaesOptions& options);

}  // namespace qc
