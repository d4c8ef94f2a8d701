// SPDX-License-Identifier: MIT
#include "quadcert/control/flight_controller.h"

#include "quadcert/core/error.h"

namespace qc {

void FlightControllerParams::validate() const {
  position.validate();
  require_positive("vehicle.mass_kg", nominal_mass_kg);
  require_positive("vehicle.gravity_m_s2", gravity_m_s2);
}

}  // namespace qc
