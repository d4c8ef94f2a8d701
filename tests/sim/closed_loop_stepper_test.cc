// SPDX-License-Identifier: MIT
#include "quadcert/sim/closed_loop_stepper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "quadcert/core/autodiff.h"
#include "quadcert/core/interval.h"

namespace qc {
namespace {

/// paper-sim with every kind of disturbance the simulator has (gust, turbulence, constant and
/// sinusoidal torque, measurement noise, inertia and mass mismatch), so that the double path
/// through DisturbanceModel is exercised in full.
ClosedLoopSetup disturbed_setup(AttitudeControllerKind kind) {
  ClosedLoopSetup s = paper_sim_setup();
  s.controller = kind;
  s.disturbance.seed = 11;
  s.disturbance.force.constant_N = {0.01, -0.02, 0.03};
  s.disturbance.force.sine_amplitude_N = {0.05, 0.02, 0.0};
  s.disturbance.force.sine_frequency_hz = 1.5;
  s.disturbance.force.gust_amplitude_N = {0.3, 0.2, 0.0};
  s.disturbance.force.gust_start_s = 0.5;
  s.disturbance.force.gust_duration_s = 0.5;
  s.disturbance.force.turbulence_intensity_N = {0.1, 0.1, 0.05};
  s.disturbance.force.turbulence_correlation_time_s = 0.5;
  s.disturbance.torque.constant_Nm = {0.004, -0.002, 0.0};
  s.disturbance.torque.sine_amplitude_Nm = {0.002, 0.002, 0.001};
  s.disturbance.torque.sine_frequency_hz = 2.0;
  s.disturbance.noise.angle_std_rad = {0.002, 0.002, 0.002};
  s.disturbance.noise.rate_std_rad_s = {0.01, 0.01, 0.01};
  s.disturbance.mismatch.mass_scale = 1.1;
  s.disturbance.mismatch.inertia_scale = {1.3, 1.2, 1.1};
  return s;
}

// (a) A property of the refactor (simulate() is a driver of the stepper), checked once: on
// double the stepper's samples are simulate()'s, bit for bit, for ADRC and PID, undisturbed and
// with every disturbance, with RK4 (4 substeps) and dopri5.
TEST(ClosedLoopStepperTest, DoubleStepperReproducesSimulateSamplesExactly) {
  std::vector<ClosedLoopSetup> setups;
  for (const auto kind : {AttitudeControllerKind::kAdrc, AttitudeControllerKind::kPid}) {
    ClosedLoopSetup plain = paper_sim_setup();
    plain.controller = kind;
    setups.push_back(plain);
    setups.push_back(disturbed_setup(kind));
  }
  setups[1].integrator.substeps = 4;
  setups[2].integrator.method = IntegratorMethod::kDopri5;
  for (std::size_t n = 0; n < setups.size(); ++n) {
    ClosedLoopSetup& s = setups[n];
    s.duration_s = 1.5;  // through the gust of disturbed_setup
    std::vector<SampleRecord> records;
    SimulationOptions o;
    o.keep_log = false;
    o.observer = [&records](const SampleRecord& r) { records.push_back(r); };
    const SimulationResult result = simulate(s, o);
    ASSERT_FALSE(result.diverged) << n;
    ASSERT_EQ(long(records.size()), sample_count(s)) << n;
    ClosedLoopStepper loop(s);
    for (const SampleRecord& r : records) {
      const ClosedLoopSample q = loop.step();
      ASSERT_EQ(q.t_s, r.t_s) << n;
      ASSERT_EQ(q.state, r.state) << n << " t " << r.t_s;
      ASSERT_EQ(q.measurement.angle_rad, r.measured_angle_rad) << n;
      ASSERT_EQ(q.measurement.rate_rad_s, r.measured_rate_rad_s) << n;
      ASSERT_EQ(q.command.wrench.thrust_N, r.thrust_cmd_N) << n;
      ASSERT_EQ(q.allocation.applied.torque_Nm, r.torque_applied_Nm) << n;
      ASSERT_EQ(q.allocation.speed_rad_s, r.rotor_speed_rad_s) << n;
      ASSERT_EQ(q.load.force_N, r.ext_force_N) << n;
      ASSERT_EQ(q.load.torque_Nm, r.ext_torque_Nm) << n;
      ASSERT_EQ(q.f_true, r.f_true) << n;
      for (int i = 0; i < 3; ++i) ASSERT_EQ(q.command.axis[i].torque_Nm, r.torque_cmd_Nm[i]) << n;
    }
  }
}

// A stepper is a value: a copy taken mid-run continues exactly as the original (what a
// set-valued analysis needs to split a set).
TEST(ClosedLoopStepperTest, ACopyContinuesExactlyAsTheOriginal) {
  ClosedLoopStepper a(disturbed_setup(AttitudeControllerKind::kAdrc));
  for (int k = 0; k < 300; ++k) a.step();
  ClosedLoopStepper b = a;
  for (int k = 0; k < 300; ++k) {
    const ClosedLoopSample sa = a.step();
    const ClosedLoopSample sb = b.step();
    ASSERT_EQ(sa.state, sb.state) << k;
    ASSERT_EQ(sa.measurement.rate_rad_s, sb.measurement.rate_rad_s) << k;
  }
}

TEST(ClosedLoopStepperTest, OutOfOrderCallsAndNonRk4OnIntervalsAreRejected) {
  ClosedLoopStepper loop(paper_sim_setup());
  EXPECT_THROW(loop.finish_sample(), std::invalid_argument);
  loop.begin_sample();
  EXPECT_THROW(loop.begin_sample(), std::invalid_argument);
  ClosedLoopSetup s = paper_sim_setup();
  s.integrator.method = IntegratorMethod::kDopri5;
  PlantState<Interval> x0{};
  EXPECT_THROW(ClosedLoopStepperOf<Interval>(s, x0), std::invalid_argument);
  s = paper_sim_setup();
  s.sample_period_s = -1.0;
  EXPECT_THROW(ClosedLoopStepperOf<Interval>(s, x0), std::invalid_argument);
}

/// `x` on scalar S (point values).
template <class S>
PlantState<S> as_scalar(const PlantState<double>& x) {
  PlantState<S> out{};
  for (int i = 0; i < kStateSize; ++i) out[i] = S(x[i]);
  return out;
}

/// The double run of `setup` from plant state `x0` for `samples` samples: the state after each.
std::vector<PlantState<double>> double_run(ClosedLoopSetup setup, const PlantState<double>& x0,
                                           int samples) {
  for (int i = 0; i < 3; ++i) {
    setup.initial.position_m[i] = x0[kX + i];
    setup.initial.velocity_m_s[i] = x0[kVx + i];
    setup.initial.angle_rad[i] = x0[kPhi + i];
    setup.initial.rate_rad_s[i] = x0[kPhiDot + i];
  }
  ClosedLoopStepper loop(setup);
  std::vector<PlantState<double>> states;
  for (int k = 0; k < samples; ++k) {
    loop.step();
    states.push_back(loop.state());
  }
  return states;
}

// (b) GIVEN paper-sim (ADRC) and its PID variant from a state perturbed off the reference
// (so that every channel of the loop is active: position errors on three axes, a roll rate)
// WHEN the loop runs 300 samples (0.3 s) on AutoDiff with the 12 initial states as variables
// THEN ∂x(t_N)/∂x(0) matches the central finite differences of the double loop, column by
// column.
TEST(ClosedLoopStepperTest, AutoDiffSensitivityToTheInitialStateMatchesFiniteDifferences) {
  constexpr int kSamples = 300;
  // Central differences of a smooth map: truncation O(h²·|x‴|) plus rounding O(eps·|x|/h),
  // the latter amplified by the loop's own sensitivity over the run: with |x| ~ 5 m, h = 1e-6
  // and derivatives of order 1, both are far below 1e-6. The fal breakpoints are not crossed
  // between x0 ± h (a kink changes the slope by the factor α = 1/2, which this would show).
  constexpr double kStep = 1e-6;
  constexpr double kTolerance = 1e-6;  // relative to max(1, |derivative|)
  for (const auto kind : {AttitudeControllerKind::kAdrc, AttitudeControllerKind::kPid}) {
    ClosedLoopSetup s = paper_sim_setup();
    s.controller = kind;
    PlantState<double> x0 = initial_plant_state(s.initial);
    x0[kX] += 0.05;
    x0[kY] -= 0.03;
    x0[kZ] += 0.02;
    x0[kVx] = 0.1;
    x0[kPhiDot] = 0.2;
    PlantState<AutoDiff> xa{};
    for (int i = 0; i < kStateSize; ++i) xa[i] = make_variable(x0[i], kStateSize, i);
    ClosedLoopStepperOf<AutoDiff> loop(s, xa);
    for (int k = 0; k < kSamples; ++k) loop.step();
    const PlantState<AutoDiff>& xn = loop.state();
    for (int j = 0; j < kStateSize; ++j) {
      PlantState<double> plus = x0, minus = x0;
      plus[j] += kStep;
      minus[j] -= kStep;
      const PlantState<double> xp = double_run(s, plus, kSamples).back();
      const PlantState<double> xm = double_run(s, minus, kSamples).back();
      for (int i = 0; i < kStateSize; ++i) {
        const double fd = (xp[i] - xm[i]) / (2.0 * kStep);
        EXPECT_NEAR(xn[i].derivative(j), fd, kTolerance * std::max(1.0, std::abs(fd)))
            << to_string(kind) << ": d x[" << i << "] / d x0[" << j << "]";
      }
    }
    // The values are the double loop's.
    const PlantState<double> xd = double_run(s, x0, kSamples).back();
    for (int i = 0; i < kStateSize; ++i) EXPECT_EQ(xn[i].value(), xd[i]) << i;
  }
}

/// A box of half-width `r` about `x0` on the position, point elsewhere.
PlantState<Interval> position_box(const PlantState<double>& x0, double r) {
  PlantState<Interval> box = as_scalar<Interval>(x0);
  for (int i = 0; i < 3; ++i) box[kX + i] = Interval(x0[kX + i] - r, x0[kX + i] + r);
  return box;
}

// (c) GIVEN paper-sim's initial state with a box of ±1e-6 m on the position, for ADRC and PID
// WHEN the interval loop runs 30 samples at T = 1 ms
// THEN at every sample each state component's interval CONTAINS the double loop's state from
// each of the 8 corners and 40 random points of the box; and the enclosure is informative
// early on: after kEarlySamples samples every width is below kEarlyMaxWidth.
//
// The widths grow by about the dependency factor ~3 per sample derived in
// IntervalEnclosureOfAPointStaysNarrow, so this naive evaluation says little after ~15
// samples (by sample 20 the ADRC enclosure of the roll rate is several rad/s wide and the
// allocation is possibly saturated, which the containment then checks through the clamp's
// hull). A useful reachable set needs a centred form or Taylor models; this test checks only
// that the one loop of equations runs on intervals soundly.
TEST(ClosedLoopStepperTest, IntervalEnclosureContainsDoubleTrajectoriesFromTheBox) {
  constexpr int kSamples = 30, kRandomPoints = 40;
  constexpr double kHalfWidth = 1e-6;  // [m]
  // The box width 2e-6 grown by at most 3 per sample over 5 samples, with a factor 2 for the
  // couplings between the axes: 2e-6·3^5·2 ≈ 1e-3.
  constexpr int kEarlySamples = 5;
  constexpr double kEarlyMaxWidth = 1e-3;
  for (const auto kind : {AttitudeControllerKind::kAdrc, AttitudeControllerKind::kPid}) {
    ClosedLoopSetup s = paper_sim_setup();
    s.controller = kind;
    const PlantState<double> x0 = initial_plant_state(s.initial);
    ClosedLoopStepperOf<Interval> loop(s, position_box(x0, kHalfWidth));
    std::vector<PlantState<Interval>> enclosure;
    for (int k = 0; k < kSamples; ++k) {
      loop.step();
      enclosure.push_back(loop.state());
    }
    for (int i = 0; i < kStateSize; ++i)
      EXPECT_LE(enclosure[kEarlySamples - 1][i].width(), kEarlyMaxWidth) << to_string(kind) << i;
    std::vector<PlantState<double>> starts;
    for (int c = 0; c < 8; ++c) {
      PlantState<double> p = x0;
      for (int i = 0; i < 3; ++i) p[kX + i] += (c >> i & 1) ? kHalfWidth : -kHalfWidth;
      starts.push_back(p);
    }
    std::mt19937_64 rng(2019);
    std::uniform_real_distribution<double> u(-kHalfWidth, kHalfWidth);
    for (int n = 0; n < kRandomPoints; ++n) {
      PlantState<double> p = x0;
      for (int i = 0; i < 3; ++i) p[kX + i] += u(rng);
      starts.push_back(p);
    }
    for (std::size_t n = 0; n < starts.size(); ++n) {
      const auto run = double_run(s, starts[n], kSamples);
      for (int k = 0; k < kSamples; ++k) {
        for (int i = 0; i < kStateSize; ++i) {
          ASSERT_TRUE(enclosure[k][i].contains(run[k][i]))
              << to_string(kind) << " point " << n << " sample " << k << " x[" << i << "] "
              << run[k][i] << " not in [" << enclosure[k][i].lo() << ", " << enclosure[k][i].hi()
              << "]";
        }
      }
    }
  }
}

// (c) GIVEN the same loop from the point box at paper-sim's initial state
// WHEN it runs kSamples samples
// THEN every state interval contains the double run and stays narrow. The width comes only
// from outward rounding (about 1 ulp per operation, ~1e-16 relative) and grows per sample by
// about the interval ESO's dependency factor: z1 + T·(z2 - β1·(z1 - x1) + b0·u) counts z1
// twice (and z2 again through b0·u = α1·fal - z2), so per sample the widths (w1, w2) of
// (z1, z2) map by about [[1 + β1·T, 2T], [T·β2·δ1^(α-1), 1]] = [[2.4, 0.002], [290, 1]] for
// Table 2's roll axis (β1·T = 1.4, T·β2·δ1^(-1/2) = 29·10), whose spectral radius is 2.7 < 3.
// 3^20 ≈ 3.5e9, times a rounding width of ~1e-15 on quantities of order 10, gives ~3e-5: the
// bound below.
TEST(ClosedLoopStepperTest, IntervalEnclosureOfAPointStaysNarrow) {
  constexpr int kSamples = 20;
  constexpr double kMaxWidth = 1e-4;
  const ClosedLoopSetup s = paper_sim_setup();
  const PlantState<double> x0 = initial_plant_state(s.initial);
  ClosedLoopStepperOf<Interval> loop(s, as_scalar<Interval>(x0));
  const auto run = double_run(s, x0, kSamples);
  for (int k = 0; k < kSamples; ++k) {
    loop.step();
    for (int i = 0; i < kStateSize; ++i) {
      ASSERT_TRUE(loop.state()[i].contains(run[k][i])) << k << " " << i;
      EXPECT_LE(loop.state()[i].width(), kMaxWidth) << "sample " << k << " x[" << i << "]";
    }
  }
}

// GIVEN an interval external load: a force box [-F, F] on each axis and a torque box [-M, M]
// on each axis, passed as the stepper's load functor
// WHEN the interval loop runs 20 samples from paper-sim's (point) initial state
// THEN it contains the double loop (the simulator's DisturbanceModel) under every constant
// force and torque at the corners and random points of the box.
TEST(ClosedLoopStepperTest, IntervalLoadFunctorContainsTheDoubleLoopUnderEveryLoadOfTheBox) {
  constexpr int kSamples = 20, kRandomPoints = 20;
  constexpr double kForceN = 0.01, kTorqueNm = 1e-4;
  const ClosedLoopSetup s = paper_sim_setup();
  const PlantState<double> x0 = initial_plant_state(s.initial);
  const ExternalLoadFunction<Interval> load = [](double) {
    ExternalLoadOf<Interval> l;
    for (int i = 0; i < 3; ++i) {
      l.force_N[i] = Interval(-kForceN, kForceN);
      l.torque_Nm[i] = Interval(-kTorqueNm, kTorqueNm);
    }
    return l;
  };
  ClosedLoopStepperOf<Interval> loop(s, as_scalar<Interval>(x0), load);
  std::vector<PlantState<Interval>> enclosure;
  for (int k = 0; k < kSamples; ++k) {
    const auto sample = loop.step();
    EXPECT_TRUE(sample.load.force_N[0].contains(kForceN));
    enclosure.push_back(loop.state());
  }
  std::mt19937_64 rng(52);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 2 + kRandomPoints; ++n) {
    ClosedLoopSetup d = s;
    for (int i = 0; i < 3; ++i) {
      const double a = n < 2 ? (n == 0 ? -1.0 : 1.0) : u(rng), b = n < 2 ? a : u(rng);
      d.disturbance.force.constant_N[i] = a * kForceN;
      d.disturbance.torque.constant_Nm[i] = b * kTorqueNm;
    }
    const auto run = double_run(d, x0, kSamples);
    for (int k = 0; k < kSamples; ++k)
      for (int i = 0; i < kStateSize; ++i)
        ASSERT_TRUE(enclosure[k][i].contains(run[k][i])) << n << " " << k << " " << i;
  }
}

}  // namespace
}  // namespace qc
