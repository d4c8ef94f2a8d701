// SPDX-License-Identifier: MIT
#include "quadcert/scenario/scenario.h"

#include <gtest/gtest.h>

#include <cctype>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "quadcert/core/error.h"

namespace qc {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ScenarioTest, BuiltInScenariosAreValid) {
  EXPECT_NO_THROW(Scenario{}.validate());
  EXPECT_NO_THROW(paper_sim_scenario().validate());
  EXPECT_NO_THROW(paper_experiment_scenario().validate());
}

TEST(ScenarioTest, PaperSimIsTheDefaultScenario) { EXPECT_EQ(paper_sim_scenario(), Scenario{}); }

TEST(ScenarioTest, PaperExperimentIsTheSection52SetUpWithItsName) {
  // The values of §5.2 are tested on sim's paper_experiment_setup (tests/sim/closed_loop_test.cc).
  const Scenario s = paper_experiment_scenario();
  EXPECT_EQ(static_cast<const ClosedLoopSetup&>(s), paper_experiment_setup());
  EXPECT_EQ(s.name, "paper-experiment");
  EXPECT_EQ(static_cast<const ClosedLoopSetup&>(paper_sim_scenario()), paper_sim_setup());
}

/// One class of bad value: how to make it, and the key the message must name.
struct BadValue {
  std::string what;
  std::function<void(Scenario&)> make_bad;
  std::string key;
};

class ScenarioValidateTest : public ::testing::TestWithParam<BadValue> {};

TEST_P(ScenarioValidateTest, RejectsTheValueNamingItsKey) {
  Scenario s;
  GetParam().make_bad(s);
  try {
    s.validate();
    FAIL() << GetParam().what << ": accepted";
  } catch (const InvalidInput& e) {
    // The message is "<key> = <value>: must be <allowed>".
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(GetParam().key + " = ", 0), 0u) << message;
    EXPECT_NE(message.find(": must be "), std::string::npos) << message;
  }
}

