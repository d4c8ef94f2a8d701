// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// One sinusoid of the bounded ω(t) of the ideal inner loop and its first two integrals from
/// 0, in closed form, templated on the scalar (double for qc::OmegaSignal, an AD scalar for the
/// Ipopt transcription of falsify/transcription.h):
///
///   ω(t)      = A sin(2πF t + φ)
///   ∫_0^t ω   = A/(2πF)·(cos φ - cos(2πF t + φ))
///   ∫_0^t ∫ω  = A/(2πF)·(t cos φ - (sin(2πF t + φ) - sin φ)/(2πF))
///
/// Units: A [rad/s³], F [Hz], φ [rad], t [s].

#include <cmath>

#include "quadcert/core/scalar.h"

namespace qc {

template <class S>
S sinusoid_value(const S& amplitude, const S& frequency_hz, const S& phase_rad, double t) {
  using std::sin;
  return amplitude * sin(2.0 * kPi * frequency_hz * t + phase_rad);
}

template <class S>
S sinusoid_integral(const S& amplitude, const S& frequency_hz, const S& phase_rad, double t) {
  using std::cos;
  const S w = 2.0 * kPi * frequency_hz;
  return amplitude / w * (cos(phase_rad) - cos(w * t + phase_rad));
}

template <class S>
S sinusoid_integral2(const S& amplitude, const S& frequency_hz, const S& phase_rad, double t) {
  using std::cos;
  using std::sin;
  const S w = 2.0 * kPi * frequency_hz;
  return amplitude / w * (cos(phase_rad) * t - (sin(w * t + phase_rad) - sin(phase_rad)) / w);
}

}  // namespace qc
