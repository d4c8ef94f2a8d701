// SPDX-License-Identifier: MIT
#include "quadcert/falsify/worst_case_omega.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "quadcert/core/error.h"
#include "quadcert/lyapunov/lyapunov_check.h"
#include "quadcert/scenario/scenario.h"

namespace qc {
namespace {

LyapunovCheckOptions small_options() {
  LyapunovCheckOptions o;
  o.samples = 4;
  o.closed_loop_samples = 1;
  o.selection = TrajectorySelection::kIdeal;
  o.error_horizon_s = 1.0;
  o.inner_horizon_s = 1.0;
  o.inner_settle_s = 0.3;
  o.worst_case.enabled = true;
  o.worst_case.budget = 24;
  return o;
}

const ClaimEntry& find(const LyapunovCheckResult& r, const std::string& id,
                       const std::string& axis) {
  for (const auto& c : r.claims) {
    if (c.id == id && c.system == "ideal-inner-loop" && c.axis == axis) return c;
  }
  throw std::runtime_error("claim not found: " + id + " " + axis);
}

TEST(WorstCaseOmegaTest, InnerRunReproducesTheSearchEvaluationExactly) {
  const LyapunovCheckOptions o = small_options();
  const FalsifyProblem pm = worst_case_omega_problem(Scenario{}, o, kPitch, FalsifyObjective::kM1);
  // A member of the class: (A, F, φ) per sinusoid inside the box.
  const std::vector<double> p{80.0, 3.0, 1.0, -60.0, 0.7, 4.0, 100.0, 4.5, 0.2};
  const Evaluation ev = evaluate(pm, p);
  const InnerLoopStats st = run_inner_loop(worst_case_inner_run(pm, p, 0));
  EXPECT_EQ(st.m1, ev.value);  // the same equations in the same order: bit for bit
  const FalsifyProblem pz =
      worst_case_omega_problem(Scenario{}, o, kPitch, FalsifyObjective::kZetaPeak);
  const Evaluation ez = evaluate(pz, p);
  const InnerLoopStats sz = run_inner_loop(worst_case_inner_run(pz, p, 0));
  double zeta_max = 0.0;
  std::vector<InnerSeriesRow> rows;
  run_inner_loop(worst_case_inner_run(pz, p, 0), &rows);
  for (const auto& r : rows)
    if (r.t_s + 0.5 * pz.inner.sample_period_s >= pz.inner.settle_s)
      zeta_max = std::max(zeta_max, std::abs(r.zeta));
  EXPECT_EQ(zeta_max / sz.zeta0_star, ez.value);
}

TEST(WorstCaseOmegaTest, SearchedTrajectoriesJoinTheTheorem2EntriesBesideTheSampledOnes) {
  LyapunovCheckOptions o = small_options();
  const std::vector<MethodResult> found = find_worst_case_omegas(Scenario{}, o);
  ASSERT_EQ(found.size(), 6u);
  ASSERT_EQ(o.worst_case_runs.size(), 6u);
  const long first = 6 * o.samples + o.closed_loop_samples;
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(o.worst_case_runs[i].run.trajectory, first + long(i));
    EXPECT_EQ(o.worst_case_runs[i].run.axis, int(i / 2));
    EXPECT_EQ(o.worst_case_runs[i].search_value, found[i].best_value);
    EXPECT_LE(found[i].evaluations, o.worst_case.budget);
  }
  const LyapunovCheckResult r = run_lyapunov_check(Scenario{}, o);
  EXPECT_EQ(r.trajectories, 6 * o.samples + 6);
  const ClaimEntry& c = find(r, "thm2.condition-23", "roll");
  // M1 found by search is the larger M1 of the two searched roll trajectories; the entry's M1
  // is the larger of sampled and searched.
  const double m1_search = std::max(run_inner_loop(o.worst_case_runs[0].run).m1,
                                    run_inner_loop(o.worst_case_runs[1].run).m1);
  EXPECT_EQ(c.values.at("M1_largest_found_by_search_rad_s2").get<double>(), m1_search);
  EXPECT_GE(m1_search, found[0].best_value);
  const double m1_sampled = c.values.at("M1_largest_sampled_rad_s2").get<double>();
  EXPECT_EQ(c.values.at("M1_rad_s2").get<double>(), std::max(m1_sampled, m1_search));
  const ClaimEntry& v = find(r, "thm2.V3dot-negative-outside-zeta0", "roll");
  EXPECT_TRUE(v.values.contains("samples_outside_zeta0_star_from_search"));
  // A searched trajectory replays like a sampled one.
  const std::string csv = replay_trajectory_csv(Scenario{}, o, first + 1);
  EXPECT_EQ(csv.rfind("t_s,v_rad_s", 0), 0u);
}

TEST(WorstCaseOmegaTest, UnknownMethodIsInvalidInput) {
  LyapunovCheckOptions o = small_options();
  o.worst_case.method = "simplex";
  EXPECT_THROW(find_worst_case_omegas(Scenario{}, o), InvalidInput);
}

}  // namespace
}  // namespace qc
