// SPDX-License-Identifier: MIT
#include "quadcert/control/user_attitude.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "../../examples/consumer/linear_adrc.h"
#include "quadcert/control/attitude.h"
#include "quadcert/control/rate_step_response.h"
#include "quadcert/core/autodiff.h"
#include "quadcert/core/error.h"
#include "quadcert/core/interval.h"
#include "quadcert/falsify/problem.h"
#include "quadcert/falsify/search.h"
#include "quadcert/sim/closed_loop.h"
#include "quadcert/sim/closed_loop_stepper.h"
#include "quadcert/sim/run_metrics.h"

namespace qc {
namespace {

/// The built-in ADRC (Table 2 or given gains) behind the extension point: a user controller
/// whose every step is the built-in one's, so every run must equal the built-in run bit for bit.
class AdrcThroughTheExtensionPoint final : public UserAttitudeController {
 public:
  AdrcThroughTheExtensionPoint(const std::array<AdrcAxisParams, 3>& p, double T)
      : adrc_(make_adrc_attitude(p, T)) {}
  void reset() override { adrc_.reset(); }
  std::array<AxisCommand, 3> step(const std::array<AxisMeasurement, 3>& m) override {
    return adrc_.step(m);
  }
  std::string name() const override { return "adrc-wrapper"; }
  std::unique_ptr<UserAttitudeController> clone() const override {
    return std::make_unique<AdrcThroughTheExtensionPoint>(*this);
  }
  bool has_observer() const override { return true; }

 private:
  AttitudeController adrc_;
};

UserControllerFactory adrc_wrapper_factory(const std::array<AdrcAxisParams, 3>& p) {
  return {"adrc-wrapper",
          [p](double T) { return std::make_unique<AdrcThroughTheExtensionPoint>(p, T); }};
}

/// No torque at all: the attitude is left to the disturbances.
class ZeroTorque final : public UserAttitudeController {
 public:
  void reset() override {}
  std::array<AxisCommand, 3> step(const std::array<AxisMeasurement, 3>&) override { return {}; }
  std::string name() const override { return "zero-torque"; }
  std::unique_ptr<UserAttitudeController> clone() const override {
    return std::make_unique<ZeroTorque>(*this);
  }
};

void expect_same_records(const SampleRecord& a, const SampleRecord& b) {
  EXPECT_EQ(a.t_s, b.t_s);
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.torque_cmd_Nm, b.torque_cmd_Nm);
  EXPECT_EQ(a.torque_applied_Nm, b.torque_applied_Nm);
  EXPECT_EQ(a.rate_ref_rad_s, b.rate_ref_rad_s);
  EXPECT_EQ(a.z1, b.z1);
  EXPECT_EQ(a.z2, b.z2);
  EXPECT_EQ(a.f_true, b.f_true);
  EXPECT_EQ(a.rotor_speed_rad_s, b.rotor_speed_rad_s);
}

// GIVEN paper-sim (§5.1, 10 s) WHEN the built-in ADRC runs it through the extension point
// THEN every sample, the metrics and the divergence verdict equal the built-in run's bit for
// bit (the same operations on the same numbers in the same order).
TEST(UserAttitudeTest, BuiltInAdrcThroughTheExtensionPointReproducesTheBuiltInRunBitForBit) {
  ClosedLoopSetup builtin = paper_sim_setup();
  builtin.duration_s = 10.0;
  builtin.output.decimation = 1;
  ClosedLoopSetup user = builtin;
  set_user_controller(user, adrc_wrapper_factory(builtin.adrc));
  const SimulationResult a = simulate(builtin);
  const SimulationResult b = simulate(user);
  ASSERT_EQ(a.log.size(), b.log.size());
  ASSERT_EQ(a.log.size(), 10000u);
  for (std::size_t k = 0; k < a.log.size(); ++k) {
    expect_same_records(a.log[k], b.log[k]);
    if (::testing::Test::HasFailure()) FAIL() << "first difference at sample " << k;
  }
  EXPECT_EQ(a.diverged, b.diverged);
  const auto ma = run_metrics(a), mb = run_metrics(b);
  ASSERT_EQ(ma.size(), mb.size());
  for (std::size_t i = 0; i < ma.size(); ++i) {
    if (std::isnan(ma[i].second)) {
      EXPECT_TRUE(std::isnan(mb[i].second)) << ma[i].first;
    } else {
      EXPECT_EQ(ma[i].second, mb[i].second) << ma[i].first;
    }
  }
}

// A diverging run stops at the same sample with the same cause: the ESO bounds are checked on
// a user controller that says it has an observer (T = 2 ms: finding F2, the roll ESO blows up).
TEST(UserAttitudeTest, AnObserverOfAUserControllerIsCheckedAgainstTheBoundsAsTheBuiltInOne) {
  ClosedLoopSetup builtin = paper_experiment_setup();
  builtin.duration_s = 1.0;
  ClosedLoopSetup user = builtin;
  set_user_controller(user, adrc_wrapper_factory(builtin.adrc));
  const SimulationResult a = simulate(builtin);
  const SimulationResult b = simulate(user);
  ASSERT_TRUE(a.diverged);
  EXPECT_EQ(a.divergence.cause, "observer-rate");
  EXPECT_EQ(b.divergence.cause, a.divergence.cause);
  EXPECT_EQ(b.stopped_at_sample, a.stopped_at_sample);
  EXPECT_EQ(b.divergence.value, a.divergence.value);
}

TEST(UserAttitudeTest, ACopyClonesTheControllerWithItsState) {
  UserAttitude a(std::make_unique<example::LinearAdrc>(example::default_linear_adrc_gains(), 1e-3));
  std::array<AxisMeasurement, 3> m{};
  m[0] = {0.1, 0.0, 0.2};
  m[2] = {0.3, 0.0, -0.1};
  a.step(m);
  UserAttitude b = a;  // the same ESO state and previous target as a
  const auto ca = a.step(m), cb = b.step(m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(ca[i].torque_Nm, cb[i].torque_Nm);
    EXPECT_EQ(ca[i].z1, cb[i].z1);
  }
  a.step(m);  // advances a only
  EXPECT_NE(a.step(m)[0].z1, b.step(m)[0].z1);
  EXPECT_EQ(a.name(), "linear-adrc");
  EXPECT_THROW(UserAttitude(nullptr), InvalidInput);
}

TEST(UserAttitudeTest, SetUpsWithoutOrWithAnUnselectedFactoryAreBadInputNamingTheKey) {
  ClosedLoopSetup s = paper_sim_setup();
  s.controller = AttitudeControllerKind::kUser;
  try {
    s.validate();
    FAIL() << "kUser without a factory was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("attitude.controller = \"user\""), std::string::npos);
  }
  ClosedLoopSetup t = paper_sim_setup();
  t.user_controller = example::linear_adrc_factory();  // set but not selected
  EXPECT_THROW(t.validate(), InvalidInput);
  EXPECT_THROW(set_user_controller(t, UserControllerFactory{}), InvalidInput);
  EXPECT_THROW(UserControllerFactory("empty", nullptr), InvalidInput);
  ClosedLoopSetup n = paper_sim_setup();
  set_user_controller(n, UserControllerFactory("null", [](double) {
                        return std::unique_ptr<UserAttitudeController>();
                      }));
  EXPECT_THROW(simulate(n), InvalidInput);
}

