// SPDX-License-Identifier: MIT
#include "quadcert/estimators/test_signals.h"

#include <cmath>
#include <random>

#include "quadcert/control/error_systems.h"
#include "quadcert/core/error.h"
#include "quadcert/core/scalar.h"

namespace qc {

namespace {

/// Sub-intervals of the composite Gauss-Legendre rule for the chirp integral: with 4 of them
/// the 5-point rule's error term (h·ω)^10/(10!·…) is below 1e-12 relative for ω·T < 2.
constexpr int kChirpQuadratureIntervals = 4;

/// 5-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr double kGlNodes[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                0.9061798459386640};
constexpr double kGlWeights[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                  0.2369268850561891, 0.2369268850561891};

/// Samples of the series: floor(D/T) + 1, tolerant to D/T being an integer up to rounding.
std::size_t sample_count(double duration_s, double t) {
  constexpr double kRoundingSlack = 1e-9;  // D/T = 1000 - 1e-13 must count as 1000
  return static_cast<std::size_t>(std::floor(duration_s / t + kRoundingSlack)) + 1;
}

}  // namespace

std::string to_string(SignalKind kind) {
  switch (kind) {
    case SignalKind::kStep:
      return "step";
    case SignalKind::kRamp:
      return "ramp";
    case SignalKind::kSine:
      return "sine";
    case SignalKind::kChirp:
      return "chirp";
    case SignalKind::kRecorded:
      return "recorded";
  }
  return "?";
}

DriveMode parse_drive_mode(const std::string& name, const std::string& key) {
  if (name == "cancel") return DriveMode::kCancel;
  if (name == "open-loop") return DriveMode::kOpenLoop;
  throw InvalidInput(key + " = \"" + name + "\": must be one of \"cancel\", \"open-loop\"");
}

std::string to_string(DriveMode mode) {
  return mode == DriveMode::kCancel ? "cancel" : "open-loop";
}

double SignalSpec::value(double t) const {
  switch (kind) {
    case SignalKind::kStep:
      return amplitude;
    case SignalKind::kRamp:
      return slope * t;
    case SignalKind::kSine:
      return amplitude * std::sin(2.0 * kPi * frequency_hz * t);
    case SignalKind::kChirp: {
      const double sweep = (chirp_end_hz - chirp_start_hz) / duration_s;
      return amplitude * std::sin(2.0 * kPi * (chirp_start_hz * t + 0.5 * sweep * t * t));
    }
    case SignalKind::kRecorded: {
      if (recorded.empty()) return 0.0;
      const double s = t / recorded_period_s;
      const auto i = static_cast<std::size_t>(std::floor(s));
      if (i + 1 >= recorded.size()) return recorded.back();
      const double w = s - static_cast<double>(i);
      return (1.0 - w) * recorded[i] + w * recorded[i + 1];
    }
  }
  return 0.0;
}

double SignalSpec::integral(double t0, double t1) const {
  switch (kind) {
    case SignalKind::kStep:
      return amplitude * (t1 - t0);
    case SignalKind::kRamp:
      return 0.5 * slope * (t1 * t1 - t0 * t0);
    case SignalKind::kSine: {
      const double w = 2.0 * kPi * frequency_hz;
      return amplitude * (std::cos(w * t0) - std::cos(w * t1)) / w;
    }
    case SignalKind::kChirp: {
      double sum = 0.0;
      const double h = (t1 - t0) / kChirpQuadratureIntervals;
      for (int j = 0; j < kChirpQuadratureIntervals; ++j) {
        const double mid = t0 + (j + 0.5) * h;
        for (int q = 0; q < 5; ++q) sum += kGlWeights[q] * value(mid + 0.5 * h * kGlNodes[q]);
      }
      return 0.5 * h * sum;
    }
    case SignalKind::kRecorded: {
      // Exact integral of the piecewise-linear interpolant: split at the record's nodes.
      double sum = 0.0;
      double a = t0;
      while (a < t1) {
        const double node = (std::floor(a / recorded_period_s + 1e-12) + 1.0) * recorded_period_s;
        const double b = std::min(node, t1);
        sum += 0.5 * (value(a) + value(b)) * (b - a);
        a = b;
      }
      return sum;
    }
  }
  return 0.0;
}

void SignalSpec::validate(const std::string& prefix) const {
  require_positive(prefix + ".duration_s", duration_s);
  require_finite(prefix + ".amplitude", amplitude);
  require_finite(prefix + ".slope", slope);
  if (kind == SignalKind::kSine) require_positive(prefix + ".frequency_hz", frequency_hz);
  if (kind == SignalKind::kChirp) {
    require_positive(prefix + ".chirp_start_hz", chirp_start_hz);
    require_positive(prefix + ".chirp_end_hz", chirp_end_hz);
  }
  if (kind == SignalKind::kRecorded) {
    require(!recorded.empty(), prefix + ".recorded", recorded.size(), "non-empty");
    require_positive(prefix + ".recorded_period_s", recorded_period_s);
  }
}

SignalSeries make_series(const SignalSpec& spec, double t, double b0, DriveMode drive) {
  spec.validate("signal");
  require_positive("sample_period_s", t);
  require_positive("b0", b0);
  const std::size_t n = sample_count(spec.duration_s, t);
  SignalSeries s;
  s.sample_period_s = t;
  s.t.resize(n);
  s.f.resize(n);
  s.x1.resize(n);
  s.u.resize(n);
  double x1 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = static_cast<double>(k) * t;
    s.t[k] = tk;
    s.f[k] = spec.value(tk);
    s.x1[k] = x1;
    s.u[k] = drive == DriveMode::kCancel ? -s.f[k] / b0 : 0.0;
    x1 = inner_loop_plant_zoh_step(x1, spec.integral(tk, tk + t), b0, s.u[k], t);  // (14)
  }
  return s;
}

std::vector<double> standard_normal_sequence(std::uint64_t seed, std::size_t n) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> out(n);
  for (auto& v : out) v = normal(rng);
  return out;
}

}  // namespace qc
