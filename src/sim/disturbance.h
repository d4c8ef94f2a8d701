// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Disturbances of the simulator, each optional (zero by default) and seeded:
///  - external force in the earth frame [N]: constant; sinusoid A·sin(2πf t + phase);
///    1-cosine gust ½A(1 - cos(2π(t - t0)/T_g)) on [t0, t0 + T_g]; turbulence of the Dryden
///    form (below);
///  - external torque about each axis [N·m]: constant and sinusoid;
///  - Gaussian noise on the measured angles [rad] and rates [rad/s];
///  - mismatch of mass and inertia: the plant's values are the nominal ones times a scale,
///    the controller keeps the nominal values.
///
/// Turbulence: per axis, a force with the first-order (longitudinal) Dryden spectrum
/// Φ(ω) = σ²·(2τ/π)/(1 + τ²ω²), τ = L/V the correlation time, i.e. a Gauss-Markov process
/// w' = -w/τ + noise, sampled exactly at the controller's period T and held between samples:
/// w[k+1] = a·w[k] + σ·sqrt(1 - a²)·n[k], a = exp(-T/τ), n[k] ~ N(0, 1), w[0] ~ N(0, σ²).

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace qc {

struct ForceDisturbanceParams {
  std::array<double, 3> constant_N{};
  std::array<double, 3> sine_amplitude_N{};
  double sine_frequency_hz = 0.0;
  double sine_phase_rad = 0.0;
  std::array<double, 3> gust_amplitude_N{};
  double gust_start_s = 0.0;
  double gust_duration_s = 1.0;
  std::array<double, 3> turbulence_intensity_N{};  ///< σ per axis [N]
  double turbulence_correlation_time_s = 1.0;      ///< τ = L/V [s]
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const ForceDisturbanceParams&) const = default;
};

struct TorqueDisturbanceParams {
  std::array<double, 3> constant_Nm{};
  std::array<double, 3> sine_amplitude_Nm{};
  double sine_frequency_hz = 0.0;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const TorqueDisturbanceParams&) const = default;
};

struct NoiseParams {
  std::array<double, 3> angle_std_rad{};
  std::array<double, 3> rate_std_rad_s{};
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const NoiseParams&) const = default;
};

struct MismatchParams {
  double mass_scale = 1.0;  ///< plant mass = nominal × scale
  std::array<double, 3> inertia_scale{1.0, 1.0, 1.0};
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const MismatchParams&) const = default;
};

struct DisturbanceParams {
  ForceDisturbanceParams force{};
  TorqueDisturbanceParams torque{};
  NoiseParams noise{};
  MismatchParams mismatch{};
  std::uint64_t seed = 1;  ///< seeds turbulence and noise (reported in the summary)
  void validate(const std::string& prefix = "disturbance") const;
  /// True when no force, torque or noise is configured (mismatch aside).
  bool none() const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const DisturbanceParams&) const = default;
};

/// An added disturbance given as a time series on the controller's sample grid (the hook of
/// `quadcert falsify --system closed-loop` and `quadcert simulate --disturbance-file`): row k
/// is the earth-frame force [N] and body torque [N·m] added over [kT, (k+1)T) on top of the
/// scenario's own disturbances, sampled and held like the turbulence. Rows beyond the end of
/// the series add nothing.
struct DisturbanceSeries {
  double sample_period_s = 0.001;                  ///< T of the rows [s]
  std::vector<std::array<double, 3>> force_N{};    ///< per row, x y z (earth frame) [N]
  std::vector<std::array<double, 3>> torque_Nm{};  ///< per row, roll pitch yaw (body) [N·m]
  /// Throws InvalidInput unless T > 0, both columns have the same length and every value is
  /// finite.
  void validate() const;
};

/// The disturbance signals along one run. Deterministic for a given seed.
class DisturbanceModel {
 public:
  /// `added` (optional, not owned, must outlive the model) is held sample by sample on top of
  /// `params`; its sample period must equal `sample_period_s` (else InvalidInput).
  DisturbanceModel(const DisturbanceParams& params, double sample_period_s,
                   const DisturbanceSeries* added = nullptr);
  /// Advances the sampled parts (turbulence, noise) to sample k; call once per sample, in order.
  void advance_to_sample();
  /// External force at time t (continuous parts at t, turbulence held from the last sample).
  std::array<double, 3> force_N(double t_s) const;
  std::array<double, 3> torque_Nm(double t_s) const;
  const std::array<double, 3>& angle_noise_rad() const { return angle_noise_; }
  const std::array<double, 3>& rate_noise_rad_s() const { return rate_noise_; }

 private:
  DisturbanceParams params_;
  double sample_period_s_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool started_ = false;
  bool has_force_ = false;   ///< any constant, sine or gust force configured
  bool has_torque_ = false;  ///< any constant or sine torque configured
  std::array<double, 3> turbulence_{};
  const DisturbanceSeries* added_ = nullptr;
  long sample_ = -1;                     ///< index of the current sample
  std::array<double, 3> added_force_{};  ///< the added series' row of the current sample
  std::array<double, 3> added_torque_{};
  std::array<double, 3> angle_noise_{};
  std::array<double, 3> rate_noise_{};
};

}  // namespace qc