TEST(UserAttitudeTest, SetUpsAreEqualWhenTheyShareTheFactoryAndUnequalOtherwise) {
  ClosedLoopSetup a = paper_sim_setup();
  set_user_controller(a, example::linear_adrc_factory());
  const ClosedLoopSetup copy = a;
  EXPECT_TRUE(copy == a);
  ClosedLoopSetup b = paper_sim_setup();
  set_user_controller(b, example::linear_adrc_factory());  // another factory, same code
  EXPECT_FALSE(b == a);
  EXPECT_FALSE(paper_sim_setup() == a);
  EXPECT_TRUE(paper_sim_setup() == ClosedLoopSetup{});
}

// The templated loop on AD and interval scalars has no user controller (a virtual call is not
// written once for every scalar): it refuses the set-up at construction.
TEST(UserAttitudeTest, TheLoopOnOtherScalarsRefusesAUserController) {
  ClosedLoopSetup s = paper_sim_setup();
  set_user_controller(s, example::linear_adrc_factory());
  const PlantState<double> x0 = initial_plant_state(s.initial);
  PlantState<Interval> xi{};
  PlantState<AutoDiff> xa{};
  for (int i = 0; i < kStateSize; ++i) {
    xi[i] = Interval(x0[i]);
    xa[i] = AutoDiff(x0[i]);
  }
  EXPECT_THROW(ClosedLoopStepperOf<Interval>(s, xi), InvalidInput);
  EXPECT_THROW(ClosedLoopStepperOf<AutoDiff>(s, xa), InvalidInput);
  EXPECT_NO_THROW(ClosedLoopStepper{s});
}

// The linear ADRC's rate loop on the exact rate plant I·ω' = u with b0 = 1/I: the observer
// starts at the plant's state (0) and its model is the plant's, so z1 = ω, z2 = 0 at every
// sample and ω[k+1] = ω[k] + T·ω_c·(1 - ω[k]): ω[k] = 1 - (1 - T·ω_c)^k. The first samples at
// or above 10 % and 90 % are k = ceil(ln 0.9 / ln(1 - T·ω_c)) and ceil(ln 0.1 / ...): with
// T·ω_c = 0.025, k = 5 and 91, a rise time of 86 samples, no overshoot.
TEST(UserAttitudeTest, LinearAdrcRateLoopIsTheFirstOrderLoopOfItsControllerBandwidth) {
  example::LinearAdrcAxisGains g;
  g.b0 = 1.0 / 2.0e-3;
  const double T = 1e-3;
  example::LinearAdrcAxis axis(g, T, false);
  RateStepOptions o;
  o.inertia_kg_m2 = 2.0e-3;
  o.sample_period_s = T;
  const RateStepResult r =
      rate_step_response([&axis](double v, double w) { return axis.step_rate(v, w).torque_Nm; }, o);
  const double pole = 1.0 - T * g.controller_bandwidth_rad_s;
  const double k10 = std::ceil(std::log(0.9) / std::log(pole));
  const double k90 = std::ceil(std::log(0.1) / std::log(pole));
  EXPECT_EQ(k90 - k10, 86.0);
  EXPECT_NEAR(r.rise_time_s, (k90 - k10) * T, 1e-12);
  EXPECT_LT(r.overshoot_fraction, 1e-12);
  EXPECT_NEAR(r.final_rate_rad_s, 1.0 - std::pow(pole, 1000.0), 1e-9);
}

