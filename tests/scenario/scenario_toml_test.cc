// SPDX-License-Identifier: MIT
#include "quadcert/scenario/scenario_toml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "quadcert/core/data_dir.h"

namespace qc {

/// GoogleTest prints a Scenario as its TOML, not as its bytes (found by ADL in namespace qc).
void PrintTo(const Scenario& scenario, std::ostream* os) {
  *os << "\n" << scenario_to_toml(scenario);
}

namespace {

/// The message of the ScenarioError (or other InvalidInput) that `f` throws; "" if none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

std::string parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { parse_scenario(text, "t.toml", overrides); });
}

std::string override_error(const std::string& text) {
  return error_of([&] { parse_scenario("", "t.toml", {text}); });
}

/// A valid scenario in which every field differs from Scenario{} and most doubles need all 17
/// significant digits (1/3, 0.1 + 0.2, ...), so that the round trip tests full precision.
Scenario every_field_changed() {
  const double third = 1.0 / 3.0;      // 0.33333333333333331 (17 digits)
  const double tenth_sum = 0.1 + 0.2;  // 0.30000000000000004, not 0.3
  Scenario s;
  s.name = "changed \"quoted\" \\ name";
  s.description = "line one\nline two\ttab, unicode: \u03c6\u0307, control: \x01";
  s.duration_s = 12.0 + third;
  s.sample_period_s = 1e-3 * tenth_sum;
  s.target_angle_form = TargetAngleForm::kPrinted;
  s.controller = AttitudeControllerKind::kPid;
  s.vehicle.mass_kg = 0.5 + third;
  s.vehicle.gravity_m_s2 = 9.80665;
  s.vehicle.inertia_kg_m2 = {1e-3 * third, 2e-3 * tenth_sum, 3e-3 * third};
  s.vehicle.rotor_inertia_kg_m2 = 0.0;  // allowed: I_R >= 0
  s.vehicle.rotors.arm_length_m = 0.2 + third;
  s.vehicle.rotors.thrust_coeff_N_s2 = 1.1e-6 * third;
  s.vehicle.rotors.drag_coeff_N_m_s2 = 3.3e-8 * tenth_sum;
  s.vehicle.rotors.max_speed_rad_s = 1234.5 + third;
  for (int i = 0; i < 3; ++i) {
    const double d = static_cast<double>(i + 1);
    s.position.axis[i] = {6.0 + d * third, 0.7 + d * third, 2.0 + d * third, 8.0 + d * third};
    auto& a = s.adrc[i];
    a.eso = {1e3 + d * third, 2e4 + d * third, 400.0 + d * third, 0.3 * d, 0.02 * d * third};
    a.nlsef = {10.0 + d * third, 0.2 * d, 0.03 * d * third};
    a.outer = {2.0 + d * third, 0.05 * d * third};
    auto& p = s.pid[i];
    p.angle = {3.0 + d * third, 0.07 * d * third};
    p.rate_kp = 0.1 * d * third;
    p.rate_ki = 0.2 * d * third;
    p.rate_kd = 0.3 * d * third;
  }
  s.reference = {1.0 + third,
                 2.0 + third,
                 -3.0 - third,
                 4.0 + third,
                 6.0 + third,
                 0.3 + third,
                 YawMode::kTangentPrinted,
                 -third};
  s.initial.position_m = {third, -tenth_sum, 1e-300};
  s.initial.velocity_m_s = {0.5, 1e300, -third};
  s.initial.angle_rad = {0.1, -0.2, tenth_sum};
  s.initial.rate_rad_s = {-1.5, third, 2.5};
  s.integrator = {IntegratorMethod::kDopri5, 7, 1e-11 * third, 1e-7 * tenth_sum};
  auto& f = s.disturbance.force;
  f.constant_N = {0.1, 0.2, -third};
  f.sine_amplitude_N = {third, 0.0, 1.0};
  f.sine_frequency_hz = 2.0 + third;
  f.sine_phase_rad = -third;
  f.gust_amplitude_N = {0.0, 1.5, third};
  f.gust_start_s = 5.0 + third;
  f.gust_duration_s = 0.5 + third;
  f.turbulence_intensity_N = {third, tenth_sum, 0.1};
  f.turbulence_correlation_time_s = 3.0 + third;
  auto& t = s.disturbance.torque;
  t.constant_Nm = {1e-3, -2e-3, third * 1e-3};
  t.sine_amplitude_Nm = {third * 1e-3, 0.0, 1e-4};
  t.sine_frequency_hz = 0.5 + third;
  s.disturbance.noise.angle_std_rad = {1e-3 * third, 0.0, 2e-3};
  s.disturbance.noise.rate_std_rad_s = {0.0, 1e-2 * third, 3e-2};
  s.disturbance.mismatch.mass_scale = 1.0 + third;
  s.disturbance.mismatch.inertia_scale = {0.9, 1.0 + third, 1.1};
  s.disturbance.seed = std::numeric_limits<std::int64_t>::max();  // the largest TOML integer
  s.bounds = {10.0 + third, 50.0 + third, 60.0 + third, 900.0 + third, 9000.0 + third, 9.0 + third};
  s.output.decimation = 3;
  return s;
}

