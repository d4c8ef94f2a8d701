// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Target roll and pitch from the virtual controls, equations (11) and (12).
///
/// With u1 = sqrt(τ1² + τ2² + (τ3 + g)²) (the notes read the paper's (z̈ + g) as τ3 + g),
///
///   φ^d = asin((τ1 sinψ^d - τ2 cosψ^d) / u1)                            (11)
///   θ^d = atan((τ1 cosψ^d + τ2 sinψ^d) / (u1 cosφ^d))     as printed    (12)
///
/// Putting φ^d, θ^d, u1 back into (1)-(3) (qc::thrust_acceleration, model/plant.h) shows that (11)
/// is exact but (12) is not: (1)-(3) give sinθ^d·cosφ^d·u1 = τ1 cosψ + τ2 sinψ, so the printed
/// argument is sinθ^d, not tanθ^d. The exact inverse is θ^d = atan2(τ1 cosψ^d + τ2 sinψ^d, τ3 + g).
/// The project uses the exact form by default and keeps the printed one as an option (erratum E2,
/// proofs/errata.md).

#include <cmath>
#include <string>

#include "quadcert/core/sincos.h"

namespace qc {

/// Which form of (12) to use.
enum class TargetAngleForm { kExact, kPrinted };

TargetAngleForm parse_target_angle_form(const std::string& name);  ///< "exact" | "printed"
std::string to_string(TargetAngleForm form);

/// Output of (11)-(12): target roll, pitch and the normalised thrust u1.
template <class S>
struct TargetAttitude {
  S roll_rad{};      ///< φ^d [rad]
  S pitch_rad{};     ///< θ^d [rad]
  S thrust_accel{};  ///< u1 = F/m [m/s²]
};

/// (11)-(12) for virtual controls τ1, τ2, τ3 [m/s²] and target yaw ψ^d [rad].
template <class S>
TargetAttitude<S> target_attitude(const S& tau1, const S& tau2, const S& tau3, const S& yaw_rad,
                                  double gravity_m_s2, TargetAngleForm form) {
  using std::asin;
  using std::atan;
  using std::atan2;
  using std::cos;
  using std::sqrt;
  TargetAttitude<S> out;
  const S vertical = tau3 + gravity_m_s2;
  out.thrust_accel = sqrt(tau1 * tau1 + tau2 * tau2 + vertical * vertical);
  const SinCosOf<S> yaw = sin_cos_of(yaw_rad);
  const S &sy = yaw.sin, &cy = yaw.cos;
  out.roll_rad = asin((tau1 * sy - tau2 * cy) / out.thrust_accel);  // (11)
  const S horizontal = tau1 * cy + tau2 * sy;
  if (form == TargetAngleForm::kPrinted) {
    out.pitch_rad =
        atan(horizontal / (out.thrust_accel * sin_cos_of(out.roll_rad).cos));  // (12) printed
  } else {
    out.pitch_rad = atan2(horizontal, vertical);  // exact inverse of (1)-(3)
  }
  return out;
}

}  // namespace qc
