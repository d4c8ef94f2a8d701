// SPDX-License-Identifier: MIT
#include "control/rate_step_response.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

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
  double t_low = std::numeric_limits<double>::quiet_NaN();
  double t_high = std::numeric_limits<double>::quiet_NaN();
  double w_max = 0.0;
  for (long k = 0; k < n; ++k) {
    const double t = double(k) * o.sample_period_s;
    if (std::isnan(t_low) && w >= kRiseLow * o.step_rad_s) t_low = t;
    if (std::isnan(t_high) && w >= kRiseHigh * o.step_rad_s) t_high = t;
    const double torque = controller(o.step_rad_s, w);
    w += o.sample_period_s * torque / o.inertia_kg_m2;
    w_max = std::max(w_max, w);
  }
  RateStepResult r;
  r.rise_time_s = t_high - t_low;
  r.overshoot_fraction = std::max(0.0, w_max / o.step_rad_s - 1.0);
  r.final_rate_rad_s = w;
  return r;
}

}  // namespace qc
