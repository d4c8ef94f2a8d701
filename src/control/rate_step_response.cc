// SPDX-License-Identifier: MIT
#include "quadcert/control/rate_step_response.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "quadcert/control/error_systems.h"
#include "quadcert/core/error.h"

namespace qc {

namespace {
constexpr double kRiseLow = 0.1;   // 10 % of the step
constexpr double kRiseHigh = 0.9;  // 90 % of the step
}  // namespace

RateStepResult rate_step_response(const std::function<double(double, double)>& controller,
                                  const RateStepOptions& o) {
  require_positive("inertia_kg_m2", o.inertia_kg_m2);
  require_positive("sample_period_s", o.sample_period_s);
  require_positive("step_rad_s", o.step_rad_s);
  require_positive("horizon_s", o.horizon_s);
  const long n = std::lround(o.horizon_s / o.sample_period_s);
  double w = 0.0;
  long k_low = -1;  // first sample at or above 10 % (-1: not yet)
  long k_high = -1;
  double w_max = 0.0;
  for (long k = 0; k < n; ++k) {
    if (k_low < 0 && w >= kRiseLow * o.step_rad_s) k_low = k;
    if (k_high < 0 && w >= kRiseHigh * o.step_rad_s) k_high = k;
    const double torque = controller(o.step_rad_s, w);
    w = inner_loop_plant_zoh_step(w, 0.0, 1.0 / o.inertia_kg_m2, torque, o.sample_period_s);
    w_max = std::max(w_max, w);
  }
  RateStepResult r;
  // A whole number of samples over the sample rate 1/T (for T = 1 ms both are exact, so a
  // rise time of 84 samples is the double nearest 0.084 s).
  r.rise_time_s = k_high >= 0 ? double(k_high - k_low) / (1.0 / o.sample_period_s)
                              : std::numeric_limits<double>::quiet_NaN();
  r.overshoot_fraction = std::max(0.0, w_max / o.step_rad_s - 1.0);
  r.final_rate_rad_s = w;
  return r;
}

}  // namespace qc