// ------------------------------------------------------------------------------------------
// Round trip: parse_scenario(scenario_to_toml(s)) == s, exactly.
// ------------------------------------------------------------------------------------------

TEST(ScenarioTomlTest, DefaultScenarioRoundTripsExactly) {
  const Scenario s{};
  EXPECT_EQ(parse_scenario(scenario_to_toml(s), "default.toml"), s) << scenario_to_toml(s);
}

TEST(ScenarioTomlTest, ScenarioWithEveryFieldChangedRoundTripsExactly) {
  const Scenario s = every_field_changed();
  // GIVEN a scenario whose every part differs from the default (else a key that the writer or
  // the reader forgets would round-trip by accident, through the default value).
  const Scenario d{};
  ASSERT_NE(s.name, d.name);
  ASSERT_NE(s.description, d.description);
  ASSERT_NE(s.duration_s, d.duration_s);
  ASSERT_NE(s.sample_period_s, d.sample_period_s);
  ASSERT_NE(s.target_angle_form, d.target_angle_form);
  ASSERT_NE(s.controller, d.controller);
  ASSERT_NE(s.vehicle.mass_kg, d.vehicle.mass_kg);
  ASSERT_NE(s.vehicle.gravity_m_s2, d.vehicle.gravity_m_s2);
  ASSERT_NE(s.vehicle.rotor_inertia_kg_m2, d.vehicle.rotor_inertia_kg_m2);
  ASSERT_NE(s.vehicle.rotors.arm_length_m, d.vehicle.rotors.arm_length_m);
  ASSERT_NE(s.vehicle.rotors.thrust_coeff_N_s2, d.vehicle.rotors.thrust_coeff_N_s2);
  ASSERT_NE(s.vehicle.rotors.drag_coeff_N_m_s2, d.vehicle.rotors.drag_coeff_N_m_s2);
  ASSERT_NE(s.vehicle.rotors.max_speed_rad_s, d.vehicle.rotors.max_speed_rad_s);
  for (int i = 0; i < 3; ++i) {
    ASSERT_NE(s.vehicle.inertia_kg_m2[i], d.vehicle.inertia_kg_m2[i]);
    const auto &p = s.position.axis[i], &pd = d.position.axis[i];
    ASSERT_TRUE(p.m != pd.m && p.n != pd.n && p.k != pd.k && p.l != pd.l) << i;
    const auto &a = s.adrc[i], &ad = d.adrc[i];
    ASSERT_TRUE(a.eso.beta1 != ad.eso.beta1 && a.eso.beta2 != ad.eso.beta2 &&
                a.eso.b0 != ad.eso.b0 && a.eso.alpha != ad.eso.alpha &&
                a.eso.delta1 != ad.eso.delta1 && a.nlsef.alpha1 != ad.nlsef.alpha1 &&
                a.nlsef.sigma1 != ad.nlsef.sigma1 && a.nlsef.delta2 != ad.nlsef.delta2 &&
                a.outer.kp != ad.outer.kp && a.outer.td != ad.outer.td)
        << i;
    const auto &q = s.pid[i], &qd = d.pid[i];
    ASSERT_TRUE(q.angle.kp != qd.angle.kp && q.angle.td != qd.angle.td && q.rate_kp != qd.rate_kp &&
                q.rate_ki != qd.rate_ki && q.rate_kd != qd.rate_kd)
        << i;
    ASSERT_NE(s.initial.position_m[i], d.initial.position_m[i]);
    ASSERT_NE(s.initial.velocity_m_s[i], d.initial.velocity_m_s[i]);
    ASSERT_NE(s.initial.angle_rad[i], d.initial.angle_rad[i]);
    ASSERT_NE(s.initial.rate_rad_s[i], d.initial.rate_rad_s[i]);
  }
  const auto &r = s.reference, &rd = d.reference;
  ASSERT_TRUE(r.x_center_m != rd.x_center_m && r.x_amplitude_m != rd.x_amplitude_m &&
              r.y_center_m != rd.y_center_m && r.y_amplitude_m != rd.y_amplitude_m &&
              r.z_m != rd.z_m && r.angular_rate_rad_s != rd.angular_rate_rad_s &&
              r.yaw_mode != rd.yaw_mode && r.yaw_rad != rd.yaw_rad);
  ASSERT_TRUE(s.integrator.method != d.integrator.method &&
              s.integrator.substeps != d.integrator.substeps &&
              s.integrator.abs_tol != d.integrator.abs_tol &&
              s.integrator.rel_tol != d.integrator.rel_tol);
  const auto &f = s.disturbance.force, &fd = d.disturbance.force;
  ASSERT_TRUE(f.constant_N != fd.constant_N && f.sine_amplitude_N != fd.sine_amplitude_N &&
              f.sine_frequency_hz != fd.sine_frequency_hz &&
              f.sine_phase_rad != fd.sine_phase_rad && f.gust_amplitude_N != fd.gust_amplitude_N &&
              f.gust_start_s != fd.gust_start_s && f.gust_duration_s != fd.gust_duration_s &&
              f.turbulence_intensity_N != fd.turbulence_intensity_N &&
              f.turbulence_correlation_time_s != fd.turbulence_correlation_time_s);
  const auto &t = s.disturbance.torque, &td = d.disturbance.torque;
  ASSERT_TRUE(t.constant_Nm != td.constant_Nm && t.sine_amplitude_Nm != td.sine_amplitude_Nm &&
              t.sine_frequency_hz != td.sine_frequency_hz);
  ASSERT_NE(s.disturbance.noise.angle_std_rad, d.disturbance.noise.angle_std_rad);
  ASSERT_NE(s.disturbance.noise.rate_std_rad_s, d.disturbance.noise.rate_std_rad_s);
  ASSERT_NE(s.disturbance.mismatch.mass_scale, d.disturbance.mismatch.mass_scale);
  ASSERT_NE(s.disturbance.mismatch.inertia_scale, d.disturbance.mismatch.inertia_scale);
  ASSERT_NE(s.disturbance.seed, d.disturbance.seed);
  ASSERT_TRUE(s.bounds.max_position_error_m != d.bounds.max_position_error_m &&
              s.bounds.max_rate_rad_s != d.bounds.max_rate_rad_s &&
              s.bounds.max_tilt_deg != d.bounds.max_tilt_deg &&
              s.bounds.max_observer_rate_rad_s != d.bounds.max_observer_rate_rad_s &&
              s.bounds.max_observer_disturbance_rad_s2 !=
                  d.bounds.max_observer_disturbance_rad_s2 &&
              s.bounds.max_torque_command_Nm != d.bounds.max_torque_command_Nm);
  ASSERT_NE(s.output.decimation, d.output.decimation);
  ASSERT_NO_THROW(s.validate());
  // WHEN it is written and read back THEN every field is reproduced bit for bit.
  const std::string text = scenario_to_toml(s);
  EXPECT_EQ(parse_scenario(text, "changed.toml"), s) << text;
}

