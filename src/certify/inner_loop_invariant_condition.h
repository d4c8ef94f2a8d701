// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The condition `inner-loop-invariant` of `quadcert gain-region` (issue 17, part 3): the
/// sampled-data inner (rate) loop of one attitude axis, as it runs (forward-Euler fal-ESO
/// (16)-(17), the NLSEF (20) on the sampled estimates, the torque held over the sample, the
/// plant's b = 1/I beside the ESO's b0), keeps its errors x = (ζ, e1, e2) inside a given box B
/// when they start in a given box X0, for every gain of the box decided.
///
/// The claim at a point of gains: every trajectory of the loop's error map
/// x[k+1] = F(x[k], p[k]) (loops/inner_loop_error_map.h) with x[0] in the basin box
/// X0 = {|x_i| <= basin_i}, under every admissible input (|ω| = |f'| <= W, |v'| <= V', and
/// |f| <= D when b ≠ b0), has |x_i[k]| <= B_i at every sample k >= 0. Equivalently: the
/// positively invariant set ∪_k F^k(X0) that contains X0 lies inside B. A certificate over a
/// box holds for every gain of it (the engine's enclosures are over the box).
///
/// The argument (decide()): certify_inner_loop_invariant (invariant/inner_loop_invariant.h)
/// with the basin X0 (no retries: X0 is part of the claim), stopped at its first nested step,
/// returns rigorous upper bounds `reach_bounds` of sup_k |x_i[k]| over every trajectory from
/// X0, every admissible input and every gain of the box. The margins are
/// B_i − reach_bounds_i (outward), and the box is certified when all three are > 0. Otherwise
/// refute_inner_loop_bound follows validated trajectories from X0 (from a small e1, and under
/// ω = +W held) and, when the enclosure at some sample lies wholly outside B in some error
/// for the whole box, the box is falsified: the margin of that error is at most
/// B_i − divergence_reached_lo_i < 0. A falsified box's midpoint must be falsified too (the
/// branch and bound checks it, certify/region.h): the refutation is repeated there, and the box
/// is left undecided when the midpoint is not refuted by it. X0 itself outside B (basin_i >
/// B_i) is falsified at once (a corner of X0 is a trajectory's x[0]). NumericalFailure of the
/// engine (an ill-conditioned eigen-decomposition) leaves the box undecided.
///
/// What is NOT in it: the PD outer loop (24). The map certified is the rate loop alone, with v
/// the rate reference and |v'| <= V' its only trace of the outer loop, so kp and T_D are not
/// read (issue 17 lists kp among the box's gains; left out here, a choice recorded in the
/// README). The certificate is about the exact real map, not a double simulation of it.
///
/// Inputs: scenario keys attitude.<axis>.beta1, .beta2, .eso_alpha, .delta1, .b0, .alpha1,
/// .sigma1, .delta2, scenario.sample_period_s and vehicle.inertia_<x|y|z>_kg_m2 (roll, pitch,
/// yaw), whose b = 1/I is computed in interval arithmetic; the exponents eso_alpha and sigma1
/// must be fixed values. Own keys (fixed values, defaults below): the disturbance bounds W, V',
/// D, the bound B and the basin X0.
///
/// b = 1/I and D: the scenario's inertia is a double (2.0e-3 is not exactly 1/500), so b is an
/// interval a few ulps wide around b0 = 500, not one fixed value equal to b0, and the loop then
/// depends on f through (b/b0 − 1)·T·f: D must be > 0 (check_values). The default D is 0 (b = b0
/// exactly needs no bound on f); the presets give D = 100 rad/s² explicitly, which at
/// |b/b0 − 1| <= 2.3e-16 changes nothing measurable, and is what the certificate assumes.
///
/// Defaults: W = 300 rad/s³, V' = 0, D = 0; X0 = (0.01 rad/s, 0.001 rad/s, 1 rad/s²) and
/// B = (0.2 rad/s, 0.01 rad/s, 10 rad/s²), measured at Table 2 roll (scenario defaults,
/// T = 1 ms, W = 300, D = 100): the reach bounds there are (0.0268, 0.00163, 1.66);
/// inner_loop_invariant_condition.cc (InnerLoopInvariantDefaults) says how they were chosen.
///
/// Limits of the engine seen through this condition (measured, README): a box of gains is
/// certified only when it is a few per cent wide (±7 % in β1, β2 with this X0 at Table 2; T
/// within ±3 % of 1 ms since the engine's mean-value form in the gains, ±1 % before); where the
/// linear part has a complex pair with r(|cos θ| + |sin θ|) >= 1 the engine's eigen-box does
/// not contract and nothing is certified even at a point; a box is refuted only when it is
/// small or beyond the stability boundary (T within ±0.2 % of 2 ms; cells of the betas
/// preset's map with β1 past about 2150 at β2 = 29000): at points the refutation works.

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "quadcert/certify/condition.h"
#include "quadcert/certify/condition_inputs.h"
#include "quadcert/invariant/inner_loop_invariant.h"

