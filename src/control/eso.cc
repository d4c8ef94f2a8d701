// SPDX-License-Identifier: MIT
#include "control/eso.h"

#include "core/error.h"

namespace qc {

template <>
void EsoGainsOf<double>::validate(const std::string& prefix) const {
  require_positive(prefix + ".beta1", beta1);
  require_positive(prefix + ".beta2", beta2);
  require_positive(prefix + ".b0", b0);
  require(std::isfinite(alpha) && alpha > 0.0 && alpha <= 1.0, prefix + ".eso_alpha", alpha,
          "in (0, 1]");
  require_non_negative(prefix + ".delta1", delta1);
}

NonlinearEso::NonlinearEso(const EsoGains& gains, double sample_period_s)
    : gains_(gains), sample_period_s_(sample_period_s) {
  gains_.validate("eso");
  require_positive("sample_period_s", sample_period_s);
}

void NonlinearEso::reset(double z1, double z2) { z_ = {z1, z2}; }

void NonlinearEso::update(double measured_rate, double input) {
  const auto dz = eso_rhs(gains_, z_[0], z_[1], measured_rate, input);
  z_[0] += sample_period_s_ * dz[0];
  z_[1] += sample_period_s_ * dz[1];
}

}  // namespace qc
