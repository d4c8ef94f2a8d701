// SPDX-License-Identifier: MIT
#include "quadcert/certify/inner_loop_invariant_condition.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "quadcert/certify/conditions.h"
#include "quadcert/certify/gain_region.h"
#include "quadcert/certify/region.h"
#include "quadcert/core/error.h"
#include "quadcert/loops/inner_loop_error_map.h"
#include "quadcert/scenario/gain_region_toml.h"
#include "quadcert/scenario/scenario_toml.h"

namespace qc {
namespace {

/// The bound on |f| the presets use (b = 1/I is not exactly b0: the header says why).
constexpr double kFBound = 100.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Every input of the roll condition at the paper-sim scenario and the defaults, with D set,
/// and `over` on top.
std::map<std::string, double> paper_values(const std::map<std::string, double>& over = {}) {
  std::map<std::string, double> v = scenario_numbers(load_scenario("paper-sim"));
  for (const auto& [k, x] : condition_defaults("inner-loop-invariant")) v[k] = x;
  v[kIliFBoundKey] = kFBound;
  for (const auto& [k, x] : over) v[k] = x;
  return v;
}

/// The values (inputs() order) of condition `c` from a map, with box ranges `ranges` on top.
std::vector<Interval> values_of(const Condition& c, const std::map<std::string, double>& v,
                                const std::map<std::string, Interval>& ranges = {}) {
  std::vector<Interval> out;
  for (const auto& in : c.inputs()) {
    const auto r = ranges.find(in.key);
    out.push_back(r != ranges.end() ? r->second : Interval(v.at(in.key)));
  }
  return out;
}

double at(const Condition& c, const std::vector<Interval>& values, const std::string& key,
          double t) {
  const auto& ins = c.inputs();
  for (std::size_t i = 0; i < ins.size(); ++i) {
    if (ins[i].key == key) return values[i].lo() + t * (values[i].hi() - values[i].lo());
  }
  ADD_FAILURE() << "no input " << key;
  return 0.0;
}

/// The double loop at a point of the box (fractions t in [0, 1] per key, 0.5 otherwise).
struct PointLoop {
  AdrcAxisParams params;
  double b = 0.0, T = 0.0;
};
PointLoop point_loop(const Condition& c, const std::vector<Interval>& v,
                     const std::map<std::string, double>& t = {}) {
  const auto get = [&](const std::string& k) {
    const auto f = t.find(k);
    return at(c, v, k, f == t.end() ? 0.5 : f->second);
  };
  PointLoop p;
  p.params = table2_adrc_params()[kRoll];
  p.params.eso.beta1 = get("attitude.roll.beta1");
  p.params.eso.beta2 = get("attitude.roll.beta2");
  p.params.eso.alpha = get("attitude.roll.eso_alpha");
  p.params.eso.delta1 = get("attitude.roll.delta1");
  p.params.eso.b0 = get("attitude.roll.b0");
  p.params.nlsef.alpha1 = get("attitude.roll.alpha1");
  p.params.nlsef.sigma1 = get("attitude.roll.sigma1");
  p.params.nlsef.delta2 = get("attitude.roll.delta2");
  p.b = 1.0 / get("vehicle.inertia_x_kg_m2");
  p.T = get("scenario.sample_period_s");
  return p;
}

/// Simulates the double error map (loops/inner_loop_error_map.h) from x0 for n samples with ω
/// piecewise constant per sample (Δf = ωT, ΔI = ωT²/2), v constant, f kept in |f| <= D;
/// returns the largest |x_i| over the samples.
template <class Omega>
std::array<double, 3> simulate_peak(const PointLoop& p, std::array<double, 3> x, double f0,
                                    double d_bound, long n, Omega omega) {
  std::array<double, 3> peak{std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2])};
  double f = f0;
  for (long k = 0; k < n; ++k) {
    double w = omega(k);
    if (std::fabs(f + w * p.T) > d_bound) w = -w;
    const InnerLoopErrorInputsOf<double> in{f, 0.0, w * p.T, w * p.T * p.T / 2.0};
    x = inner_loop_error_map<double>(p.params, p.b, p.T, x, in);
    f += w * p.T;
    for (int i = 0; i < 3; ++i) peak[i] = std::max(peak[i], std::fabs(x[i]));
    if (!std::isfinite(x[0] + x[1] + x[2])) break;
  }
  return peak;
}