std::vector<BadValue> bad_values() {
  return {
      {"empty name", [](Scenario& s) { s.name.clear(); }, "scenario.name"},
      {"zero duration", [](Scenario& s) { s.duration_s = 0.0; }, "scenario.duration_s"},
      {"NaN duration", [](Scenario& s) { s.duration_s = kNan; }, "scenario.duration_s"},
      {"zero T", [](Scenario& s) { s.sample_period_s = 0.0; }, "scenario.sample_period_s"},
      {"negative T", [](Scenario& s) { s.sample_period_s = -1e-3; }, "scenario.sample_period_s"},
      {"T above 0.1 s", [](Scenario& s) { s.sample_period_s = 0.2; }, "scenario.sample_period_s"},
      {"infinite T", [](Scenario& s) { s.sample_period_s = kInf; }, "scenario.sample_period_s"},
      // 40 s / 1e-7 s = 4e8 samples, above the 1e8 limit.
      {"too many samples", [](Scenario& s) { s.sample_period_s = 1e-7; }, "scenario.duration_s"},
      {"negative mass", [](Scenario& s) { s.vehicle.mass_kg = -0.5; }, "vehicle.mass_kg"},
      {"zero gravity", [](Scenario& s) { s.vehicle.gravity_m_s2 = 0.0; }, "vehicle.gravity_m_s2"},
      {"zero Iy", [](Scenario& s) { s.vehicle.inertia_kg_m2[1] = 0.0; }, "vehicle.inertia_y_kg_m2"},
      {"negative rotor inertia", [](Scenario& s) { s.vehicle.rotor_inertia_kg_m2 = -1e-6; },
       "vehicle.rotor_inertia_kg_m2"},
      {"zero arm", [](Scenario& s) { s.vehicle.rotors.arm_length_m = 0.0; },
       "vehicle.arm_length_m"},
      {"NaN max rotor speed", [](Scenario& s) { s.vehicle.rotors.max_speed_rad_s = kNan; },
       "vehicle.max_rotor_speed_rad_s"},
      {"zero position k", [](Scenario& s) { s.position.axis[0].k = 0.0; }, "position.x.k"},
      {"negative position m", [](Scenario& s) { s.position.axis[2].m = -1.0; }, "position.z.m"},
      {"zero beta1", [](Scenario& s) { s.adrc[kRoll].eso.beta1 = 0.0; }, "attitude.roll.beta1"},
      {"infinite beta2", [](Scenario& s) { s.adrc[kPitch].eso.beta2 = kInf; },
       "attitude.pitch.beta2"},
      {"ESO exponent above 1", [](Scenario& s) { s.adrc[kYaw].eso.alpha = 1.5; },
       "attitude.yaw.eso_alpha"},
      {"negative delta1", [](Scenario& s) { s.adrc[kRoll].eso.delta1 = -0.01; },
       "attitude.roll.delta1"},
      {"negative alpha1", [](Scenario& s) { s.adrc[kRoll].nlsef.alpha1 = -15.0; },
       "attitude.roll.alpha1"},
      {"zero sigma1", [](Scenario& s) { s.adrc[kPitch].nlsef.sigma1 = 0.0; },
       "attitude.pitch.sigma1"},
      {"zero kp", [](Scenario& s) { s.adrc[kYaw].outer.kp = 0.0; }, "attitude.yaw.kp"},
      {"negative td", [](Scenario& s) { s.adrc[kRoll].outer.td = -0.1; }, "attitude.roll.td"},
      {"zero PID rate kp", [](Scenario& s) { s.pid[kRoll].rate_kp = 0.0; }, "pid.roll.rate_kp"},
      {"negative PID ki", [](Scenario& s) { s.pid[kYaw].rate_ki = -1.0; }, "pid.yaw.rate_ki"},
      {"zero PID angle kp", [](Scenario& s) { s.pid[kPitch].angle.kp = 0.0; },
       "pid.pitch.angle_kp"},
      {"NaN reference", [](Scenario& s) { s.reference.z_m = kNan; }, "reference.z_m"},
      {"infinite reference rate", [](Scenario& s) { s.reference.angular_rate_rad_s = kInf; },
       "reference.angular_rate_rad_s"},
      {"infinite initial position", [](Scenario& s) { s.initial.position_m[1] = kInf; },
       "initial.position_m[1]"},
      {"NaN initial rate", [](Scenario& s) { s.initial.rate_rad_s[2] = kNan; },
       "initial.rate_rad_s[2]"},
      {"zero substeps", [](Scenario& s) { s.integrator.substeps = 0; }, "integrator.substeps"},
      {"too many substeps", [](Scenario& s) { s.integrator.substeps = 1001; },
       "integrator.substeps"},
      {"zero abs_tol", [](Scenario& s) { s.integrator.abs_tol = 0.0; }, "integrator.abs_tol"},
      {"NaN force", [](Scenario& s) { s.disturbance.force.constant_N[0] = kNan; },
       "disturbance.force.constant_N[0]"},
      {"zero gust duration", [](Scenario& s) { s.disturbance.force.gust_duration_s = 0.0; },
       "disturbance.force.gust_duration_s"},
      {"negative turbulence",
       [](Scenario& s) { s.disturbance.force.turbulence_intensity_N[2] = -1; },
       "disturbance.force.turbulence_intensity_N[2]"},
      {"negative torque frequency",
       [](Scenario& s) { s.disturbance.torque.sine_frequency_hz = -1; },
       "disturbance.torque.sine_frequency_hz"},
      {"negative noise", [](Scenario& s) { s.disturbance.noise.rate_std_rad_s[1] = -1e-3; },
       "disturbance.noise.rate_std_rad_s[1]"},
      {"zero mass scale", [](Scenario& s) { s.disturbance.mismatch.mass_scale = 0.0; },
       "disturbance.mismatch.mass_scale"},
      {"zero inertia scale", [](Scenario& s) { s.disturbance.mismatch.inertia_scale[0] = 0.0; },
       "disturbance.mismatch.inertia_scale[0]"},
      {"zero position bound", [](Scenario& s) { s.bounds.max_position_error_m = 0.0; },
       "bounds.max_position_error_m"},
      {"tilt bound above 180 deg", [](Scenario& s) { s.bounds.max_tilt_deg = 181.0; },
       "bounds.max_tilt_deg"},
      {"zero observer rate bound", [](Scenario& s) { s.bounds.max_observer_rate_rad_s = 0.0; },
       "bounds.max_observer_rate_rad_s"},
      {"infinite observer disturbance bound",
       [](Scenario& s) {
         s.bounds.max_observer_disturbance_rad_s2 = std::numeric_limits<double>::infinity();
       },
       "bounds.max_observer_disturbance_rad_s2"},
      {"negative torque command bound", [](Scenario& s) { s.bounds.max_torque_command_Nm = -1.0; },
       "bounds.max_torque_command_Nm"},
      {"zero decimation", [](Scenario& s) { s.output.decimation = 0; }, "output.decimation"},
  };
}

INSTANTIATE_TEST_SUITE_P(EachClassOfBadValue, ScenarioValidateTest,
                         ::testing::ValuesIn(bad_values()),
                         [](const ::testing::TestParamInfo<BadValue>& param_info) {
                           std::string name;
                           for (const char c : param_info.param.what) {
                             name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           }
                           return name;
                         });

TEST(ScenarioTest, BoundaryValuesThatAreAllowedAreAccepted) {
  // Closed ends of the documented ranges: T = 0.1 s, fal exponents = 1, δ = 0 (no linear
  // segment), I_R = 0, T_D = 0, PID ki = kd = 0, tilt bound = 180°, 1000 substeps.
  Scenario s;
  s.sample_period_s = 0.1;
  s.adrc[kRoll].eso.alpha = 1.0;
  s.adrc[kRoll].nlsef.sigma1 = 1.0;
  s.adrc[kRoll].eso.delta1 = 0.0;
  s.adrc[kRoll].nlsef.delta2 = 0.0;
  s.adrc[kRoll].outer.td = 0.0;
  s.vehicle.rotor_inertia_kg_m2 = 0.0;
  s.pid[kRoll].rate_ki = 0.0;
  s.pid[kRoll].rate_kd = 0.0;
  s.bounds.max_tilt_deg = 180.0;
  s.integrator.substeps = 1000;
  EXPECT_NO_THROW(s.validate());
}

}  // namespace
}  // namespace qc
