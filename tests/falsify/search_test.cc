// SPDX-License-Identifier: MIT
#include "quadcert/falsify/search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <limits>
#include <string>
#include <utility>

#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/scalar.h"

namespace qc {
namespace {

/// The x error system from rest under |d| <= D: the supremum of |x̃1| is the equilibrium of the
/// constant-D system, m·atan(k·x̃1) = D, i.e. tan(D/m)/k (proofs/worst_case.md, part B). With
/// Table 1 gains and D = 2 m/s² the constant-D response is within 0.4 % of the supremum at
/// 20 s (the slow mode decays at about 0.27 /s): over 40 s the gap is below 1e-5 of it.
FalsifyProblem position_problem(int pieces) {
  FalsifyProblem p;
  p.system = FalsifySystem::kErrorSystem;
  p.objective = FalsifyObjective::kPeakPositionError;
  p.disturbance.kind = DisturbanceClassKind::kPiecewiseConstant;
  p.disturbance.bound = 2.0;
  p.disturbance.pieces = pieces;
  p.error.step_s = 0.02;
  p.error.horizon_s = 40.0;
  p.validate();
  return p;
}

double analytic_peak(const FalsifyProblem& p) {
  return std::tan(p.disturbance.bound / p.error.gains.m) / p.error.gains.k;
}

/// RK4 at h = 0.02 s on this system (fastest mode about 35 /s, h·λ = 0.7, inside RK4's
/// stability region): the steady state of the discrete map is the exact equilibrium (a fixed
/// point of the vector field is one of RK4's), so the discretisation error of the supremum is
/// zero and this slack only covers rounding.
constexpr double kIntegratorSlack = 1e-4;

TEST(FalsifySearchTest, EveryMethodButRandomComesWithinOnePercentOfAnalyticPeakAndNeverAbove) {
  // 5 pieces of 8 s. (With 8 pieces MLSL stalls at 98.4 %: once a point has its peak
  // early, the later pieces do not change max |x̃1| unless they all move to D together, a
  // plateau for the local searches.)
  const FalsifyProblem p = position_problem(5);
  const double sup = analytic_peak(p);
  SearchOptions o;
  o.budget = 400;
  o.seed = 7;
  for (FalsifyMethod m : all_falsify_methods()) {
    // cmaes has no local polish: CmaesSearch* below states what it reaches here.
    if (m == FalsifyMethod::kRandom || m == FalsifyMethod::kCmaes) continue;
    ASSERT_TRUE(method_applies(m, p)) << to_string(m);
    const MethodResult r = run_method(p, m, o);
    SCOPED_TRACE(to_string(m));
    ASSERT_TRUE(r.produced_value) << r.optimizer_status << " " << r.error;
    EXPECT_GE(r.best_value, 0.99 * sup) << r.optimizer_status;
    EXPECT_LE(r.best_value, sup * (1.0 + kIntegratorSlack));
    EXPECT_LE(r.evaluations, o.budget);
  }
}

TEST(FalsifySearchTest, CmaesComesWithinFivePercentOfTheAnalyticPeakReproduciblyForASeed) {
  // The problem above: the worst case is d = +-D on every piece, a vertex of the box. CMA-ES
  // (no local polish, unlike the NLopt methods) ends near it; a seed gives the same run on any
  // thread count, and another seed a different run.
  const FalsifyProblem p = position_problem(5);
  const double sup = analytic_peak(p);
  SearchOptions o;
  o.budget = 400;
  o.seed = 7;
  o.threads = 1;
  const MethodResult a = run_method(p, FalsifyMethod::kCmaes, o);
  ASSERT_TRUE(a.produced_value) << a.optimizer_status << " " << a.error;
  EXPECT_GE(a.best_value, 0.95 * sup) << a.optimizer_status;
  EXPECT_LE(a.best_value, sup * (1.0 + kIntegratorSlack));
  EXPECT_EQ(a.evaluations, o.budget);
  o.threads = 2;
  const MethodResult b = run_method(p, FalsifyMethod::kCmaes, o);
  EXPECT_EQ(a.best_parameters, b.best_parameters);
  EXPECT_EQ(a.history.size(), b.history.size());
  o.seed = 8;
  const MethodResult c = run_method(p, FalsifyMethod::kCmaes, o);
  EXPECT_NE(a.best_parameters, c.best_parameters);
}

TEST(FalsifySearchTest, StopAtCounterexampleEndsEachMethodAtItsFirstValueAboveTheThreshold) {
  // A threshold half the analytic peak: every method passes it early; with the stop, the
  // evaluations end at the first value above it (random: counted up to that sample).
  FalsifyProblem p = position_problem(5);
  p.threshold = 0.5 * analytic_peak(p);
  SearchOptions o;
  o.budget = 400;
  o.stop_at_counterexample = true;
  for (FalsifyMethod m : {FalsifyMethod::kRandom, FalsifyMethod::kIsres, FalsifyMethod::kCmaes}) {
    SCOPED_TRACE(to_string(m));
    const MethodResult r = run_method(p, m, o);
    ASSERT_TRUE(r.produced_value);
    EXPECT_GT(r.best_value, p.threshold);
    EXPECT_LT(r.evaluations, o.budget);
    ASSERT_FALSE(r.history.empty());
    // The last improvement is the first counterexample and the last evaluation.
    EXPECT_EQ(r.history.back().evaluations, r.evaluations);
    for (std::size_t i = 0; i + 1 < r.history.size(); ++i)
      EXPECT_LE(r.history[i].best_value, p.threshold);
  }
}

TEST(FalsifySearchTest, RandomIsReproducibleAndIndependentOfThreadCount) {
  const FalsifyProblem p = position_problem(4);
  SearchOptions o;
  o.budget = 40;
  o.seed = 3;
  o.threads = 1;
  const MethodResult a = run_method(p, FalsifyMethod::kRandom, o);
  o.threads = 2;
  const MethodResult b = run_method(p, FalsifyMethod::kRandom, o);
  EXPECT_EQ(a.best_value, b.best_value);
  EXPECT_EQ(a.best_parameters, b.best_parameters);
  EXPECT_EQ(a.evaluations, 40);
}

TEST(FalsifySearchTest, RandomAndMultistartGiveTheSameResultOnOneAndThreeThreads) {
  const FalsifyProblem p = position_problem(4);
  SearchOptions o;
  o.budget = 60;
  o.seed = 11;
  o.multistart_starts = 5;
  for (FalsifyMethod m : {FalsifyMethod::kRandom, FalsifyMethod::kMultistart}) {
    SCOPED_TRACE(to_string(m));
    o.threads = 1;
    const MethodResult a = run_method(p, m, o);
    o.threads = 3;
    const MethodResult b = run_method(p, m, o);
    ASSERT_TRUE(a.produced_value);
    EXPECT_EQ(a.best_value, b.best_value);
    EXPECT_EQ(a.best_parameters, b.best_parameters);
    EXPECT_EQ(a.evaluations, b.evaluations);
    ASSERT_EQ(a.history.size(), b.history.size());
    for (std::size_t i = 0; i < a.history.size(); ++i) {
      EXPECT_EQ(a.history[i].evaluations, b.history[i].evaluations);
      EXPECT_EQ(a.history[i].best_value, b.history[i].best_value);
    }
    EXPECT_LE(a.evaluations, o.budget);
  }
}

TEST(FalsifySearchTest, IpoptOnAnOverflowingProblemReportsItsStatusAndProducesNoValue) {
  // f(0) = 1e308 (the documented key f0): the plant's rate grows by about f0·T = 1e305 a
  // sample and overflows after about 1800 of the 2000 samples, so the model functions Ipopt
  // evaluates contain infinities and NaNs.
  FalsifyProblem p;
  p.system = FalsifySystem::kInnerLoop;
  p.objective = FalsifyObjective::kM1;
  p.disturbance.bound = 300.0;
  p.disturbance.pieces = 10;
  p.inner.horizon_s = 2.0;
  p.inner.settle_s = 0.1;
  p.inner.f0 = 1e308;
  p.validate();
  SearchOptions o;
  o.budget = 10;
  const MethodResult r = run_method(p, FalsifyMethod::kIpopt, o);
  EXPECT_FALSE(r.produced_value);
  EXPECT_NE(r.optimizer_status.find("Invalid_Number_Detected"), std::string::npos)
      << r.optimizer_status;
  EXPECT_NE(r.error.find("NaN or infinity"), std::string::npos) << r.error;
  const FalsifyResult all = run_falsify(p, {FalsifyMethod::kIpopt, FalsifyMethod::kDirectL}, o);
  EXPECT_EQ(all.best_method, -1);  // no method produced a value: the CLI exits 3
  EXPECT_FALSE(all.methods[1].produced_value);
  EXPECT_EQ(all.methods[1].nonfinite_evaluations, all.methods[1].evaluations);
}

TEST(FalsifySearchTest, AnObjectiveThatThrowsIsCaughtAndReportedAndOtherMethodsStillCount) {
  // An objective that fails on part of the box (d[0] > D/2) through the library's
  // SearchOptions::objective: random evaluates such points in its batch, direct-l starts at
  // the centre (a value) and stops when it first samples one.
  const FalsifyProblem p = position_problem(4);
  SearchOptions o;
  o.budget = 60;
  const double half = 0.5 * p.disturbance.bound;
  o.objective = [half](const FalsifyProblem& pr, const std::vector<double>& x) {
    if (x[0] > half) throw NumericalFailure("test objective: d[0] > D/2");
    return evaluate(pr, x);
  };
  const FalsifyResult r = run_falsify(p, {FalsifyMethod::kRandom, FalsifyMethod::kDirectL}, o);
  ASSERT_EQ(r.methods.size(), 2u);
  EXPECT_FALSE(r.methods[0].produced_value);
  EXPECT_NE(r.methods[0].error.find("d[0] > D/2"), std::string::npos) << r.methods[0].error;
  EXPECT_TRUE(r.methods[1].produced_value);
  EXPECT_NE(r.methods[1].error.find("d[0] > D/2"), std::string::npos) << r.methods[1].error;
  EXPECT_NE(r.methods[1].optimizer_status.find("an evaluation threw"), std::string::npos)
      << r.methods[1].optimizer_status;
  EXPECT_EQ(r.best_method, 1);
}

TEST(FalsifySearchTest, CounterexampleVerdictOnlyAboveThreshold) {
  FalsifyProblem p = position_problem(2);
  const double sup = analytic_peak(p);
  SearchOptions o;
  o.budget = 60;
  p.threshold = 0.5 * sup;  // constant D reaches well above half the supremum
  FalsifyResult r = run_falsify(p, {FalsifyMethod::kDirectL}, o);
  EXPECT_EQ(r.verdict, Verdict::kFalsified);
  EXPECT_STREQ(search_verdict_word(r.verdict), "counterexample");
  p.threshold = 2.0 * sup;  // above the supremum: no member can exceed it
  r = run_falsify(p, {FalsifyMethod::kDirectL}, o);
  EXPECT_EQ(r.verdict, Verdict::kUndecided);
  EXPECT_STREQ(search_verdict_word(r.verdict), "none-found-within-budget");
}

TEST(FalsifySearchTest, BadBudgetIsInvalidInput) {
  const FalsifyProblem p = position_problem(2);
  SearchOptions o;
  o.budget = 0;
  EXPECT_THROW(run_method(p, FalsifyMethod::kRandom, o), InvalidInput);
}

TEST(FalsifySearchTest, BudgetAndTotalWorkAreBoundedNamingTheLimit) {
  const FalsifyProblem p = position_problem(2);  // 2000 RK4 steps per evaluation
  SearchOptions o;
  o.budget = kMaxSearchBudget + 1;
  try {
    o.validate();
    FAIL() << "budget above kMaxSearchBudget accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("budget"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1000000"), std::string::npos) << e.what();
  }
  o.budget = 1000;
  EXPECT_NO_THROW(check_falsify_work(p, o, all_falsify_methods()));
  // 7 methods x 100000 x 2000 steps = 1.4e9 > kMaxSearchSteps; one method is 2e8.
  o.budget = 100000;
  EXPECT_THROW(check_falsify_work(p, o, all_falsify_methods()), InvalidInput);
  EXPECT_NO_THROW(check_falsify_work(p, o, {FalsifyMethod::kIsres}));
  // random keeps budget x parameters values: 10000 pieces x 10000 samples is 1e8 > 2.5e7.
  FalsifyProblem wide = position_problem(1);
  wide.disturbance.pieces = 10000;
  wide.error.horizon_s = 100.0;
  wide.validate();
  o.budget = 10000;
  EXPECT_THROW(check_falsify_work(wide, o, {FalsifyMethod::kRandom}), InvalidInput);
  EXPECT_NO_THROW(check_falsify_work(wide, o, {FalsifyMethod::kDirectL}));
}