// ---------------------------------------------------------------------------------------------

// GIVEN Table 2 roll at T = 1 ms, W = 300 and the default basin and bound, THEN the point is
// certified with margins B_i - reach_i > 0, decided in under 1 s (the target; the
// time is printed).
TEST(InnerLoopInvariantConditionTest, Table2RollIsCertifiedAtOneMillisecond) {
  const auto c = make_condition("inner-loop-invariant", {});
  const std::vector<Interval> v = values_of(*c, paper_values());
  const auto start = std::chrono::steady_clock::now();
  const BoxDecision d = c->decide(v);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(d.verdict, Verdict::kCertified);
  ASSERT_EQ(d.margins.size(), 3u);
  for (const auto& m : d.margins) EXPECT_GT(m.lo(), 0.0);
  EXPECT_GT(d.worst_margin_lo, 0.0);
  std::printf("Table 2 roll, T = 1 ms: decided in %.3f s; margins %.4g %.4g %.4g\n", s,
              d.margins[0].lo(), d.margins[1].lo(), d.margins[2].lo());
  EXPECT_LT(s, 1.0);
  // The point evaluation gives the same certified lower bounds.
  std::vector<double> point;
  for (const auto& x : v) point.push_back(x.lo());
  const auto m = c->evaluate(point);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(m[std::size_t(i)], d.margins[std::size_t(i)].lo());
}

// GIVEN a certified box of (β1, β2) around Table 2 (±2 %), THEN at points of it (corners and
// random ones) 10^4 disturbance sequences (constant, bang-bang, random |ω| <= W) from the
// corners and random points of X0 never leave B, and the largest |x_i| seen stays below the
// certified reach bound B_i - margin_i. The test can fail: e1's transient is real (it rises
// above the basin's e1), so a reach bound that ignored the transient would be exceeded.
TEST(InnerLoopInvariantConditionTest,
     RandomDisturbancesFromTheBasinNeverLeaveTheBoundOfACertifiedBox) {
  const auto c = make_condition("inner-loop-invariant", {});
  const auto vals = paper_values();
  const std::vector<Interval> v =
      values_of(*c, vals,
                {{"attitude.roll.beta1", Interval(1400.0 * 0.98, 1400.0 * 1.02)},
                 {"attitude.roll.beta2", Interval(29000.0 * 0.98, 29000.0 * 1.02)}});
  const BoxDecision d = c->decide(v);
  ASSERT_EQ(d.verdict, Verdict::kCertified);
  const auto* ic = dynamic_cast<const InnerLoopInvariantCondition*>(c.get());
  ASSERT_NE(ic, nullptr);
  const InnerLoopInvariantProblem pb = ic->problem(v);
  std::array<double, 3> reach{};
  for (int i = 0; i < 3; ++i) reach[i] = pb.bound[i] - d.margins[std::size_t(i)].lo();
  const double W = pb.options.omega_bound;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  std::array<double, 3> seen{};
  long exits = 0;
  const auto start = std::chrono::steady_clock::now();
  constexpr int kSequences = 10000;
  for (int q = 0; q < kSequences; ++q) {
    const PointLoop p =
        point_loop(*c, v,
                   {{"attitude.roll.beta1", q < 4 ? double(q & 1) : unit(rng)},
                    {"attitude.roll.beta2", q < 4 ? double((q >> 1) & 1) : unit(rng)}});
    std::array<double, 3> x0{};
    for (int i = 0; i < 3; ++i) {
      const double s = q % 2 == 0 ? (((q >> (i + 1)) & 1) ? 1.0 : -1.0) : u(rng);
      x0[std::size_t(i)] = s * pb.options.basin_half_widths[std::size_t(i)];
    }
    const int kind = q % 3;
    const double constant = W * u(rng);
    std::mt19937_64 local(rng());
    const auto omega = [&](long) {
      if (kind == 0) return constant;
      if (kind == 1) return (local() & 1) ? W : -W;
      return W * std::uniform_real_distribution<double>(-1.0, 1.0)(local);
    };
    const auto peak =
        simulate_peak(p, x0, pb.options.f_bound * u(rng), pb.options.f_bound, 400, omega);
    bool out = false;
    for (int i = 0; i < 3; ++i) {
      seen[std::size_t(i)] = std::max(seen[std::size_t(i)], peak[std::size_t(i)]);
      out = out || peak[std::size_t(i)] > pb.bound[std::size_t(i)];
      EXPECT_LE(peak[std::size_t(i)], reach[std::size_t(i)]) << q << " " << i;
    }
    exits += out;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%d sequences x 400 samples in %.3f s; largest |zeta|, |e1|, |e2| seen %.4g %.4g "
      "%.4g; certified reach %.4g %.4g %.4g\n",
      kSequences, s, seen[0], seen[1], seen[2], reach[0], reach[1], reach[2]);
  EXPECT_EQ(exits, 0);
  EXPECT_GT(seen[1], pb.options.basin_half_widths[1]);  // the transient of e1 (see above)
}

