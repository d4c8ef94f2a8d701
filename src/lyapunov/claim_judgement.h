// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The per-claim judgement of lyapunov-check: from the statistics the sampled trajectories
/// produced (subsystems.h, closed_loop_run.h) to one ClaimEntry per claim and axis, each with
/// its verdict of the one vocabulary (core/verdict.h) and what backs it (core/judgement.h).
///
/// Rules shared by every claim:
///  - a claim whose domain had no sample (no state away from the origin, no |ζ| beyond ζ0*) is
///    `vacuous`: it shows nothing;
///  - a finite counterexample makes a claim `violated`; otherwise a non-finite evaluation in
///    its domain makes it `not-judged` with reason "non-finite evaluation" (never violated);
///  - `holds-approximately` is reserved for the full closed loop and the idealising
///    assumptions, and names its threshold; its margin is the claim's own (documented per
///    claim in `threshold_name`).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "quadcert/core/judgement.h"
#include "quadcert/invariant/inner_loop_invariant.h"
#include "quadcert/lyapunov/closed_loop_run.h"
#include "quadcert/lyapunov/lyapunov_options.h"
#include "quadcert/lyapunov/subsystems.h"

namespace qc {

/// One checked claim or assumption on one system and axis.
struct ClaimEntry : Judgement {
  std::string id, system, axis, kind = "claim", statement, note;
  /// The unit of value and threshold ("-": a ratio or a relative difference; empty: the entry
  /// has no value, e.g. a certificate or a divergence check).
  std::string unit;
  long trajectories = 0, samples = 0;
  nlohmann::json values = nlohmann::json::object();  ///< the measured values, by name
  long plot_trajectory = -1;  ///< trajectory worth plotting (worst), -1: none
};

/// Relative tolerance of the agreement between the closed form of V1' and the central
/// difference of V1 along an RK4 trajectory with step h: max(1e-9, 10·(h·L)²/6) with L the
/// Lipschitz bound of the error-system field.
double v1_agreement_tolerance(const PositionAxisGains& g, double step_s);

/// The rounding allowance of ω = f' measured by the central difference (f(t+T) - f(t-T))/(2T)
/// of the ideal inner loop's f (subsystems.h OmegaSignal). In exact arithmetic that difference
/// is the mean of ω over [t-T, t+T], so it never exceeds max|ω| <= Σ|A_j| (no truncation
/// term); what remains is the rounding of the two f values, each within k·ε·F with
/// F = |f0| + Σ 2|A_j|/(2π F_j) >= |f| and k = 8 roundings per sinusoid (division, cos, two
/// subtractions, product, sum, with glibc's cos within 1 ulp) plus 8, giving k·ε·F/T.
double omega_difference_allowance(const OmegaSignal& w, double sample_period_s);

/// Reduction of inner-loop statistics over trajectories (in index order).
struct InnerReduce {
  long trajectories = 0, samples = 0, outside = 0;
  double m1 = -1.0, m1_whole = 0.0, alpha1_min_sampled = 0.0, e_growth = 0.0, omega_max = 0.0,
         omega_rms_max = 0.0;
  MaxTracker v3dot, v3dot_closed, e1, e2, zeta, m1_at;
  bool finite = true, growing = false;
  /// ω against its a-priori bound (ideal inner loop only): the largest ratio
  /// max|f'| / (Σ|A_j| + allowance) over the trajectories, and where.
  double omega_bound_ratio = 0.0;
  double omega_bound_at_worst = kNaN;
  long omega_bound_trajectory = -1;
  void add(const InnerLoopStats& s);
  /// Records trajectory `traj`'s max|f'| against its a-priori bound plus allowance [rad/s³].
  void add_omega_bound(double omega_max_of_run, double bound_with_allowance, long traj);
};

/// thm1.V1-positive-definite, thm1.V1dot-closed-form-matches-differenced, thm1.V1dot-negative.
void thm1_claims(std::vector<ClaimEntry>& out, const ErrorSystemStats& st,
                 const std::string& system, const std::string& axis, long trajectories,
                 const PositionAxisGains& g, double h, const LyapunovCheckOptions& o,
                 bool closed_loop);

/// What the worst-case search added to an axis (lyapunov-check --worst-case): M1 of the
/// sampled trajectories alone, and the reduction of the searched ones alone.
struct WorstCaseSummary {
  double m1_sampled = 0.0;
  const InnerReduce* search = nullptr;
};

/// thm2.condition-23, thm2.V3dot-negative-outside-zeta0, eso.errors. `r` reduces every
/// trajectory judged (sampled and, with `worst_case`, searched); `worst_case` (optional) adds
/// M1 "largest sampled" and "largest found by search" and the searched samples outside ζ0*.
void thm2_claims(std::vector<ClaimEntry>& out, const InnerReduce& r, const std::string& system,
                 const std::string& axis, const AdrcAxisParams& p, const LyapunovCheckOptions& o,
                 double settle_s, const WorstCaseSummary* worst_case = nullptr);

/// thm2.sampled-loop-bound: Theorem 2's conclusion for the loop as it runs, certified by
/// invariant/inner_loop_invariant.h under the bounds `cert_options` states (|ω| <= W, |v'| <= V',
/// b = b0, T), beside the largest |ζ|, |e1|, |e2| the sampled (and searched) trajectories had
/// after the settle time. The verdict is the certificate's (certified, falsified: the loop
/// diverges, undecided); the sampled values are reported, not judged (the certificate holds
/// from its basin after its samples, the trajectories start where they start).
ClaimEntry sampled_loop_bound_claim(const InnerLoopInvariantResult& cert,
                                    const InnerLoopInvariantOptions& cert_options,
                                    const InnerReduce& r, const std::string& axis,
                                    const WorstCaseSummary* worst_case = nullptr);

/// thm2.bounded-omega. With an a-priori bound (the ideal inner loop) it is judged against it
/// (r.omega_bound_ratio <= 1); without one (the full closed loop) it is not judged.
ClaimEntry bounded_omega_claim(const InnerReduce& r, const std::string& system,
                               const std::string& axis, bool has_a_priori_bound);

/// thm1.ideal-attitude on the full loop: max |a - τ| against o.ideal_attitude_tolerance times
/// the saturation bound (m + n)·π/2 (holds-approximately within it, violated beyond).
ClaimEntry ideal_attitude_claim(const std::vector<ClosedLoopRun>& runs, int axis,
                                const PositionAxisGains& g, const LyapunovCheckOptions& o,
                                const std::string& controller);

/// thm2.exact-b0 on the ideal inner loop: max |b_true/b0 - 1| over the sampled plant gains.
ClaimEntry exact_b0_ideal_claim(const std::string& axis, long trajectories,
                                double max_relative_mismatch);

/// thm2.exact-b0 on the full loop: b0 against the plant's 1/I (with the inertia mismatch).
ClaimEntry exact_b0_closed_claim(const std::string& axis, long trajectories, double b0,
                                 double plant_inertia_kg_m2);

/// eso.condition: β2 > (3/4)·β1² on the configured gains.
ClaimEntry eso_condition_claim(const std::string& axis, const EsoGains& g);

/// sim.no-divergence: every closed-loop run stays inside the scenario's bounds. `first_index`
/// is the global index of runs[0].
ClaimEntry no_divergence_claim(const std::vector<ClosedLoopRun>& runs, long first_index,
                               double horizon_s);

/// The names of the state coordinates of a counterexample of each kind of system.
const std::vector<std::string>& error_state_names();
const std::vector<std::string>& closed_position_state_names();
const std::vector<std::string>& inner_state_names();

}  // namespace qc