/// Restores the stop flag whatever the test does.
struct InterruptGuard {
  explicit InterruptGuard(int signal_number) { set_interrupt_for_testing(signal_number); }
  ~InterruptGuard() { set_interrupt_for_testing(0); }
};

TEST(FalsifySearchTest, ASignalStopsEveryMethodWithInterruptedNotAnError) {
  const FalsifyProblem p = position_problem(2);
  SearchOptions o;
  o.budget = 50;
  const InterruptGuard guard(SIGTERM);
  for (FalsifyMethod m : all_falsify_methods()) {
    SCOPED_TRACE(to_string(m));
    try {
      (void)run_method(p, m, o);
      FAIL() << "the method ran to the end after a signal";
    } catch (const Interrupted& e) {
      EXPECT_EQ(e.exit_status(), 143);
    }
  }
}

TEST(FalsifySearchTest, VerdictOfAMethodFollowsTheVocabulary) {
  MethodResult r;
  std::string reason;
  EXPECT_EQ(method_verdict(r, 0.0, &reason), Verdict::kNotJudged);  // no value
  EXPECT_NE(reason.find("no method produced a value"), std::string::npos);
  r.produced_value = true;
  r.best_value = 1.0;
  r.best.in_domain = false;
  EXPECT_EQ(method_verdict(r, 0.0, &reason), Verdict::kVacuous);
  EXPECT_STREQ(search_verdict_word(Verdict::kVacuous), "vacuous");
  r.best.in_domain = true;
  EXPECT_EQ(method_verdict(r, std::numeric_limits<double>::infinity(), &reason),
            Verdict::kNotJudged);
  EXPECT_NE(reason.find("no threshold set"), std::string::npos);
  EXPECT_EQ(method_verdict(r, 0.5, &reason), Verdict::kFalsified);
  EXPECT_TRUE(reason.empty());
  EXPECT_EQ(method_verdict(r, 2.0), Verdict::kUndecided);
}

