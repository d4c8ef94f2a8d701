// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Step response of an attitude rate loop on the undisturbed single-axis rate plant
/// I·ω' = M (the inner-loop plant (13) with f = 0 and b0 = 1/I exact when I = 1/b0), sampled
/// at T with zero-order hold: ω[k+1] = ω[k] + T·M[k]/I (exact for a held torque). Used to tune
/// the PID baseline against the ADRC inner loop (shared/paper-notes.md §3, "PID baseline").

#include <functional>

namespace qc {

struct RateStepOptions {
  double inertia_kg_m2 = 2.0e-3;   ///< I of the plant [kg·m²]
  double sample_period_s = 0.001;  ///< T [s]
  double step_rad_s = 1.0;         ///< amplitude of the rate reference step [rad/s]
  double horizon_s = 1.0;          ///< how long to simulate [s]
};

struct RateStepResult {
  double rise_time_s = 0.0;         ///< 10 % -> 90 % of the step; NaN if never reached [s]
  double overshoot_fraction = 0.0;  ///< max(ω)/step - 1, >= 0
  double final_rate_rad_s = 0.0;    ///< ω at the horizon [rad/s]
};

/// `controller(v, measured_rate) -> torque` is called once per sample.
RateStepResult rate_step_response(const std::function<double(double, double)>& controller,
                                  const RateStepOptions& options);

}  // namespace qc