// GIVEN bad values, THEN InvalidInput names the key: a range of an exponent, b != b0 with
// D = 0, a basin or a bound <= 0.
TEST(InnerLoopInvariantConditionTest, BadInputsNameTheKey) {
  const auto c = make_condition("inner-loop-invariant", {});
  const auto expect_bad = [&](const std::vector<Interval>& v, const std::string& text) {
    try {
      c->check_values(v);
      ADD_FAILURE() << "accepted; expected " << text;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
    EXPECT_THROW(c->decide(v), InvalidInput) << text;
  };
  const auto vals = paper_values();
  EXPECT_NO_THROW(c->check_values(values_of(*c, vals)));
  expect_bad(values_of(*c, vals, {{"attitude.roll.eso_alpha", Interval(0.4, 0.6)}}),
             "attitude.roll.eso_alpha must be a fixed value, not a range");
  expect_bad(values_of(*c, vals, {{"attitude.roll.sigma1", Interval(0.4, 0.6)}}),
             "attitude.roll.sigma1 must be a fixed value, not a range");
  // The scenario's 1/I is a few ulps around b0, not b0 itself: D = 0 is refused; so is a b0
  // that differs from 1/I.
  expect_bad(values_of(*c, paper_values({{kIliFBoundKey, 0.0}})),
             "inner_loop_invariant.f_bound = 0: must be > 0");
  expect_bad(values_of(*c, paper_values({{kIliFBoundKey, 0.0}, {"attitude.roll.b0", 450.0}})),
             "inner_loop_invariant.f_bound = 0: must be > 0");
  // b = 1/I exactly b0 (I = 1/512 and b0 = 512 are exact in binary): no bound on f needed.
  EXPECT_NO_THROW(
      c->check_values(values_of(*c, paper_values({{kIliFBoundKey, 0.0},
                                                  {"attitude.roll.b0", 512.0},
                                                  {"vehicle.inertia_x_kg_m2", 1.0 / 512.0}}))));
  for (const char* k : {kIliBasinZetaKey, kIliBasinE1Key, kIliBasinE2Key, kIliZetaBoundKey,
                        kIliE1BoundKey, kIliE2BoundKey}) {
    for (const double bad : {0.0, -1.0}) {
      expect_bad(
          values_of(*c, paper_values({{k, bad}})),
          std::string(k) + " = " + (bad == 0.0 ? "0" : "-1") + ": must be a finite value > 0");
    }
  }
  expect_bad(values_of(*c, vals, {{kIliOmegaBoundKey, Interval(100.0, 300.0)}}),
             "inner_loop_invariant.omega_bound must be a fixed value, not a range");
  expect_bad(values_of(*c, vals, {{"scenario.sample_period_s", Interval(0.0, 1e-3)}}),
             "scenario.sample_period_s = [0, 0.001]: must be > 0");
}

// The claim says what is left out (the outer loop) and the inputs do not include kp.
TEST(InnerLoopInvariantConditionTest, TheOuterLoopGainIsNotAnInput) {
  const auto c = make_condition("inner-loop-invariant", {});
  for (const auto& in : c->inputs()) {
    EXPECT_EQ(in.key.find(".kp"), std::string::npos) << in.key;
    EXPECT_EQ(in.key.find(".td"), std::string::npos) << in.key;
  }
  EXPECT_NE(c->claim().find("kp"), std::string::npos);
  ConditionSettings s;
  s.attitude_axes = {"roll", "pitch"};
  EXPECT_THROW(make_condition("inner-loop-invariant", s), InvalidInput);
  s.attitude_axes = {"yaw"};
  const auto yaw = make_condition("inner-loop-invariant", s);
  bool inertia_z = false;
  for (const auto& in : yaw->inputs()) inertia_z = inertia_z || in.key == "vehicle.inertia_z_kg_m2";
  EXPECT_TRUE(inertia_z);
}

// A basin outside the bound is falsified at once (x[0] at a corner of X0 is outside B).
TEST(InnerLoopInvariantConditionTest, ABasinOutsideTheBoundIsFalsified) {
  const auto c = make_condition("inner-loop-invariant", {});
  const BoxDecision d = c->decide(values_of(*c, paper_values({{kIliBasinE2Key, 30.0}})));
  EXPECT_EQ(d.verdict, Verdict::kFalsified);
  EXPECT_LT(d.margins[2].hi(), 0.0);
}

// GIVEN Table 2 roll at T = 2 ms (the paper's experiment), THEN it is falsified: the linear
// part has a real eigenvalue below -1 and a validated trajectory from the basin leaves B; the
// margin of the error that leaves is negative.
TEST(InnerLoopInvariantConditionTest, TwoMillisecondsIsFalsifiedWithANegativeMargin) {
  const auto c = make_condition("inner-loop-invariant", {});
  const BoxDecision d =
      c->decide(values_of(*c, paper_values({{"scenario.sample_period_s", 2e-3}})));
  ASSERT_EQ(d.verdict, Verdict::kFalsified);
  double lowest = kInf;
  for (const auto& m : d.margins) lowest = std::min(lowest, m.hi());
  EXPECT_LT(lowest, 0.0);
  EXPECT_LT(d.worst_margin_lo, 0.0);
}

// GIVEN a falsified box (T within 1e-7 s of 2 ms: the engine refutes only small boxes), THEN at its
// midpoint the refutation's trajectory, simulated with the double error map from its start (no
// disturbance, or omega = +W held), leaves B at the sample the refutation names, beyond its
// validated lower bounds.
TEST(InnerLoopInvariantConditionTest, AFalsifiedBoxsWitnessTrajectoryLeavesTheBound) {
  const auto c = make_condition("inner-loop-invariant", {});
  const auto vals = paper_values();
  const std::vector<Interval> v =
      values_of(*c, vals, {{"scenario.sample_period_s", Interval(1.9999e-3, 2.0001e-3)}});
  const BoxDecision d = c->decide(v);
  ASSERT_EQ(d.verdict, Verdict::kFalsified);
  const auto* ic = dynamic_cast<const InnerLoopInvariantCondition*>(c.get());
  std::vector<Interval> mid;
  for (const auto& x : v) mid.emplace_back(x.mid());
  const InnerLoopInvariantProblem pb = ic->problem(mid);
  const InnerLoopInvariantResult r = refute_inner_loop_bound(pb.options, pb.box);
  ASSERT_EQ(r.verdict, Verdict::kFalsified) << r.reason;
  ASSERT_GT(r.divergence_samples, 0);
  const PointLoop p = point_loop(*c, mid);
  const double W = r.divergence_driven ? pb.options.omega_bound : 0.0;
  std::array<double, 3> x = r.divergence_start;
  double f = 0.0;
  for (long k = 0; k < r.divergence_samples; ++k) {
    // Driven: omega = +W held while |f| stays within D (the refutation's (b)).
    const double w = std::fabs(f + W * p.T) <= pb.options.f_bound ? W : 0.0;
    x = inner_loop_error_map<double>(p.params, p.b, p.T, x, {f, 0.0, w * p.T, w * p.T * p.T / 2});
    f += w * p.T;
  }
  bool outside = false;
  for (int i = 0; i < 3; ++i) {
    const auto ui = std::size_t(i);
    if (r.divergence_reached_lo[ui] > pb.bound[ui]) {
      outside = true;
      EXPECT_GT(std::fabs(x[ui]), pb.bound[ui]) << i;
      EXPECT_GE(std::fabs(x[ui]), r.divergence_reached_lo[ui] * (1.0 - 1e-9)) << i;
    }
  }
  EXPECT_TRUE(outside);
}

// GIVEN the presets, THEN they parse, name the condition and box the keys of the issue; a
// shrunken run of the (beta1, beta2) preset through the gain-region API gives certified and
// falsified leaves, and no falsified leaf has an end point that is certified (nor a certified
// leaf a falsified end point).
TEST(InnerLoopInvariantConditionTest, PresetsParseAndAShrunkenRunSeparatesCertifiedFromFalsified) {
  const std::map<std::string, std::vector<std::string>> keys = {
      {"inner-loop-invariant-betas", {"attitude.roll.beta1", "attitude.roll.beta2"}},
      {"inner-loop-invariant-period", {"scenario.sample_period_s", "attitude.roll.delta1"}}};
  for (const auto& [name, want] : keys) {
    const GainRegionOptions o = gain_region_preset(name);
    ASSERT_EQ(o.conditions, std::vector<std::string>{"inner-loop-invariant"}) << name;
    // The period preset stops at 16: its boxes are never decided at map resolution (README).
    EXPECT_EQ(o.resolution, name == "inner-loop-invariant-period" ? 16 : 64) << name;
    ASSERT_EQ(o.parameters.size(), 2u) << name;
    std::vector<std::string> got;
    for (const auto& p : o.parameters) got.push_back(p.key);
    std::sort(got.begin(), got.end());
    std::vector<std::string> sorted = want;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(got, sorted) << name;
  }
  // Shrunken: beta1 alone over [1400, 3000] at the scenario's beta2 (the engine decides a box of
  // both gains only when it is small, so a 2-D run that reaches both verdicts takes a minute).
  GainRegionOptions o = gain_region_preset(
      "inner-loop-invariant-betas",
      {"max_depth=6", "resolution=64", "parameters.attitude.roll.beta1=[1400, 3000]"});
  o.parameters.erase(
      std::remove_if(o.parameters.begin(), o.parameters.end(),
                     [](const ParameterRange& p) { return p.key == "attitude.roll.beta2"; }),
      o.parameters.end());
  o.reference.erase("attitude.roll.beta2");
  ASSERT_EQ(o.parameters.size(), 1u);
  const GainRegionResult res = run_gain_region(o);
  ASSERT_EQ(res.regions.size(), 1u);
  const RegionResult& r = res.regions[0];
  const auto c = make_condition("inner-loop-invariant", {});
  const RegionOptions ro = region_options_for(*c, o);
  long certified = 0, falsified = 0;
  for (const auto& leaf : r.leaves) {
    const Verdict v = leaf.decision.verdict;
    certified += v == Verdict::kCertified;
    falsified += v == Verdict::kFalsified;
    if (v == Verdict::kUndecided) continue;
    for (int q = 0; q < 4; ++q) {
      if (q >= 2) break;
      const std::vector<double> corner = {(q & 1) ? leaf.box[0].hi() : leaf.box[0].lo()};
      const Verdict at_corner = point_verdict(*c, condition_values(*c, ro, corner));
      if (v == Verdict::kFalsified) {
        EXPECT_NE(at_corner, Verdict::kCertified);
      } else {
        EXPECT_NE(at_corner, Verdict::kFalsified);
      }
    }
  }
  std::printf("shrunken betas run: %zu leaves, certified %.3g, falsified %.3g, undecided %.3g\n",
              r.leaves.size(), r.certified_fraction, r.falsified_fraction, r.undecided_fraction);
  EXPECT_GT(certified, 0);
  EXPECT_GT(falsified, 0);
}

}  // namespace
}  // namespace qc