TEST(FalsifySearchTest, DefaultThresholdsAreTheClaimsAndPeaksHaveNone) {
  FalsifyProblem p = position_problem(2);
  EXPECT_TRUE(std::isinf(p.claim_threshold()));  // peak-position-error: no claim by default
  FalsifyResult r = run_falsify(p, {FalsifyMethod::kDirectL}, SearchOptions{.budget = 10});
  EXPECT_EQ(r.verdict, Verdict::kNotJudged);
  p.objective = FalsifyObjective::kV1dot;  // Theorem 1: V1' < 0
  EXPECT_EQ(p.claim_threshold(), 0.0);
  FalsifyProblem inner;
  inner.system = FalsifySystem::kInnerLoop;
  for (auto [o, want] :
       {std::pair{FalsifyObjective::kV3dot, 0.0}, std::pair{FalsifyObjective::kZetaPeak, 1.0}}) {
    inner.objective = o;
    EXPECT_EQ(inner.claim_threshold(), want) << to_string(o);
  }
  inner.objective = FalsifyObjective::kM1;  // (23): alpha1·fal(zeta0) = 15·sqrt(0.05)
  EXPECT_NEAR(inner.claim_threshold(), 3.3541019662496843, 1e-12);
  inner.objective = FalsifyObjective::kPeakEsoError;
  EXPECT_TRUE(std::isinf(inner.claim_threshold()));
}

