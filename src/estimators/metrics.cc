// SPDX-License-Identifier: MIT
#include "quadcert/estimators/metrics.h"

#include <algorithm>
#include <cmath>

#include "quadcert/core/error.h"

namespace qc {

void MetricOptions::validate(const std::string& prefix) const {
  require_positive(prefix + ".band_abs", band_abs);
  require_positive(prefix + ".band_rel", band_rel);
  require_non_negative(prefix + ".settle_window_s", settle_window_s);
  require(std::isfinite(steady_fraction) && steady_fraction > 0.0 && steady_fraction <= 1.0,
          prefix + ".steady_fraction", steady_fraction, "in (0, 1]");
  require_positive(prefix + ".divergence_growth", divergence_growth);
  require_positive(prefix + ".divergence_factor", divergence_factor);
  require_positive(prefix + ".divergence_floor", divergence_floor);
}

double convergence_time(const std::vector<double>& t, const std::vector<double>& error, double band,
                        double settle_window_s) {
  const std::size_t n = std::min(t.size(), error.size());
  if (n == 0) return EstimateMetrics::kNull;
  std::size_t k = n;  // first index of the final run inside the band
  while (k > 0 && std::abs(error[k - 1]) <= band) --k;  // NaN compares false: outside
  if (k == n) return EstimateMetrics::kNull;
  if (t[n - 1] - t[k] < settle_window_s) return EstimateMetrics::kNull;
  return t[k];
}

double peak_abs(const std::vector<double>& error, std::size_t end) {
  double peak = 0.0;
  const std::size_t n = std::min(end, error.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double a = std::abs(error[k]);
    if (!std::isfinite(a)) return std::numeric_limits<double>::infinity();
    peak = std::max(peak, a);
  }
  return peak;
}

std::size_t steady_start(std::size_t n, double steady_fraction) {
  const auto len = static_cast<std::size_t>(std::ceil(steady_fraction * static_cast<double>(n)));
  return n - std::min(n, std::max<std::size_t>(len, 1));
}

double rms_from(const std::vector<double>& x, std::size_t start) {
  if (start >= x.size()) return EstimateMetrics::kNull;
  double sum = 0.0;
  for (std::size_t k = start; k < x.size(); ++k) sum += x[k] * x[k];
  return std::sqrt(sum / static_cast<double>(x.size() - start));
}

double noise_gain(const std::vector<double>& z2_noisy, const std::vector<double>& z2_clean,
                  const std::vector<double>& noise, double steady_fraction) {
  const std::size_t n = std::min({z2_noisy.size(), z2_clean.size(), noise.size()});
  const std::size_t start = steady_start(n, steady_fraction);
  std::vector<double> diff(n);
  for (std::size_t k = 0; k < n; ++k) diff[k] = z2_noisy[k] - z2_clean[k];
  const std::vector<double> noise_n(noise.begin(), noise.begin() + static_cast<long>(n));
  const double in = rms_from(noise_n, start);
  if (!(in > 0.0)) return EstimateMetrics::kNull;
  return rms_from(diff, start) / in;
}

bool is_divergent(const std::vector<double>& z2, const std::vector<double>& f,
                  const MetricOptions& o, std::size_t& at_index) {
  const std::size_t n = std::min(z2.size(), f.size());
  at_index = n;
  double max_f = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(z2[k])) {
      at_index = k;
      return true;
    }
    max_f = std::max(max_f, std::abs(f[k]));
  }
  const std::size_t quarter = n / 4;
  if (quarter == 0) return false;
  double last = 0.0;
  double before = 0.0;
  for (std::size_t k = n - 2 * quarter; k < n - quarter; ++k)
    before = std::max(before, std::abs(z2[k] - f[k]));
  for (std::size_t k = n - quarter; k < n; ++k) last = std::max(last, std::abs(z2[k] - f[k]));
  return last > o.divergence_growth * before &&
         last > o.divergence_factor * std::max(max_f, o.divergence_floor);
}

EstimateMetrics compute_metrics(const std::vector<double>& t, const std::vector<double>& f,
                                const std::vector<double>& z2, const MetricOptions& o,
                                const std::vector<double>* z2_clean,
                                const std::vector<double>* noise) {
  EstimateMetrics m;
  const std::size_t n = std::min({t.size(), f.size(), z2.size()});
  std::vector<double> error(n);
  double amplitude = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    error[k] = z2[k] - f[k];
    amplitude = std::max(amplitude, std::abs(f[k]));
  }
  m.amplitude = amplitude;
  std::size_t at = n;
  m.diverged = is_divergent(z2, f, o, at);
  if (at < n) m.diverged_at_s = t[at];
  if (m.diverged) return m;  // every other metric is undefined for a divergent estimate
  m.convergence_time_abs_s = convergence_time(t, error, o.band_abs, o.settle_window_s);
  if (amplitude > 0.0) {
    m.convergence_time_rel_s =
        convergence_time(t, error, o.band_rel * amplitude, o.settle_window_s);
  }
  std::size_t transient_end = n;
  if (std::isfinite(m.convergence_time_abs_s)) {
    transient_end = static_cast<std::size_t>(
        std::lower_bound(t.begin(), t.begin() + static_cast<long>(n), m.convergence_time_abs_s) -
        t.begin());
  }
  m.peak_error = peak_abs(error, std::max<std::size_t>(transient_end, 1));
  if (n > 0 && error[0] != 0.0) m.peak_ratio = m.peak_error / std::abs(error[0]);
  m.steady_rms_error = rms_from(error, steady_start(n, o.steady_fraction));
  if (z2_clean != nullptr && noise != nullptr) {
    m.noise_gain = noise_gain(z2, *z2_clean, *noise, o.steady_fraction);
  }
  return m;
}

}  // namespace qc
