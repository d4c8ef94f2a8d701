// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Rotor mixing and allocation for the "+" layout of shared/paper-notes.md §3:
///
///   F  = k_f (w1 + w2 + w3 + w4)          M1 = L k_f (w4 - w2)
///   M2 = L k_f (w3 - w1)                  M3 = k_m (-w1 + w2 - w3 + w4)
///
/// with w_i = Ω_i². Allocation inverts this map exactly, clamps each w_i to [0, Ω_max²], and the
/// plant receives the force and torques of the clamped speeds (Figure 1: "assigned to four
/// brushless DC motors").

#include <array>

#include "model/vehicle.h"

namespace qc {

/// Collective thrust and body torques. [N], [N·m]
template <class S>
struct Wrench {
  S thrust_N{};
  std::array<S, 3> torque_Nm{};  ///< M1 (roll), M2 (pitch), M3 (yaw)
};

/// The forward mixing map: wrench produced by squared rotor speeds w_i = Ω_i² [rad²/s²].
template <class S>
Wrench<S> wrench_from_speed_sq(const RotorParams& r, const std::array<S, 4>& w) {
  const double kf = r.thrust_coeff_N_s2;
  const double lkf = r.arm_length_m * kf;
  Wrench<S> out;
  out.thrust_N = kf * (w[0] + w[1] + w[2] + w[3]);
  out.torque_Nm[0] = lkf * (w[3] - w[1]);
  out.torque_Nm[1] = lkf * (w[2] - w[0]);
  out.torque_Nm[2] = r.drag_coeff_N_m_s2 * (-w[0] + w[1] - w[2] + w[3]);
  return out;
}

/// The exact inverse of wrench_from_speed_sq (no clamping): the w_i that produce `cmd`.
std::array<double, 4> speed_sq_from_wrench(const RotorParams& r, const Wrench<double>& cmd);

/// Result of allocating a commanded wrench to the four rotors.
struct Allocation {
  std::array<double, 4> speed_rad_s{};  ///< Ω_i after clamping [rad/s]
  Wrench<double> applied{};             ///< wrench of the clamped speeds [N], [N·m]
  double gyro_speed_rad_s = 0.0;        ///< Ω_r = -Ω1 + Ω2 - Ω3 + Ω4 [rad/s]
  bool saturated = false;               ///< true when any w_i was clamped
};

/// Solves the mixing for w_i, clamps each to [0, Ω_max²] and returns the applied wrench.
Allocation allocate(const RotorParams& r, const Wrench<double>& cmd);

}  // namespace qc
