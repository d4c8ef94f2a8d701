// SPDX-License-Identifier: MIT
#pragma once
/// @file Angle helpers.

#include <cmath>

#include "quadcert/core/scalar.h"

namespace qc {

/// Wraps an angle to (-pi, pi]. [rad]
inline double wrap_to_pi(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

/// Returns `angle_rad` shifted by a multiple of 2*pi to lie within pi of `near_rad`:
/// the unwrapping step of a continuous angle. [rad]
inline double unwrap_near(double angle_rad, double near_rad) {
  return near_rad + wrap_to_pi(angle_rad - near_rad);
}

}  // namespace qc