TEST(FalsifySearchTest, V1dotWithARadiusNoSampleReachesIsVacuous) {
  FalsifyProblem p = position_problem(2);
  p.objective = FalsifyObjective::kV1dot;
  p.disturbance.bound = 0.01;
  p.error.horizon_s = 4.0;
  p.error.radius = 10.0;  // |x̃1| stays below 0.01 m under |d| <= 0.01
  p.validate();
  SearchOptions o;
  o.budget = 5;
  const FalsifyResult r = run_falsify(p, {FalsifyMethod::kRandom}, o);
  ASSERT_EQ(r.best_method, 0);
  EXPECT_FALSE(r.methods[0].best.in_domain);
  EXPECT_EQ(r.verdict, Verdict::kVacuous);
  EXPECT_NE(r.reason.find("claim's domain"), std::string::npos);
}

TEST(FalsifySearchTest, IpoptAppliesToInnerLoopM1AndSinusoidsButNotToV3dotOrV1dot) {
  FalsifyProblem p;
  p.system = FalsifySystem::kInnerLoop;
  p.objective = FalsifyObjective::kM1;
  p.validate();
  EXPECT_TRUE(method_applies(FalsifyMethod::kIpopt, p));
  p.objective = FalsifyObjective::kV3dot;
  EXPECT_FALSE(method_applies(FalsifyMethod::kIpopt, p));
  EXPECT_NE(method_unsupported_reason(FalsifyMethod::kIpopt, p).find("inner-loop"),
            std::string::npos);
  EXPECT_TRUE(method_applies(FalsifyMethod::kIsres, p));
  p.objective = FalsifyObjective::kM1;
  p.disturbance.kind = DisturbanceClassKind::kSinusoids;  // single shooting
  EXPECT_TRUE(method_applies(FalsifyMethod::kIpopt, p));
  p.system = FalsifySystem::kErrorSystem;
  p.objective = FalsifyObjective::kV1dot;
  EXPECT_NE(method_unsupported_reason(FalsifyMethod::kIpopt, p).find("objective v1dot"),
            std::string::npos);
}

}  // namespace
}  // namespace qc

