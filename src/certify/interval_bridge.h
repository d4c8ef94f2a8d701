// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// TEMPORARY (until the scalar branch's complete qc::Interval is merged, commit prefix
/// `interval-api:`): pow(Interval, double) for x >= 0 and exponent > 0, which fal's templated
/// branches name. It is only instantiated, never reached, by the certifier's linear-region
/// evaluations; it is sound regardless: x ↦ x^p is increasing on [0, ∞) for p > 0, each bound
/// is widened by kTranscendentalUlps like the other libm-based enclosures of core/interval.h.
/// Delete this file when core/interval.h provides pow.

#include <cmath>

#include "core/error.h"
#include "core/interval.h"

namespace qc {

inline Interval pow(const Interval& x, double p) {
  if (!(p > 0.0) || x.lo() < 0.0) {
    throw NumericalFailure("pow(Interval, double): only x >= 0 and p > 0 are implemented here");
  }
  const Interval r =
      Interval::outward(std::pow(x.lo(), p), std::pow(x.hi(), p), kTranscendentalUlps);
  return Interval(std::fmax(r.lo(), 0.0), r.hi());
}

}  // namespace qc