namespace qc {

/// Keys of the condition's own inputs.
inline constexpr const char* kIliOmegaBoundKey = "inner_loop_invariant.omega_bound";  // rad/s^3
inline constexpr const char* kIliVDotBoundKey = "inner_loop_invariant.v_dot_bound";   // rad/s^2
inline constexpr const char* kIliFBoundKey = "inner_loop_invariant.f_bound";          // rad/s^2
inline constexpr const char* kIliZetaBoundKey = "inner_loop_invariant.zeta_bound";    // rad/s
inline constexpr const char* kIliE1BoundKey = "inner_loop_invariant.e1_bound";        // rad/s
inline constexpr const char* kIliE2BoundKey = "inner_loop_invariant.e2_bound";        // rad/s^2
inline constexpr const char* kIliBasinZetaKey = "inner_loop_invariant.basin_zeta";    // rad/s
inline constexpr const char* kIliBasinE1Key = "inner_loop_invariant.basin_e1";        // rad/s
inline constexpr const char* kIliBasinE2Key = "inner_loop_invariant.basin_e2";        // rad/s^2

/// Defaults of the condition's own keys (the file comment and the .cc say why).
std::map<std::string, double> inner_loop_invariant_defaults();

/// What the condition hands the engine for a box of values (inputs() order).
struct InnerLoopInvariantProblem {
  InnerLoopInvariantOptions options;
  InnerLoopGainBox box;
  std::array<double, 3> bound{};  ///< B (ζ, e1, e2)
};

/// The condition on one attitude axis ("roll", "pitch" or "yaw"; checked by the caller).
class InnerLoopInvariantCondition : public Condition {
 public:
  explicit InnerLoopInvariantCondition(std::string axis);
  std::string name() const override { return "inner-loop-invariant"; }
  std::string claim() const override;
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
  std::vector<MarginSpec> margin_specs() const override;
  /// A point evaluation: the engine at the point; B − reach (certified), B − reached (refuted)
  /// or NaN (neither).
  std::vector<double> evaluate(const std::vector<double>& values) const override;
  std::vector<Interval> evaluate(const std::vector<Interval>& values) const override;
  std::vector<MpfiInterval> evaluate(const std::vector<MpfiInterval>& values) const override;
  BoxDecision decide(const std::vector<Interval>& values) const override;
  /// --recheck: the Interval decision of the outward box, and for a certified one
  /// recheck_inner_loop_invariant at the values' precision; certified only if it holds.
  BoxDecision decide(const std::vector<MpfiInterval>& values) const override;
  void check_values(const std::vector<Interval>& values) const override;
  std::map<std::string, double> summarize(const std::vector<std::vector<Interval>>& leaf_values,
                                          const std::vector<Verdict>& verdicts,
                                          const std::vector<bool>& touches_boundary) const override;

  /// The engine's options and gain box for the values (inputs() order; check_values first):
  /// what decide() certifies (certify_inner_loop_invariant) or refutes
  /// (refute_inner_loop_bound).
  InnerLoopInvariantProblem problem(const std::vector<Interval>& values) const;

 private:
  /// The decision and, when the engine certified, its result (for the MPFI recheck).
  BoxDecision decide_impl(const std::vector<Interval>& values, InnerLoopInvariantResult* certified,
                          InnerLoopInvariantProblem* problem_out) const;
  std::string key(InputSlot slot) const { return in_.inputs()[slot.index].key; }

  std::string axis_;
  InputList in_;
  InputSlot period_;
  EsoGainSlots eso_;  ///< beta1, beta2, eso_alpha, delta1
  InputSlot b0_, alpha1_, sigma1_, delta2_, inertia_;
  InputSlot omega_, v_dot_, f_bound_;
  std::array<InputSlot, 3> bound_, basin_;
};

/// inner-loop-invariant on one axis.
std::unique_ptr<Condition> make_inner_loop_invariant_condition(const std::string& axis);

}  // namespace qc
