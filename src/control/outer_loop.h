// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The PD outer loop, equation (24): v = kp·(ε + T_D·ε'), ε = ρ - angle.
///
/// Discrete form (shared/paper-notes.md §3): ε'[k] = (ρ[k] - ρ[k-1])/T - measured rate, with
/// ρ' = 0 at the first sample, so that no measured angle is differentiated. For the yaw axis
/// the error and the target increment are wrapped to (-π, π].

#include <string>

namespace qc {

struct OuterLoopGains {
  double kp = 1.0;  ///< p of Table 2 [1/s]
  double td = 0.1;  ///< d of Table 2, T_D [s]
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const OuterLoopGains&) const = default;
};

class OuterLoopPd {
 public:
  OuterLoopPd(const OuterLoopGains& gains, double sample_period_s, bool wrap_angle);
  void reset();
  /// One sample of (24): target ρ [rad], measured angle [rad] and rate [rad/s] -> v [rad/s].
  double step(double target_rad, double angle_rad, double rate_rad_s);
  const OuterLoopGains& gains() const { return gains_; }

 private:
  OuterLoopGains gains_;
  double sample_period_s_;
  bool wrap_angle_;
  bool has_previous_ = false;
  double previous_target_rad_ = 0.0;
};

}  // namespace qc