TEST(ScenarioTomlTest, WriterRejectsASeedThatNoTomlIntegerHolds) {
  Scenario s;
  s.disturbance.seed = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) + 1;
  EXPECT_THROW(scenario_to_toml(s), InvalidInput);
}

// ------------------------------------------------------------------------------------------
// Keys map onto their fields.
// ------------------------------------------------------------------------------------------

TEST(ScenarioTomlTest, EmptyFileIsTheDefaultScenario) {
  EXPECT_EQ(parse_scenario("", "empty.toml"), Scenario{});
  EXPECT_EQ(parse_scenario("# only a comment\n[vehicle]\n", "empty.toml"), Scenario{});
}

TEST(ScenarioTomlTest, KeysSetTheirOwnFields) {
  // Distinct values per key, so that two keys swapped in the schema would show.
  const Scenario s = parse_scenario(
      "[vehicle]\ninertia_x_kg_m2 = 1e-3\ninertia_y_kg_m2 = 2e-3\ninertia_z_kg_m2 = 3e-3\n"
      "[position.y]\nm = 1.0\nn = 2.0\nk = 3.0\nl = 4.0\n"
      "[attitude.pitch]\nbeta1 = 11.0\nbeta2 = 12.0\nb0 = 13.0\nalpha1 = 14.0\nkp = 15.0\n"
      "td = 0.16\neso_alpha = 0.17\ndelta1 = 0.18\nsigma1 = 0.19\ndelta2 = 0.2\n"
      "[pid.yaw]\nangle_kp = 21.0\nangle_td = 22.0\nrate_kp = 23.0\nrate_ki = 24.0\n"
      "rate_kd = 25.0\n"
      "[reference]\nx_center_m = 31.0\nx_amplitude_m = 32.0\ny_center_m = 33.0\n"
      "y_amplitude_m = 34.0\nz_m = 35.0\nangular_rate_rad_s = 36.0\nyaw_rad = 37.0\n"
      "[disturbance.force]\nsine_frequency_hz = 41.0\ngust_start_s = 42.0\n"
      "gust_duration_s = 43.0\n",
      "t.toml");
  EXPECT_EQ(s.vehicle.inertia_kg_m2, (std::array<double, 3>{1e-3, 2e-3, 3e-3}));
  EXPECT_EQ(s.position.axis[1], (PositionAxisGains{1.0, 2.0, 3.0, 4.0}));
  EXPECT_EQ(s.position.axis[0], Scenario{}.position.axis[0]);
  const auto& a = s.adrc[kPitch];
  EXPECT_EQ(a.eso, (EsoGains{11.0, 12.0, 13.0, 0.17, 0.18}));
  EXPECT_EQ(a.nlsef, (NlsefGains{14.0, 0.19, 0.2}));
  EXPECT_EQ(a.outer, (OuterLoopGains{15.0, 0.16}));
  EXPECT_EQ(s.adrc[kRoll], Scenario{}.adrc[kRoll]);
  EXPECT_EQ(s.pid[kYaw], (PidAxisParams{{21.0, 22.0}, 23.0, 24.0, 25.0}));
  EXPECT_EQ(s.reference.x_center_m, 31.0);
  EXPECT_EQ(s.reference.x_amplitude_m, 32.0);
  EXPECT_EQ(s.reference.y_center_m, 33.0);
  EXPECT_EQ(s.reference.y_amplitude_m, 34.0);
  EXPECT_EQ(s.reference.z_m, 35.0);
  EXPECT_EQ(s.reference.angular_rate_rad_s, 36.0);
  EXPECT_EQ(s.reference.yaw_rad, 37.0);
  EXPECT_EQ(s.disturbance.force.sine_frequency_hz, 41.0);
  EXPECT_EQ(s.disturbance.force.gust_start_s, 42.0);
  EXPECT_EQ(s.disturbance.force.gust_duration_s, 43.0);
}

