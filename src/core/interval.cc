// SPDX-License-Identifier: MIT
#include "core/interval.h"

#include "model/fal.h"

namespace qc {

Interval fal(const Interval& e, double alpha, double delta) {
  // pow and the division by δ^(1-α) are libm calls: widen like the transcendental functions.
  return Interval::outward(fal(e.lo(), alpha, delta), fal(e.hi(), alpha, delta),
                           kTranscendentalUlps);
}

}  // namespace qc
