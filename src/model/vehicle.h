// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Physical parameters of the quadrotor. The paper gives none of them; the defaults are the
/// project's, from shared/paper-notes.md §3 ("vehicle", "rotors"). All are scenario keys.

#include <array>
#include <string>

namespace qc {

/// Rotor layout "+" with rotors 1..4; thrust F_i = k_f Ω_i², drag torque k_m Ω_i².
struct RotorParams {
  double arm_length_m = 0.125;        ///< L [m]
  double thrust_coeff_N_s2 = 1.2e-6;  ///< k_f [N·s²]
  double drag_coeff_N_m_s2 = 2.0e-8;  ///< k_m [N·m·s²]
  double max_speed_rad_s = 2000.0;    ///< Ω_max [rad/s]; 0 <= Ω_i <= Ω_max
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const RotorParams&) const = default;
};

/// Rigid-body and rotor parameters of plant (1)-(6).
struct VehicleParams {
  double mass_kg = 0.5;                                         ///< m [kg]
  double gravity_m_s2 = 9.81;                                   ///< g [m/s²]
  std::array<double, 3> inertia_kg_m2{2.0e-3, 2.0e-3, 3.5e-3};  ///< I_x, I_y, I_z [kg·m²]
  double rotor_inertia_kg_m2 = 2.5e-5;                          ///< I_R [kg·m²]
  RotorParams rotors{};

  /// Throws InvalidInput naming the field when a value is out of range. `prefix` is the
  /// scenario key prefix used in the message (for example "vehicle").
  void validate(const std::string& prefix = "vehicle") const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const VehicleParams&) const = default;
};

}  // namespace qc