TEST(ScenarioTomlTest, IntegerIsAcceptedWhereAFloatIsExpected) {
  const Scenario s =
      parse_scenario("[vehicle]\nmass_kg = 2\n[initial]\nposition_m = [1, 2.5, 3]", "t.toml");
  EXPECT_EQ(s.vehicle.mass_kg, 2.0);
  EXPECT_EQ(s.initial.position_m, (std::array<double, 3>{1.0, 2.5, 3.0}));
}

TEST(ScenarioTomlTest, InlineTablesAndDottedKeysAreTheSameKeys) {
  const Scenario s =
      parse_scenario("attitude.roll.alpha1 = 20\nposition = { z = { k = 3.5 } }\n", "t.toml");
  EXPECT_EQ(s.adrc[kRoll].nlsef.alpha1, 20.0);
  EXPECT_EQ(s.position.axis[2].k, 3.5);
}

TEST(ScenarioTomlTest, BaseSelectsTheBuiltInTheFileStartsFrom) {
  EXPECT_EQ(parse_scenario("[scenario]\nbase = \"paper-experiment\"\n", "t.toml"),
            paper_experiment_scenario());
  EXPECT_EQ(parse_scenario("[scenario]\nbase = \"paper-sim\"\n", "t.toml"), paper_sim_scenario());
  Scenario expected = paper_experiment_scenario();
  expected.controller = AttitudeControllerKind::kPid;
  EXPECT_EQ(
      parse_scenario("[scenario]\ncontroller = \"pid\"\nbase = \"paper-experiment\"\n", "t.toml"),
      expected);
  const std::string e = parse_error("[scenario]\nbase = \"paper-foo\"\n");
  EXPECT_NE(e.find("t.toml:2:8: scenario.base = \"paper-foo\": must be one of"), std::string::npos)
      << e;
  EXPECT_NE(parse_error("[scenario]\nbase = 1\n").find("scenario.base: expected a string"),
            std::string::npos);
}

// ------------------------------------------------------------------------------------------
// Rejected files: unknown keys, malformed TOML, wrong types.
// ------------------------------------------------------------------------------------------

TEST(ScenarioTomlTest, UnknownTopLevelKeyIsRejectedWithLineAndColumn) {
  // "foo" is on line 3, column 1 (lines and columns count from 1).
  const std::string e = parse_error("# comment\n\nfoo = 1\n");
  EXPECT_NE(e.find("t.toml:3:1: unknown key 'foo' (known tables: scenario, vehicle"),
            std::string::npos)
      << e;
}

TEST(ScenarioTomlTest, UnknownTableIsRejectedWithLineAndColumn) {
  // "[vehical]": the key starts after the bracket, line 2 column 2.
  const std::string e = parse_error("[scenario]\n[vehical]\nmass_kg = 1\n");
  EXPECT_NE(e.find("t.toml:2:2: unknown key 'vehical'"), std::string::npos) << e;
}

TEST(ScenarioTomlTest, UnknownNestedKeyIsRejectedWithLineColumnAndKnownKeys) {
  // beta3 is on line 4, indented by two spaces: column 3.
  const std::string e = parse_error("[attitude.roll]\nbeta1 = 1e3\n\n  beta3 = 1\n");
  EXPECT_NE(e.find("t.toml:4:3: unknown key 'attitude.roll.beta3' (known keys of "
                   "[attitude.roll]: beta1, beta2, b0, eso_alpha, delta1, alpha1, sigma1, "
                   "delta2, kp, td)"),
            std::string::npos)
      << e;
}

TEST(ScenarioTomlTest, UnknownAxisTableIsRejected) {
  const std::string e = parse_error("[attitude.rol]\nbeta1 = 1\n");
  EXPECT_NE(e.find("unknown key 'attitude.rol' (known keys of [attitude]: roll, pitch, yaw)"),
            std::string::npos)
      << e;
}

