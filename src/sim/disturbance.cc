// SPDX-License-Identifier: MIT
#include "quadcert/sim/disturbance.h"

#include <cmath>

#include "quadcert/core/error.h"
#include "quadcert/core/scalar.h"

namespace qc {

namespace {
void require_finite3(const std::string& key, const std::array<double, 3>& v) {
  for (int i = 0; i < 3; ++i) require_finite(key + "[" + std::to_string(i) + "]", v[i]);
}
/// Whether every component is finite (the series check builds its messages only on failure:
/// a 20 s series at T = 1 ms has 40,000 vectors, and their message strings cost as much as
/// the simulation itself).
bool all_finite3(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
void require_non_negative3(const std::string& key, const std::array<double, 3>& v) {
  for (int i = 0; i < 3; ++i) require_non_negative(key + "[" + std::to_string(i) + "]", v[i]);
}
void require_positive3(const std::string& key, const std::array<double, 3>& v) {
  for (int i = 0; i < 3; ++i) require_positive(key + "[" + std::to_string(i) + "]", v[i]);
}
}  // namespace

void DisturbanceParams::validate(const std::string& prefix) const {
  require_finite3(prefix + ".force.constant_N", force.constant_N);
  require_finite3(prefix + ".force.sine_amplitude_N", force.sine_amplitude_N);
  require_non_negative(prefix + ".force.sine_frequency_hz", force.sine_frequency_hz);
  require_finite(prefix + ".force.sine_phase_rad", force.sine_phase_rad);
  require_finite3(prefix + ".force.gust_amplitude_N", force.gust_amplitude_N);
  require_non_negative(prefix + ".force.gust_start_s", force.gust_start_s);
  require_positive(prefix + ".force.gust_duration_s", force.gust_duration_s);
  require_non_negative3(prefix + ".force.turbulence_intensity_N", force.turbulence_intensity_N);
  require_positive(prefix + ".force.turbulence_correlation_time_s",
                   force.turbulence_correlation_time_s);
  require_finite3(prefix + ".torque.constant_Nm", torque.constant_Nm);
  require_finite3(prefix + ".torque.sine_amplitude_Nm", torque.sine_amplitude_Nm);
  require_non_negative(prefix + ".torque.sine_frequency_hz", torque.sine_frequency_hz);
  require_non_negative3(prefix + ".noise.angle_std_rad", noise.angle_std_rad);
  require_non_negative3(prefix + ".noise.rate_std_rad_s", noise.rate_std_rad_s);
  require_positive(prefix + ".mismatch.mass_scale", mismatch.mass_scale);
  require_positive3(prefix + ".mismatch.inertia_scale", mismatch.inertia_scale);
}

bool DisturbanceParams::none() const {
  for (int i = 0; i < 3; ++i) {
    if (force.constant_N[i] != 0.0 || force.sine_amplitude_N[i] != 0.0 ||
        force.gust_amplitude_N[i] != 0.0 || force.turbulence_intensity_N[i] != 0.0 ||
        torque.constant_Nm[i] != 0.0 || torque.sine_amplitude_Nm[i] != 0.0 ||
        noise.angle_std_rad[i] != 0.0 || noise.rate_std_rad_s[i] != 0.0) {
      return false;
    }
  }
  return true;
}

void DisturbanceSeries::validate() const {
  require_positive("disturbance series sample_period_s", sample_period_s);
  require(force_N.size() == torque_Nm.size(), "disturbance series rows", double(torque_Nm.size()),
          "as many torque rows as force rows (" + std::to_string(force_N.size()) + ")");
  for (std::size_t k = 0; k < force_N.size(); ++k) {
    if (all_finite3(force_N[k]) && all_finite3(torque_Nm[k])) continue;
    require_finite3("disturbance series row " + std::to_string(k) + " force_N", force_N[k]);
    require_finite3("disturbance series row " + std::to_string(k) + " torque_Nm", torque_Nm[k]);
  }
}

DisturbanceModel::DisturbanceModel(const DisturbanceParams& params, double sample_period_s,
                                   const DisturbanceSeries* added)
    : params_(params), sample_period_s_(sample_period_s), rng_(params.seed), added_(added) {
  params_.validate();
  require_positive("sample_period_s", sample_period_s);
  if (added_ != nullptr) {
    added_->validate();
    require(added_->sample_period_s == sample_period_s, "disturbance series sample_period_s",
            added_->sample_period_s,
            "equal to the scenario's sample period " + std::to_string(sample_period_s) + " s");
    has_force_ = has_torque_ = true;
  }
  // Skip the transcendental calls of the deterministic parts when they are all zero (the
  // simulator evaluates the force at every integrator stage).
  for (int i = 0; i < 3; ++i) {
    has_force_ = has_force_ || params_.force.constant_N[i] != 0.0 ||
                 params_.force.sine_amplitude_N[i] != 0.0 ||
                 params_.force.gust_amplitude_N[i] != 0.0;
    has_torque_ = has_torque_ || params_.torque.constant_Nm[i] != 0.0 ||
                  params_.torque.sine_amplitude_Nm[i] != 0.0;
  }
}

void DisturbanceModel::advance_to_sample() {
  const auto& f = params_.force;
  const double a = std::exp(-sample_period_s_ / f.turbulence_correlation_time_s);
  for (int i = 0; i < 3; ++i) {
    const double sigma = f.turbulence_intensity_N[i];
    if (sigma > 0.0) {
      const double n = normal_(rng_);
      // Stationary start: w[0] ~ N(0, σ²); then the exact discretisation of the Gauss-Markov
      // process.
      turbulence_[i] =
          started_ ? a * turbulence_[i] + sigma * std::sqrt(1.0 - a * a) * n : sigma * n;
    }
  }
  for (int i = 0; i < 3; ++i) {
    angle_noise_[i] =
        params_.noise.angle_std_rad[i] > 0.0 ? params_.noise.angle_std_rad[i] * normal_(rng_) : 0.0;
    rate_noise_[i] = params_.noise.rate_std_rad_s[i] > 0.0
                         ? params_.noise.rate_std_rad_s[i] * normal_(rng_)
                         : 0.0;
  }
  started_ = true;
  ++sample_;
  if (added_ != nullptr) {
    const bool in = std::size_t(sample_) < added_->force_N.size();
    added_force_ = in ? added_->force_N[std::size_t(sample_)] : std::array<double, 3>{};
    added_torque_ = in ? added_->torque_Nm[std::size_t(sample_)] : std::array<double, 3>{};
  }
}

std::array<double, 3> DisturbanceModel::force_N(double t_s) const {
  const auto& f = params_.force;
  if (!has_force_) return turbulence_;
  const double sine = std::sin(2.0 * kPi * f.sine_frequency_hz * t_s + f.sine_phase_rad);
  const double tau = t_s - f.gust_start_s;
  const double gust = (tau >= 0.0 && tau <= f.gust_duration_s)
                          ? 0.5 * (1.0 - std::cos(2.0 * kPi * tau / f.gust_duration_s))
                          : 0.0;
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) {
    out[i] = f.constant_N[i] + f.sine_amplitude_N[i] * sine + f.gust_amplitude_N[i] * gust +
             turbulence_[i] + added_force_[i];
  }
  return out;
}

std::array<double, 3> DisturbanceModel::torque_Nm(double t_s) const {
  const auto& q = params_.torque;
  if (!has_torque_) return {};
  const double sine = std::sin(2.0 * kPi * q.sine_frequency_hz * t_s);
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i)
    out[i] = q.constant_Nm[i] + q.sine_amplitude_Nm[i] * sine + added_torque_[i];
  return out;
}

}  // namespace qc
