// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The quadrotor plant, equations (1)-(6) of the paper, written once and templated on the
/// scalar type.
///
///   ẍ = (sinθ cosφ cosψ + sinψ sinφ) u1 + Fx/m        (1)  [printed as v̈]
///   ÿ = (sinθ cosφ sinψ - cosψ sinφ) u1 + Fy/m        (2)  [printed as j]
///   z̈ = (cosθ cosφ) u1 - g + Fz/m                     (3)
///   φ̈ = u2 + (-I_R θ̇ Ω_r + θ̇ ψ̇ (I_y - I_z)) / I_x     (4)
///   θ̈ = u3 + ( I_R φ̇ Ω_r + φ̇ ψ̇ (I_z - I_x)) / I_y     (5)
///   ψ̈ = u4 + (φ̇ θ̇ (I_x - I_y)) / I_z                 (6)
///
/// with u1 = F/m, u2..u4 = (M_i + external torque_i)/I. (F_x, F_y, F_z) is an external force
/// in the earth frame (the project's disturbance input; zero in the paper). The paper writes
/// (4)-(6) directly in the Euler-angle rates, and so does this model.

#include <array>
#include <cmath>

#include "quadcert/model/rotors.h"
#include "quadcert/model/vehicle.h"

namespace qc {

/// Indices into the 12-dimensional plant state.
enum StateIndex : int {
  kX = 0,
  kY,
  kZ,
  kVx,
  kVy,
  kVz,
  kPhi,
  kTheta,
  kPsi,
  kPhiDot,
  kThetaDot,
  kPsiDot,
  kStateSize
};

template <class S>
using PlantState = std::array<S, kStateSize>;

/// What acts on the plant over one interval: the wrench of the clamped rotor speeds, the
/// gyroscopic rotor speed Ω_r, and the external force and torque.
template <class S>
struct PlantInput {
  Wrench<S> wrench{};            ///< thrust [N], torques [N·m]
  S gyro_speed_rad_s{};          ///< Ω_r [rad/s]
  std::array<S, 3> force_N{};    ///< external force, earth frame [N]
  std::array<S, 3> torque_Nm{};  ///< external torque about roll/pitch/yaw [N·m]
};

/// The thrust terms of (1)-(3) from the attitude's sines and cosines: the earth-frame
/// acceleration (without gravity and external force) that attitude (φ, θ, ψ) and normalised
/// thrust u1 = F/m produce. [m/s²]
template <class S>
std::array<S, 3> thrust_acceleration_from_trig(const S& sphi, const S& cphi, const S& sth,
                                               const S& cth, const S& spsi, const S& cpsi,
                                               const S& u1) {
  return {(sth * cphi * cpsi + spsi * sphi) * u1,  // (1)
          (sth * cphi * spsi - cpsi * sphi) * u1,  // (2)
          (cth * cphi) * u1};                      // (3), + g on the left
}

/// The thrust terms of (1)-(3) for roll φ, pitch θ, yaw ψ [rad] and u1 [m/s²]: (τ1, τ2, τ3 + g)
/// of the position laws when the attitude is the target one (the round trip of (11)-(12)).
template <class S>
std::array<S, 3> thrust_acceleration(const S& roll, const S& pitch, const S& yaw, const S& u1) {
  using std::cos;
  using std::sin;
  return thrust_acceleration_from_trig(S(sin(roll)), S(cos(roll)), S(sin(pitch)), S(cos(pitch)),
                                       S(sin(yaw)), S(cos(yaw)), u1);
}

/// Right-hand side of (1)-(6): writes dx/dt of state `s` under input `in` into `ds`.
template <class S>
void plant_rhs(const VehicleParams& p, const PlantState<S>& s, const PlantInput<S>& in,
               PlantState<S>& ds) {
  using std::cos;
  using std::sin;
  const S& phi = s[kPhi];
  const S& theta = s[kTheta];
  const S& psi = s[kPsi];
  const S sphi = sin(phi), cphi = cos(phi), sth = sin(theta), cth = cos(theta);
  const S spsi = sin(psi), cpsi = cos(psi);
  const S u1 = in.wrench.thrust_N / p.mass_kg;
  const double ix = p.inertia_kg_m2[0], iy = p.inertia_kg_m2[1], iz = p.inertia_kg_m2[2];
  const double ir = p.rotor_inertia_kg_m2;
  const S& pd = s[kPhiDot];
  const S& td = s[kThetaDot];
  const S& sd = s[kPsiDot];

  ds[kX] = s[kVx];
  ds[kY] = s[kVy];
  ds[kZ] = s[kVz];
  const std::array<S, 3> thrust =
      thrust_acceleration_from_trig(sphi, cphi, sth, cth, spsi, cpsi, u1);
  ds[kVx] = thrust[0] + in.force_N[0] / p.mass_kg;                   // (1)
  ds[kVy] = thrust[1] + in.force_N[1] / p.mass_kg;                   // (2)
  ds[kVz] = thrust[2] - p.gravity_m_s2 + in.force_N[2] / p.mass_kg;  // (3)
  ds[kPhi] = pd;
  ds[kTheta] = td;
  ds[kPsi] = sd;
  const S& om = in.gyro_speed_rad_s;
  ds[kPhiDot] = (in.wrench.torque_Nm[0] + in.torque_Nm[0]) / ix +
                (-ir * td * om + td * sd * (iy - iz)) / ix;  // (4)
  ds[kThetaDot] = (in.wrench.torque_Nm[1] + in.torque_Nm[1]) / iy +
                  (ir * pd * om + pd * sd * (iz - ix)) / iy;  // (5)
  ds[kPsiDot] =
      (in.wrench.torque_Nm[2] + in.torque_Nm[2]) / iz + (pd * td * (ix - iy)) / iz;  // (6)
}

}  // namespace qc
