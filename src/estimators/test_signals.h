// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Test signals for the estimator benchmark: a total disturbance f(t) with known truth, the
/// plant (13)-(15) ẋ1 = f + b0·u driven by it, and the sampled measurement y[k] = x1(kT) + n[k].
///
/// Plant drive (DriveMode): by default the input cancels the true disturbance as a perfect
/// ADRC loop would, u[k] = -f(kT)/b0, held over the sample period ("cancel"): the b0·u channel
/// of the observer is exercised with realistic, varying u, and x1 stays bounded (it moves only
/// by ∫(f(t) - f(kT))dt within each step). "open-loop" sets u = 0: x1 is the integral of f.
///
/// x1 is integrated exactly between samples:
///   x1[k+1] = x1[k] + ∫_{kT}^{(k+1)T} f(t) dt + T·b0·u[k],   x1[0] = 0,
/// with the closed-form antiderivative for step, ramp and sine, the exact integral of the
/// piecewise-linear interpolant for a recorded f, and composite Gauss-Legendre quadrature for
/// the chirp (kChirpQuadratureIntervals × 5 points per step: relative error below 1e-12 for
/// ω·T < 2).

#include <cstdint>
#include <string>
#include <vector>

namespace qc {

enum class SignalKind { kStep, kRamp, kSine, kChirp, kRecorded };
std::string to_string(SignalKind kind);

enum class DriveMode { kCancel, kOpenLoop };
DriveMode parse_drive_mode(const std::string& name, const std::string& key = "drive");
std::string to_string(DriveMode mode);

/// One total disturbance f(t) [rad/s²], t >= 0.
struct SignalSpec {
  SignalKind kind = SignalKind::kStep;
  std::string name = "step";
  double duration_s = 1.0;
  double amplitude = 10.0;         ///< step height, sine and chirp amplitude [rad/s²]
  double slope = 10.0;             ///< ramp f = slope·t [rad/s³]
  double frequency_hz = 1.0;       ///< sine f = A·sin(2π·ν·t)
  double chirp_start_hz = 0.5;     ///< chirp: frequency rises linearly from start to end over
  double chirp_end_hz = 50.0;      ///< the duration, f = A·sin(2π(ν0·t + (ν1-ν0)·t²/(2D)))
  std::vector<double> recorded{};  ///< recorded f at t = i·recorded_period_s
  double recorded_period_s = 0.001;

  double value(double t) const;                 ///< f(t)
  double integral(double t0, double t1) const;  ///< ∫_{t0}^{t1} f(t) dt
  void validate(const std::string& prefix) const;
};

/// A sampled run of the plant driven by one signal, without noise (noise is added by the
/// caller from a seeded standard-normal sequence, so every estimator sees the same noise).
struct SignalSeries {
  double sample_period_s = 0.001;
  std::vector<double> t;   ///< kT [s]
  std::vector<double> f;   ///< f(kT) [rad/s²]
  std::vector<double> x1;  ///< x1(kT) [rad/s]
  std::vector<double> u;   ///< u[k] [N·m]
};

/// Samples `spec` at period T over its duration (floor(D/T) + 1 samples).
SignalSeries make_series(const SignalSpec& spec, double sample_period_s, double b0,
                         DriveMode drive);

/// n standard-normal samples from std::mt19937_64(seed) (libstdc++'s normal_distribution).
std::vector<double> standard_normal_sequence(std::uint64_t seed, std::size_t n);

}  // namespace qc