TEST(ScenarioTomlTest, MalformedTomlIsRejectedWithLineAndColumn) {
  // Line 3 has a second '=' where a value must start: column 14 ("duration_s = " is 13 chars).
  const std::string e = parse_error("[scenario]\nname = \"x\"\nduration_s = = 3\n");
  EXPECT_NE(e.find("t.toml:3:14: malformed TOML"), std::string::npos) << e;
  const std::string unclosed = parse_error("[vehicle\nmass_kg = 1\n");
  EXPECT_NE(unclosed.find("t.toml:1:"), std::string::npos) << unclosed;
  EXPECT_NE(unclosed.find("malformed TOML"), std::string::npos) << unclosed;
}

TEST(ScenarioTomlTest, DuplicateKeyIsMalformed) {
  const std::string e = parse_error("[vehicle]\nmass_kg = 1\nmass_kg = 2\n");
  EXPECT_NE(e.find("t.toml:3:"), std::string::npos) << e;
}

TEST(ScenarioTomlTest, StringWhereANumberIsExpectedIsRejected) {
  const std::string e = parse_error("[vehicle]\nmass_kg = \"heavy\"\n");
  EXPECT_NE(e.find("t.toml:2:1: vehicle.mass_kg: expected a number, got a string"),
            std::string::npos)
      << e;
}

TEST(ScenarioTomlTest, FloatWhereAnIntegerIsExpectedIsRejected) {
  const std::string e = parse_error("[integrator]\nsubsteps = 2.0\n");
  EXPECT_NE(e.find("t.toml:2:1: integrator.substeps: expected an integer, got a floating-point"),
            std::string::npos)
      << e;
  EXPECT_NE(parse_error("[output]\ndecimation = 1e1\n").find("output.decimation: expected"),
            std::string::npos);
}

TEST(ScenarioTomlTest, IntegerOutOfRangeIsRejected) {
  EXPECT_NE(parse_error("[integrator]\nsubsteps = 4294967296\n").find("32-bit"), std::string::npos);
  const std::string e = parse_error("[disturbance]\nseed = -1\n");
  EXPECT_NE(e.find("t.toml:2:1: disturbance.seed = -1: must be an integer >= 0"), std::string::npos)
      << e;
}

TEST(ScenarioTomlTest, ArrayOfWrongLengthIsRejected) {
  const std::string e = parse_error("[initial]\nposition_m = [1.0, 2.0]\n");
  EXPECT_NE(e.find("t.toml:2:1: initial.position_m: expected an array of 3 numbers, got an "
                   "array of 2"),
            std::string::npos)
      << e;
  EXPECT_NE(parse_error("[initial]\nposition_m = 1.0\n").find("expected an array of 3 numbers"),
            std::string::npos);
}

TEST(ScenarioTomlTest, ArrayWithANonNumberIsRejectedAtTheElement) {
  // The second element "b" starts at column 20 of "position_m = [1.0, \"b\", 3]".
  const std::string e = parse_error("[initial]\nposition_m = [1.0, \"b\", 3]\n");
  EXPECT_NE(e.find("t.toml:2:20: initial.position_m[1]: expected a number, got a string"),
            std::string::npos)
      << e;
}

TEST(ScenarioTomlTest, NumberWhereAStringIsExpectedIsRejected) {
  EXPECT_NE(
      parse_error("[scenario]\ncontroller = 1\n").find("scenario.controller: expected a string"),
      std::string::npos);
  EXPECT_NE(parse_error("[scenario]\nname = true\n")
                .find("scenario.name: expected a string, got a boolean"),
            std::string::npos);
}

TEST(ScenarioTomlTest, ValueWhereATableIsExpectedAndTableWhereAValueIsExpectedAreRejected) {
  EXPECT_NE(parse_error("vehicle = 3\n").find("t.toml:1:1: vehicle: expected a table"),
            std::string::npos);
  EXPECT_NE(
      parse_error("[vehicle.mass_kg]\n").find("vehicle.mass_kg: expected a number, got a table"),
      std::string::npos);
}

TEST(ScenarioTomlTest, UnknownEnumValueIsRejectedWithTheAllowedValues) {
  const std::string e = parse_error("[reference]\nyaw_mode = \"sideways\"\n");
  EXPECT_NE(e.find("t.toml:2:1: reference.yaw_mode = \"sideways\": must be one of \"tangent\", "
                   "\"tangent-printed\", \"constant\""),
            std::string::npos)
      << e;
  EXPECT_NE(parse_error("[scenario]\ncontroller = \"lqr\"\n")
                .find("scenario.controller = \"lqr\": must be one of \"adrc\", \"pid\""),
            std::string::npos);
  EXPECT_NE(parse_error("[scenario]\ntarget_angle_form = \"x\"\n")
                .find("scenario.target_angle_form = \"x\": must be one of"),
            std::string::npos);
  EXPECT_NE(parse_error("[integrator]\nmethod = \"euler\"\n")
                .find("integrator.method = \"euler\": must be one of \"rk4\", \"dopri5\""),
            std::string::npos);
}

// ------------------------------------------------------------------------------------------
// Out-of-range values: Scenario::validate's message, located at the value in the file.
// ------------------------------------------------------------------------------------------