// GIVEN paper-sim over 40 s WHEN the linear ADRC replaces the paper's attitude controller
// THEN the run does not diverge and tracks the circle: the position laws and the outer loops
// (24) are the same, and the rate loop (bandwidth 25 rad/s) is as fast as the ADRC's (rise
// 84 ms, attitude.h), so after 10 s its rms position error is within twice the built-in's.
TEST(UserAttitudeTest, LinearAdrcTracksThePaperCircle) {
  ClosedLoopSetup builtin = paper_sim_setup();
  ClosedLoopSetup user = builtin;
  set_user_controller(user, example::linear_adrc_factory());
  const SimulationResult a = simulate(builtin);
  const SimulationResult b = simulate(user);
  ASSERT_FALSE(a.diverged);
  ASSERT_FALSE(b.diverged) << b.diverged_reason;
  EXPECT_LT(b.metrics.rms_position_error_after_10s_m,
            2.0 * a.metrics.rms_position_error_after_10s_m);
  EXPECT_LT(b.metrics.max_tilt_deg, 90.0);
}

FalsifyProblem hover_torque_problem(const ClosedLoopSetup& scenario) {
  FalsifyProblem p;
  p.system = FalsifySystem::kClosedLoop;
  p.objective = FalsifyObjective::kSpec;
  p.closed.scenario = scenario;
  p.closed.scenario.duration_s = 1.0;
  p.closed.scenario.reference.x_amplitude_m = 0.0;
  p.closed.scenario.reference.y_amplitude_m = 0.0;
  p.closed.scenario.reference.yaw_mode = YawMode::kConstant;
  p.closed.scenario.initial.position_m = {p.closed.scenario.reference.x_center_m,
                                          p.closed.scenario.reference.y_center_m,
                                          p.closed.scenario.reference.z_m};
  p.closed.channels = parse_closed_loop_channels("torque.roll");
  p.closed.spec = parse_threshold_spec("max_tilt_deg<=5");
  p.disturbance.bound = 0.01;  // [N·m]: 5 rad/s² of roll acceleration on I = 2e-3 kg·m²
  p.disturbance.pieces = 2;
  p.validate();
  return p;
}

// GIVEN a hover of 1 s and a roll torque disturbance |d| <= 0.01 N·m (roll acceleration up to
// 5 rad/s²) WHEN falsify searches max_tilt_deg <= 5
// THEN without torque (a user controller returning 0) the tilt grows as ½·5·t² rad: any
// d = ±0.01 held for 0.5 s tilts the vehicle by more than 0.6 rad = 36 deg, a counterexample;
// the built-in ADRC through the extension point finds exactly the built-in's result.
TEST(UserAttitudeTest, ClosedLoopFalsifyRunsTheUserControllerAndFindsTheExpectedVerdicts) {
  ClosedLoopSetup zero = paper_sim_setup();
  set_user_controller(zero, {"zero-torque", [](double) { return std::make_unique<ZeroTorque>(); }});
  SearchOptions o;
  o.budget = 16;
  o.threads = 1;
  const FalsifyResult open = run_falsify(hover_torque_problem(zero), {FalsifyMethod::kRandom}, o);
  EXPECT_EQ(open.verdict, Verdict::kFalsified);

  const FalsifyProblem builtin = hover_torque_problem(paper_sim_setup());
  ClosedLoopSetup wrapped = paper_sim_setup();
  set_user_controller(wrapped, adrc_wrapper_factory(wrapped.adrc));
  const FalsifyProblem user = hover_torque_problem(wrapped);
  const FalsifyResult a = run_falsify(builtin, {FalsifyMethod::kRandom}, o);
  const FalsifyResult b = run_falsify(user, {FalsifyMethod::kRandom}, o);
  EXPECT_EQ(a.verdict, Verdict::kUndecided);  // the ADRC holds the tilt below 5 deg
  EXPECT_EQ(b.verdict, a.verdict);
  ASSERT_EQ(a.methods.size(), 1u);
  EXPECT_EQ(b.methods[0].best_value, a.methods[0].best_value);
  EXPECT_EQ(b.methods[0].best_parameters, a.methods[0].best_parameters);
}

}  // namespace
}  // namespace qc
