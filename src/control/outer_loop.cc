// SPDX-License-Identifier: MIT
#include "control/outer_loop.h"

#include "core/angles.h"
#include "core/error.h"

namespace qc {

template <>
void OuterLoopGainsOf<double>::validate(const std::string& prefix) const {
  require_positive(prefix + ".kp", kp);
  require_non_negative(prefix + ".td", td);
}

OuterLoopPd::OuterLoopPd(const OuterLoopGains& gains, double sample_period_s, bool wrap_angle)
    : gains_(gains), sample_period_s_(sample_period_s), wrap_angle_(wrap_angle) {
  gains_.validate("outer_loop");
  require_positive("sample_period_s", sample_period_s);
}

void OuterLoopPd::reset() {
  has_previous_ = false;
  previous_target_rad_ = 0.0;
}

double OuterLoopPd::step(double target_rad, double angle_rad, double rate_rad_s) {
  double error = target_rad - angle_rad;
  double target_increment = has_previous_ ? target_rad - previous_target_rad_ : 0.0;
  if (wrap_angle_) {
    error = wrap_to_pi(error);
    target_increment = wrap_to_pi(target_increment);
  }
  previous_target_rad_ = target_rad;
  has_previous_ = true;
  return outer_loop_pd(gains_, error, target_increment, rate_rad_s, sample_period_s_);  // (24)
}

}  // namespace qc