TEST(ScenarioTomlTest, NonPositiveSamplePeriodIsRejectedNamingTheKey) {
  // "sample_period_s = " is 18 characters, so the value starts at column 19.
  const std::string e = parse_error("[scenario]\nsample_period_s = 0.0\n");
  EXPECT_NE(e.find("t.toml:2:19: scenario.sample_period_s = 0: must be in (0, 0.1]"),
            std::string::npos)
      << e;
  EXPECT_NE(parse_error("[scenario]\nsample_period_s = -1e-3\n").find("scenario.sample_period_s"),
            std::string::npos);
}

TEST(ScenarioTomlTest, NegativeMassIsRejectedNamingTheKey) {
  const std::string e = parse_error("[vehicle]\nmass_kg = -0.5\n");
  EXPECT_NE(e.find("t.toml:2:11: vehicle.mass_kg = -0.5: must be finite and > 0"),
            std::string::npos)
      << e;
}

TEST(ScenarioTomlTest, ObserverAndTorqueBoundsAreReadAndRejectedNamingTheKey) {
  const Scenario s = parse_scenario(
      "[bounds]\nmax_observer_rate_rad_s = 500.0\nmax_observer_disturbance_rad_s2 = 2e3\n"
      "max_torque_command_Nm = 3.0\n",
      "t.toml");
  EXPECT_EQ(s.bounds.max_observer_rate_rad_s, 500.0);
  EXPECT_EQ(s.bounds.max_observer_disturbance_rad_s2, 2e3);
  EXPECT_EQ(s.bounds.max_torque_command_Nm, 3.0);
  // "max_observer_rate_rad_s = " is 26 characters, so the value starts at column 27.
  const std::string e = parse_error("[bounds]\nmax_observer_rate_rad_s = 0\n");
  EXPECT_NE(e.find("t.toml:2:27: bounds.max_observer_rate_rad_s = 0: must be finite and > 0"),
            std::string::npos)
      << e;
  EXPECT_NE(parse_error("[bounds]\nmax_torque_command_Nm = inf\n")
                .find("bounds.max_torque_command_Nm = inf"),
            std::string::npos);
  EXPECT_NE(parse_error("[bounds]\nmax_observer_disturbance_rad_s2 = -1\n")
                .find("bounds.max_observer_disturbance_rad_s2 = -1"),
            std::string::npos);
}

