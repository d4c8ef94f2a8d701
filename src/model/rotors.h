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
/// brushless DC motors"). Written once on the scalar type: `double` (simulation), AD (gradients)
/// and intervals (enclosures, see clamp_speed_sq for what the clamp does on each).

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include "quadcert/core/affine_form.h"
#include "quadcert/core/scalar.h"
#include "quadcert/model/vehicle.h"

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

/// The four combinations of the w_i that the wrench fixes, one per component.
template <class S>
struct MixingSums {
  S total{};    ///< Σ w = F / k_f
  S roll{};     ///< w4 - w2 = M1 / (L k_f)
  S pitch{};    ///< w3 - w1 = M2 / (L k_f)
  S yaw_mix{};  ///< -w1 + w2 - w3 + w4 = M3 / k_m
};

/// The combinations of the w_i that produce `cmd` (the mixing map solved per component).
template <class S>
MixingSums<S> mixing_sums_from_wrench(const RotorParams& r, const Wrench<S>& cmd) {
  return {S(cmd.thrust_N / r.thrust_coeff_N_s2),
          S(cmd.torque_Nm[0] / (r.arm_length_m * r.thrust_coeff_N_s2)),
          S(cmd.torque_Nm[1] / (r.arm_length_m * r.thrust_coeff_N_s2)),
          S(cmd.torque_Nm[2] / r.drag_coeff_N_m_s2)};
}

/// The exact inverse of wrench_from_speed_sq (no clamping): the w_i that produce `cmd`.
template <class S>
std::array<S, 4> speed_sq_from_wrench(const RotorParams& r, const Wrench<S>& cmd) {
  const MixingSums<S> m = mixing_sums_from_wrench(r, cmd);
  const S &s = m.total, &a = m.roll, &b = m.pitch, &c = m.yaw_mix;
  const S odd = 0.5 * (s - c);   // w1 + w3
  const S even = 0.5 * (s + c);  // w2 + w4
  return {S(0.5 * (odd - b)), S(0.5 * (even - a)), S(0.5 * (odd + b)), S(0.5 * (even + a))};
}

/// One squared speed clamped to [0, w_max] [rad²/s²], and whether the clamp (possibly) acted.
template <class S>
struct ClampedSpeedSq {
  S value{};
  bool clamped = false;
};

/// w clamped to [0, w_max] on scalar `S`:
///  - double: std::clamp; a NaN command stays NaN (so that the simulator's divergence check
///    sees it), and `clamped` is w != clamp(w) (true for NaN);
///  - interval: the image of the clamp over the interval, [clamp(lo), clamp(hi)] (the clamp is
///    monotone), so an interval straddling 0 or w_max gives the hull of the clamped and the
///    unclamped part; `clamped` is "possibly clamped" (some point of w lies outside [0, w_max]);
///  - qc::AffineForm: the Lipschitz clamp's linearisation (core/affine_form.h clamp);
///    `clamped` is "possibly clamped";
///  - AD: clamped on the value; a clamped result is the bound as a constant (derivative zero),
///    an unclamped one keeps its derivatives (at a bound itself, the one-sided derivative of the
///    unclamped side).
template <class S>
ClampedSpeedSq<S> clamp_speed_sq(const S& w, double w_max) {
  ClampedSpeedSq<S> out;
  if constexpr (std::is_same_v<S, double>) {
    out.value = std::isnan(w) ? w : std::clamp(w, 0.0, w_max);
    out.clamped = out.value != w;
  } else if constexpr (std::is_same_v<S, AffineForm>) {
    const Interval range = w.range();
    out.value = clamp(w, 0.0, w_max);
    out.clamped = range.lo() < 0.0 || range.hi() > w_max;
  } else if constexpr (IntervalScalar<S>) {
    out.value = min(max(w, S(0.0)), S(w_max));
    out.clamped = certainly_lt(lower_point(w), S(0.0)) || certainly_lt(S(w_max), upper_point(w));
  } else {
    const double v = value_of(w);
    if (v < 0.0) {
      out.value = S(0.0);
      out.clamped = true;
    } else if (v > w_max) {
      out.value = S(w_max);
      out.clamped = true;
    } else {
      out.value = w;
      out.clamped = std::isnan(v);
    }
  }
  return out;
}

/// Result of allocating a commanded wrench to the four rotors, on scalar `S`.
template <class S>
struct AllocationOf {
  std::array<S, 4> speed_rad_s{};  ///< Ω_i after clamping [rad/s]
  Wrench<S> applied{};             ///< wrench of the clamped speeds [N], [N·m]
  S gyro_speed_rad_s{};            ///< Ω_r = -Ω1 + Ω2 - Ω3 + Ω4 [rad/s]
  /// True when any w_i was clamped; on an interval scalar "possibly saturated": some point of
  /// the commanded box needs a clamp (false means no point does).
  bool saturated = false;
};
using Allocation = AllocationOf<double>;

/// Solves the mixing for w_i, clamps each to [0, Ω_max²] (clamp_speed_sq) and returns the
/// applied wrench of the clamped speeds and Ω_r, on scalar `S`. On an interval scalar the result
/// encloses the allocation of every point of `cmd`.
template <class S>
AllocationOf<S> allocate(const RotorParams& r, const Wrench<S>& cmd) {
  using std::sqrt;
  const std::array<S, 4> w_cmd = speed_sq_from_wrench(r, cmd);
  const double w_max = r.max_speed_rad_s * r.max_speed_rad_s;
  AllocationOf<S> out;
  std::array<S, 4> w{};
  for (int i = 0; i < 4; ++i) {
    const ClampedSpeedSq<S> c = clamp_speed_sq(w_cmd[i], w_max);
    w[i] = c.value;
    if (c.clamped) out.saturated = true;
    out.speed_rad_s[i] = sqrt(w[i]);
  }
  out.applied = wrench_from_speed_sq(r, w);
  const auto& o = out.speed_rad_s;
  out.gyro_speed_rad_s = -o[0] + o[1] - o[2] + o[3];
  if constexpr (std::is_same_v<S, AffineForm>) {
    // Affine forms (the set-valued sample map of reach/sampled_loop.h): where no rotor is clamped,
    // the same real numbers in forms without the dependency problem. The mixing and its inverse
    // compose to the identity, so the applied wrench is the command; and with Ω_i = sqrt(w_i),
    //   Ω_r = (Ω2 - Ω1) + (Ω4 - Ω3) = (w2 - w1)/(Ω1 + Ω2) + (w4 - w3)/(Ω3 + Ω4),
    //   w2 - w1 = (c - a + b)/2, w4 - w3 = (c + a - b)/2
    // (a, b, c the roll, pitch and yaw sums of the mixing): free of the total Σ w, whose
    // sensitivity 1/k_f would otherwise not cancel between the four square roots.
    if (!out.saturated) {
      const MixingSums<S> m = mixing_sums_from_wrench(r, cmd);
      out.applied = cmd;
      out.gyro_speed_rad_s = S(0.5 * (m.yaw_mix - m.roll + m.pitch)) / (o[0] + o[1]) +
                             S(0.5 * (m.yaw_mix + m.roll - m.pitch)) / (o[2] + o[3]);
    }
  }
  return out;
}

/// allocate on `double` (a non-template overload, so that a braced wrench converts).
inline Allocation allocate(const RotorParams& r, const Wrench<double>& cmd) {
  return allocate<double>(r, cmd);
}

}  // namespace qc
