// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Metrics of an estimate z2[k] of a known total disturbance f[k], sampled at t[k]. The error
/// is e[k] = z2[k] - f[k], with z2[k] the estimate held at sample k (before update k).
/// NaN stands for "undefined" (JSON null).
///
///  - convergence time (band b): t[k*] for the smallest k* with |e[j]| <= b for every j >= k*,
///    provided the run ends with at least `settle_window_s` inside the band (t_end - t[k*] >=
///    settle_window_s); otherwise NaN (not converged). Absolute band b = band_abs [rad/s²];
///    relative band b = band_rel · max_k |f[k]|.
///  - peak error (peaking): max |e[k]| over the transient, k < k* of the absolute band (the
///    whole run if not converged); peak ratio = peak / |e[0]| (NaN if e[0] = 0).
///  - steady RMS error: RMS of e over the last `steady_fraction` of the samples.
///  - noise gain: RMS of (z2_noisy - z2_clean) over the same steady window, divided by the RMS
///    of the measurement noise samples over that window [1/s]. z2_clean is the same estimator
///    on the same series without noise. An identity "estimator" z2 = y has noise gain 1.
///  - divergence: some z2 is non-finite, or the error grows: max |e| over the last quarter of
///    the run exceeds divergence_growth × max |e| over the quarter before it AND exceeds
///    divergence_factor × max(max|f|, divergence_floor). A stationary noisy estimate is not
///    divergent however large its noise, an exponentially growing one is.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace qc {

struct MetricOptions {
  double band_abs = 0.1;             ///< absolute band [rad/s²] (1 % of the default amplitude 10)
  double band_rel = 0.05;            ///< relative band, fraction of max |f|
  double settle_window_s = 0.05;     ///< minimum time inside the band at the end of the run [s]
  double steady_fraction = 0.5;      ///< steady window: last fraction of the samples
  double divergence_growth = 10.0;   ///< tail growth ratio that counts as growing
  double divergence_factor = 100.0;  ///< and tail error above this many times max|f| ...
  double divergence_floor = 1.0;     ///< ... with max|f| floored at this [rad/s²]
  void validate(const std::string& prefix = "metrics") const;
};

struct EstimateMetrics {
  static constexpr double kNull = std::numeric_limits<double>::quiet_NaN();
  double amplitude = kNull;  ///< max |f| [rad/s²]
  double convergence_time_abs_s = kNull;
  double convergence_time_rel_s = kNull;
  double peak_error = kNull;  ///< [rad/s²]
  double peak_ratio = kNull;
  double steady_rms_error = kNull;  ///< [rad/s²]
  double noise_gain = kNull;        ///< [1/s]
  bool diverged = false;
  double diverged_at_s = kNull;  ///< first non-finite sample, if any
};

/// Convergence time into `band` (see file comment), NaN if not converged.
double convergence_time(const std::vector<double>& t, const std::vector<double>& error, double band,
                        double settle_window_s);
/// max |error[k]| for k < end (all if end > size).
double peak_abs(const std::vector<double>& error, std::size_t end);
/// Index where the steady window starts.
std::size_t steady_start(std::size_t n, double steady_fraction);
/// RMS of x[k] for k >= start.
double rms_from(const std::vector<double>& x, std::size_t start);
/// Noise gain of z2_noisy against z2_clean with measurement noise `noise` (see file comment).
double noise_gain(const std::vector<double>& z2_noisy, const std::vector<double>& z2_clean,
                  const std::vector<double>& noise, double steady_fraction);
/// Divergence test (see file comment); `at_index` gets the first non-finite index or size.
bool is_divergent(const std::vector<double>& z2, const std::vector<double>& f,
                  const MetricOptions& o, std::size_t& at_index);

/// All metrics; noise gain only when z2_clean and noise are given (non-null).
EstimateMetrics compute_metrics(const std::vector<double>& t, const std::vector<double>& f,
                                const std::vector<double>& z2, const MetricOptions& options,
                                const std::vector<double>* z2_clean = nullptr,
                                const std::vector<double>* noise = nullptr);

}  // namespace qc
