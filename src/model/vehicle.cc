// SPDX-License-Identifier: MIT
#include "quadcert/model/vehicle.h"

#include "quadcert/core/error.h"

namespace qc {

void VehicleParams::validate(const std::string& prefix) const {
  require_positive(prefix + ".mass_kg", mass_kg);
  require_positive(prefix + ".gravity_m_s2", gravity_m_s2);
  require_positive(prefix + ".inertia_x_kg_m2", inertia_kg_m2[0]);
  require_positive(prefix + ".inertia_y_kg_m2", inertia_kg_m2[1]);
  require_positive(prefix + ".inertia_z_kg_m2", inertia_kg_m2[2]);
  require_non_negative(prefix + ".rotor_inertia_kg_m2", rotor_inertia_kg_m2);
  require_positive(prefix + ".arm_length_m", rotors.arm_length_m);
  require_positive(prefix + ".thrust_coeff_N_s2", rotors.thrust_coeff_N_s2);
  require_positive(prefix + ".drag_coeff_N_m_s2", rotors.drag_coeff_N_m_s2);
  require_positive(prefix + ".max_rotor_speed_rad_s", rotors.max_speed_rad_s);
}

}  // namespace qc
