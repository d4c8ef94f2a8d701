// SPDX-License-Identifier: MIT
#include "quadcert/model/vehicle.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "quadcert/core/error.h"

namespace qc {
namespace {

// The notes' vehicle (shared/paper-notes.md §3, "vehicle", "rotors").
TEST(VehicleTest, DefaultsAreTheNotesVehicle) {
  const VehicleParams v{};
  EXPECT_EQ(v.mass_kg, 0.5);
  EXPECT_EQ(v.gravity_m_s2, 9.81);
  EXPECT_EQ(v.inertia_kg_m2[0], 2.0e-3);
  EXPECT_EQ(v.inertia_kg_m2[1], 2.0e-3);
  EXPECT_EQ(v.inertia_kg_m2[2], 3.5e-3);
  EXPECT_EQ(v.rotor_inertia_kg_m2, 2.5e-5);
  EXPECT_EQ(v.rotors.arm_length_m, 0.125);
  EXPECT_EQ(v.rotors.thrust_coeff_N_s2, 1.2e-6);
  EXPECT_EQ(v.rotors.drag_coeff_N_m_s2, 2.0e-8);
  EXPECT_EQ(v.rotors.max_speed_rad_s, 2000.0);
}

// The notes choose I_x = I_y = 1/b0 with Table 2's b0 = 500: roll and pitch have b0 exact.
TEST(VehicleTest, RollAndPitchInertiaMatchTable2B0) {
  const VehicleParams v{};
  EXPECT_DOUBLE_EQ(1.0 / v.inertia_kg_m2[0], 500.0);
  EXPECT_DOUBLE_EQ(1.0 / v.inertia_kg_m2[1], 500.0);
}

// The four rotors at full speed can lift the vehicle (hover needs F = m·g): 4·k_f·Ω_max² = 19.2 N
// against 4.905 N.
TEST(VehicleTest, DefaultRotorsCanHover) {
  const VehicleParams v{};
  const double max_thrust =
      4.0 * v.rotors.thrust_coeff_N_s2 * v.rotors.max_speed_rad_s * v.rotors.max_speed_rad_s;
  EXPECT_GT(max_thrust, v.mass_kg * v.gravity_m_s2);
}

TEST(VehicleTest, DefaultsAreValid) { EXPECT_NO_THROW(VehicleParams{}.validate()); }

// Every field out of range is rejected with a message naming its key under the prefix.
TEST(VehicleTest, EachInvalidFieldIsRejectedByName) {
  struct Case {
    std::string key;
    std::function<void(VehicleParams&)> spoil;
  };
  const std::vector<Case> cases = {
      {"v.mass_kg", [](VehicleParams& v) { v.mass_kg = 0.0; }},
      {"v.gravity_m_s2", [](VehicleParams& v) { v.gravity_m_s2 = -9.81; }},
      {"v.inertia_x_kg_m2", [](VehicleParams& v) { v.inertia_kg_m2[0] = 0.0; }},
      {"v.inertia_y_kg_m2", [](VehicleParams& v) { v.inertia_kg_m2[1] = -1.0; }},
      {"v.inertia_z_kg_m2", [](VehicleParams& v) { v.inertia_kg_m2[2] = 0.0; }},
      {"v.rotor_inertia_kg_m2", [](VehicleParams& v) { v.rotor_inertia_kg_m2 = -1e-6; }},
      {"v.arm_length_m", [](VehicleParams& v) { v.rotors.arm_length_m = 0.0; }},
      {"v.thrust_coeff_N_s2", [](VehicleParams& v) { v.rotors.thrust_coeff_N_s2 = 0.0; }},
      {"v.drag_coeff_N_m_s2", [](VehicleParams& v) { v.rotors.drag_coeff_N_m_s2 = 0.0; }},
      {"v.max_rotor_speed_rad_s", [](VehicleParams& v) { v.rotors.max_speed_rad_s = 0.0; }},
  };
  for (const auto& c : cases) {
    VehicleParams v{};
    c.spoil(v);
    try {
      v.validate("v");
      ADD_FAILURE() << c.key << " was accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
  }
}

TEST(VehicleTest, NanIsRejected) {
  VehicleParams v{};
  v.mass_kg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(v.validate(), InvalidInput);
}

// A massless rotor (I_R = 0) is allowed: it only removes the gyroscopic terms of (4)-(5).
TEST(VehicleTest, ZeroRotorInertiaIsAllowed) {
  VehicleParams v{};
  v.rotor_inertia_kg_m2 = 0.0;
  EXPECT_NO_THROW(v.validate());
}

TEST(VehicleTest, EqualityIsFieldByField) {
  VehicleParams a{}, b{};
  EXPECT_EQ(a, b);
  b.rotors.max_speed_rad_s = 1999.0;
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace qc