TEST(ScenarioTomlTest, NonPositiveGainsAreRejectedNamingTheKey) {
  EXPECT_NE(parse_error("[position.x]\nk = 0\n").find("t.toml:2:5: position.x.k = 0: must be"),
            std::string::npos);
  EXPECT_NE(parse_error("[attitude.roll]\nalpha1 = -15\n")
                .find("t.toml:2:10: attitude.roll.alpha1 = -15: must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(parse_error("[attitude.yaw]\nb0 = 0\n").find("attitude.yaw.b0 = 0"), std::string::npos);
}

TEST(ScenarioTomlTest, NanAndInfinityAreRejectedNamingTheKey) {
  EXPECT_NE(parse_error("[attitude.roll]\nbeta1 = nan\n")
                .find("t.toml:2:9: attitude.roll.beta1 = nan: must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(parse_error("[vehicle]\ngravity_m_s2 = inf\n").find("vehicle.gravity_m_s2 = inf"),
            std::string::npos);
  EXPECT_NE(parse_error("[reference]\nz_m = -inf\n").find("reference.z_m = -inf: must be a finite"),
            std::string::npos);
  // An array element is located at the element: "[1, 2, nan]" has nan at column 21.
  const std::string e = parse_error("[initial]\nposition_m = [1, 2, nan]\n");
  EXPECT_NE(e.find("t.toml:2:21: initial.position_m[2] = nan: must be a finite number"),
            std::string::npos)
      << e;
}

TEST(ScenarioTomlTest, RangeErrorOfAKeyNotInTheFileNamesTheSource) {
  // duration_s = 40 s (default) with T = 1e-7 s is 4e8 samples > 1e8; duration_s is not in
  // the file, so the message is located at the file only.
  const std::string e = parse_error("[scenario]\nsample_period_s = 1e-7\n");
  EXPECT_EQ(e.rfind("t.toml: scenario.duration_s = 40: must be at most 1e+08 sample periods", 0),
            0u)
      << e;
}

// ------------------------------------------------------------------------------------------
// Overrides (--set key=value)
// ------------------------------------------------------------------------------------------

TEST(ScenarioTomlTest, OverrideSetsAScalar) {
  const Scenario s = parse_scenario("", "t.toml", {"attitude.roll.alpha1=20"});
  Scenario expected;
  expected.adrc[kRoll].nlsef.alpha1 = 20.0;
  EXPECT_EQ(s, expected);
  EXPECT_EQ(parse_scenario("", "t.toml", {" integrator.abs_tol = 1e-3 "}).integrator.abs_tol, 1e-3);
}

TEST(ScenarioTomlTest, OverrideSetsAnArrayAndAnElement) {
  Scenario expected;
  expected.initial.position_m = {0.0, -4.0, 5.0};
  EXPECT_EQ(parse_scenario("", "t.toml", {"initial.position_m=[0,-4,5]"}), expected);
  EXPECT_EQ(parse_scenario("", "t.toml", {"initial.position_m[1]=-4"}), expected);
  expected.initial.position_m = {1.0, -4.0, 3.0};
  EXPECT_EQ(
      parse_scenario("[initial]\nposition_m = [1, 2, 3]\n", "t.toml", {"initial.position_m[1]=-4"}),
      expected);
}

TEST(ScenarioTomlTest, OverrideSetsEnumsQuotedOrNot) {
  const Scenario s = parse_scenario(
      "", "t.toml",
      {"reference.yaw_mode=constant", "scenario.controller=\"pid\"", "integrator.method=dopri5",
       "scenario.target_angle_form=printed", "reference.yaw_mode=tangent-printed"});
  EXPECT_EQ(s.reference.yaw_mode, YawMode::kTangentPrinted);  // the later override wins
  EXPECT_EQ(s.controller, AttitudeControllerKind::kPid);
  EXPECT_EQ(s.integrator.method, IntegratorMethod::kDopri5);
  EXPECT_EQ(s.target_angle_form, TargetAngleForm::kPrinted);
  const std::string e = override_error("reference.yaw_mode=sideways");
  EXPECT_NE(e.find("--set reference.yaw_mode=sideways: reference.yaw_mode = \"sideways\": must be "
                   "one of"),
            std::string::npos)
      << e;
}

TEST(ScenarioTomlTest, OverrideOfAStringTakesUnquotedTextAsIs) {
  EXPECT_EQ(parse_scenario("", "t.toml", {"scenario.name=my run 2"}).name, "my run 2");
  EXPECT_EQ(parse_scenario("", "t.toml", {"scenario.name=2024"}).name, "2024");
  EXPECT_EQ(parse_scenario("", "t.toml", {"scenario.name=\"a=b\""}).name, "a=b");
}

TEST(ScenarioTomlTest, OverridesApplyAfterTheFileInOrder) {
  const Scenario s = parse_scenario("[vehicle]\nmass_kg = 1.0\n", "t.toml",
                                    {"vehicle.mass_kg=2", "vehicle.mass_kg=3"});
  EXPECT_EQ(s.vehicle.mass_kg, 3.0);
}

TEST(ScenarioTomlTest, OverrideOfAnUnknownKeyIsRejectedWithTheKnownKeys) {
  const std::string e = override_error("attitude.roll.alpha9=1");
  EXPECT_EQ(e.rfind("--set attitude.roll.alpha9=1: unknown key 'attitude.roll.alpha9' (known keys "
                    "of [attitude.roll]: beta1",
                    0),
            0u)
      << e;
  EXPECT_NE(override_error("nothing.here=1").find("unknown key 'nothing.here' (known tables:"),
            std::string::npos);
  EXPECT_NE(override_error("attitude.roll=1").find("'attitude.roll' is a table"),
            std::string::npos);
}

TEST(ScenarioTomlTest, MalformedOverridesAreRejected) {
  EXPECT_NE(override_error("vehicle.mass_kg").find("expected key=value"), std::string::npos);
  EXPECT_NE(override_error("vehicle.mass_kg=abc")
                .find("--set vehicle.mass_kg=abc: vehicle.mass_kg: cannot read 'abc'"),
            std::string::npos);
  EXPECT_NE(override_error("vehicle.mass_kg=\"1\"").find("expected a number, got a string"),
            std::string::npos);
  EXPECT_NE(override_error("initial.position_m[3]=1").find("index out of range"),
            std::string::npos);
  EXPECT_NE(override_error("initial.position_m[x]=1").find("expected key[index]"),
            std::string::npos);
  EXPECT_NE(override_error("vehicle.mass_kg[0]=1").find("is not an array"), std::string::npos);
  EXPECT_NE(override_error("initial.position_m=[1,2]").find("an array of 3 numbers"),
            std::string::npos);
  EXPECT_NE(override_error("scenario.base=paper-experiment").find("only be set in a scenario file"),
            std::string::npos);
}

TEST(ScenarioTomlTest, OutOfRangeOverrideIsLocatedAtTheOverride) {
  const std::string e = override_error("scenario.sample_period_s=0");
  EXPECT_EQ(e,
            "--set scenario.sample_period_s=0: scenario.sample_period_s = 0: must be in (0, 0.1]");
  EXPECT_NE(override_error("initial.position_m[1]=nan")
                .find("--set initial.position_m[1]=nan: initial.position_m[1] = nan"),
            std::string::npos);
  EXPECT_NE(
      override_error("position.x.k=-inf").find("--set position.x.k=-inf: position.x.k = -inf"),
      std::string::npos);
}

// ------------------------------------------------------------------------------------------
// Scenario files and lookup by name
// ------------------------------------------------------------------------------------------

// A name resolves in the data folder's scenarios/ (core/data_dir.h): in the build tree
// <build>/share/quadcert/scenarios, a symbolic link to the source tree's scenarios/.
TEST(ScenarioFiles, NameResolvesToTheDataFolderScenarios) {
  const auto data = find_data_dir();
  ASSERT_TRUE(data.has_value());
  EXPECT_EQ(resolve_scenario_path("paper-sim"), (*data / "scenarios" / "paper-sim.toml").string());
  EXPECT_EQ(std::filesystem::canonical(resolve_scenario_path("paper-sim")),
            std::filesystem::canonical(std::string(QUADCERT_SCENARIO_DIR) + "/paper-sim.toml"));
  const std::string path = std::string(QUADCERT_SCENARIO_DIR) + "/paper-sim.toml";
  EXPECT_EQ(resolve_scenario_path(path), path);
}

TEST(ScenarioFiles, PaperSimEqualsBuiltIn) {
  const Scenario builtin = paper_sim_scenario();
  EXPECT_EQ(load_scenario("paper-sim"), builtin)
      << "scenarios/paper-sim.toml differs from paper_sim_scenario() (printed second)";
  EXPECT_EQ(load_scenario(std::string(QUADCERT_SCENARIO_DIR) + "/paper-sim.toml"), builtin);
}

TEST(ScenarioFiles, PaperExperimentEqualsBuiltIn) {
  const Scenario builtin = paper_experiment_scenario();
  EXPECT_EQ(load_scenario("paper-experiment"), builtin)
      << "scenarios/paper-experiment.toml differs from paper_experiment_scenario() (printed "
         "second)";
}

TEST(ScenarioFiles, LoadAppliesOverrides) {
  const Scenario s = load_scenario("paper-experiment", {"scenario.controller=pid"});
  Scenario expected = paper_experiment_scenario();
  expected.controller = AttitudeControllerKind::kPid;
  EXPECT_EQ(s, expected);
}

TEST(ScenarioFiles, UnknownNameListsTheAvailableScenarios) {
  const std::string e = error_of([] { load_scenario("no-such-scenario"); });
  EXPECT_NE(e.find("no-such-scenario"), std::string::npos) << e;
  EXPECT_NE(e.find("available: "), std::string::npos) << e;
  EXPECT_NE(e.find("paper-experiment"), std::string::npos) << e;
  EXPECT_NE(e.find("paper-sim"), std::string::npos) << e;
}

TEST(ScenarioFiles, MissingFileIsRejectedNamingThePath) {
  const std::string e = error_of([] { load_scenario("/nonexistent/dir/x.toml"); });
  EXPECT_NE(e.find("/nonexistent/dir/x.toml"), std::string::npos) << e;
  EXPECT_THROW(load_scenario("nothing.toml"), ScenarioError);
}

// fuzz/ (falsify_problem, in CI) found a scenario name longer than the file system's NAME_MAX
// escaping as std::filesystem::filesystem_error; such a name, as a path or as a name looked up
// in scenarios/, is a scenario that is not found.
TEST(ScenarioFiles, NameTheFileSystemRefusesIsNotFoundNotAFilesystemError) {
  const std::string long_component(300, 's');  // NAME_MAX is 255 on Linux file systems
  for (const std::string& name : {"scenarios/" + long_component + ".toml", long_component,
                                  std::string("/etc/passwd/under-a-file.toml")}) {
    try {
      load_scenario(name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("not found") != std::string::npos ||
                  what.find("unknown scenario") != std::string::npos)
          << what;
    }
  }
}

}  // namespace
}  // namespace qc

namespace qc {
namespace {

// Every scenario shipped in scenarios/ loads, validates and round-trips.
TEST(ScenarioFiles, EveryShippedScenarioLoadsAndRoundTrips) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(QUADCERT_SCENARIO_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    const Scenario s = load_scenario(entry.path().string());
    EXPECT_EQ(parse_scenario(scenario_to_toml(s), "round-trip"), s) << entry.path();
  }
  EXPECT_GE(count, 3);
}

// Inputs on which fuzz/ found bugs of toml++ 3.3.0 (Debian 12's), seen only with the parser
// compiled in and sanitized (QC_FUZZ_TOML_HEADER_ONLY=ON): a bare "γ" (U+03B3) reaches
// TOML_UNREACHABLE in is_non_ascii_horizontal_whitespace (toml++ issue #295), and "[" followed
// by a newline fails parse_key's assertion. Debian's library rejects both as malformed TOML,
// which is what the reader must keep doing.
TEST(ScenarioTomlTest, FuzzRegressionsInputsThatHitToml330BugsAreMalformedToml) {
  for (const char* name :
       {"scenario/toml-unreachable-u03b3.toml", "gain_region_config/toml-parse-key-assert.toml"}) {
    const std::string path =
        std::string(QUADCERT_SOURCE_DIR) + "/tests/data/fuzz-regressions/" + name;
    try {
      load_scenario(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("malformed TOML"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace qc