namespace qc {
namespace {

TEST(FalsifySearchTest, EveryMethodButRandomFindsTheAnalyticWorstEsoErrorsOfTheInnerLoop) {
  // proofs/worst_case.md part A: under |ω| <= W the worst errors of the discrete ESO (forward
  // Euler at T, plant exact) are the fixed points under constant ω = ±W: |e1| = W/β2' and
  // |e2| = W(β1/β2' - T/2), β2' = β2·δ1^(α-1) (fal's linear region: W/β2' < δ1).
  for (int component : {1, 2}) {
    FalsifyProblem p;
    p.system = FalsifySystem::kInnerLoop;
    p.objective = FalsifyObjective::kPeakEsoError;
    p.inner.eso_error_component = component;
    p.disturbance.bound = 1000.0;
    p.disturbance.pieces = 4;
    p.inner.horizon_s = 0.3;
    p.inner.settle_s = 0.1;
    p.validate();
    const EsoGains& g = p.inner.params.eso;
    const double b2 = g.beta2 * std::pow(g.delta1, g.alpha - 1.0);
    const double w = p.disturbance.bound;
    const double sup = component == 1 ? w / b2 : w * (g.beta1 / b2 - 0.5 * p.inner.sample_period_s);
    ASSERT_LT(w / b2, g.delta1);  // the linear-region assumption holds
    SearchOptions o;
    o.budget = 150;
    int ran = 0;
    for (FalsifyMethod m : all_falsify_methods()) {
      if (m == FalsifyMethod::kRandom) continue;
      ASSERT_TRUE(method_applies(m, p)) << to_string(m);  // ipopt too
      const MethodResult r = run_method(p, m, o);
      ++ran;
      SCOPED_TRACE(std::string(to_string(m)) + " e" + std::to_string(component));
      ASSERT_TRUE(r.produced_value) << r.optimizer_status << " " << r.error;
      EXPECT_GE(r.best_value, 0.99 * sup) << r.optimizer_status;
      EXPECT_LE(r.best_value, sup * (1.0 + 1e-9));
    }
    EXPECT_EQ(ran, 7);  // isres, crs2, direct-l, mlsl, multistart, ipopt, cmaes
  }
}

}  // namespace
}  // namespace qc

namespace qc {
namespace {

// One method's name passes; "all" and an unknown name are refused with the key, the value and
// every method listed.
TEST(FalsifySearchTest, RequireOneMethodNamesTheKeyAndTheMethods) {
  for (FalsifyMethod m : all_falsify_methods()) {
    EXPECT_NO_THROW(require_one_falsify_method("k", to_string(m)));
  }
  for (const std::string bad : {"all", "bogus", ""}) {
    try {
      require_one_falsify_method("worst_case_method", bad);
      FAIL() << bad;
    } catch (const InvalidInput& e) {
      const std::string w = e.what();
      EXPECT_EQ(w.rfind("worst_case_method = " + bad + ": must be one of random, ", 0), 0u) << w;
      EXPECT_NE(w.find("cmaes (one method per search)"), std::string::npos) << w;
    }
  }
}

}  // namespace
}  // namespace qc
