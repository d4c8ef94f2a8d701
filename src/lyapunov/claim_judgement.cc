// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/claim_judgement.h"

#include <cmath>
#include <limits>

#include "quadcert/core/format.h"
#include "quadcert/loops/inner_loop_lyapunov.h"

namespace qc {

namespace {

/// Central-difference safety factor over the truncation estimate (h·L)²/6 (see
/// v1_agreement_tolerance): the estimate bounds V''' by L²|V'|, which ignores the curvature of
/// the vector field; a factor 10 covers it for the atan field (|atan''| <= 0.65).
constexpr double kAgreementSafety = 10.0;
/// Floor of the agreement tolerance: differencing V1 at step h loses about ε·|V1|/h of
/// precision; relative to |V1'| ~ |V1|·rate this stays below 1e-9 for h >= 1e-6 s.
constexpr double kAgreementFloor = 1e-9;
/// In the full loop the closed form (which assumes ideal attitude) is asked to predict the
/// differenced V1' to within half of V1's scale along the run; beyond that it is no longer a
/// description of the loop (verdict "violated").
constexpr double kClosedLoopAgreement = 0.5;
/// b0 is "exact" when b0·I agrees with 1 to rounding of the scenario's decimal values.
constexpr double kExactB0RelTol = 1e-12;
/// Roundings per sinusoid of OmegaSignal::f, and of f0 and the sum (omega_difference_allowance).
constexpr double kRoundingsPerSinusoid = 8.0;
constexpr double kRoundingsBase = 8.0;

Counterexample make_cx(const MaxTracker& m, const std::vector<std::string>& names) {
  Counterexample c;
  c.trajectory = m.trajectory;
  c.t_s = m.at.t_s;
  for (std::size_t i = 0; i < names.size() && i < 4; ++i) c.state.emplace_back(names[i], m.at.x[i]);
  c.value = m.at.value;
  return c;
}

/// The unit of the radius max(|x~1|, |x~2|) (a max-norm of a position and a velocity error).
constexpr const char* kMaxNormUnit = "max(m, m/s)";

/// Copies the verdict and what backs it into `c`, keeping c's counterexample when `j` has none.
void set_judgement(ClaimEntry& c, Judgement j) {
  if (!j.counterexample) j.counterexample = c.counterexample;
  static_cast<Judgement&>(c) = std::move(j);
}

ClaimEntry entry(const char* id, const std::string& system, const std::string& axis,
                 long trajectories, long samples) {
  ClaimEntry c;
  c.id = id;
  c.system = system;
  c.axis = axis;
  c.trajectories = trajectories;
  c.samples = samples;
  return c;
}

}  // namespace

const std::vector<std::string>& error_state_names() {
  static const std::vector<std::string> n{"x_tilde1_m", "x_tilde2_m_s"};
  return n;
}
const std::vector<std::string>& closed_position_state_names() {
  static const std::vector<std::string> n{"x_tilde1_m", "x_tilde2_m_s", "accel_error_m_s2",
                                          "tau_minus_accel_ref_m_s2"};
  return n;
}
const std::vector<std::string>& inner_state_names() {
  static const std::vector<std::string> n{"zeta_rad_s", "e1_rad_s", "e2_rad_s2", "v_dot_rad_s2"};
  return n;
}

double v1_agreement_tolerance(const PositionAxisGains& g, double step_s) {
  // Lipschitz bound of the error-system field (x̃2, -m atan(k x̃1 + l x̃2) - n atan(l x̃2)):
  // |∂/∂x̃1| <= m k, |∂/∂x̃2| <= 1 + (m + n) l.
  const double lip = std::fmax(g.m * g.k, 1.0 + (g.m + g.n) * g.l);
  const double hl = step_s * lip;
  return std::fmax(kAgreementFloor, kAgreementSafety * hl * hl / 6.0);
}

double omega_difference_allowance(const OmegaSignal& w, double sample_period_s) {
  double scale = std::abs(w.f0);
  for (std::size_t j = 0; j < w.amplitude.size(); ++j) {
    scale += 2.0 * std::abs(w.amplitude[j]) / (2.0 * kPi * w.frequency_hz[j]);
  }
  const double k = kRoundingsBase + kRoundingsPerSinusoid * double(w.amplitude.size());
  return k * std::numeric_limits<double>::epsilon() * scale / sample_period_s;
}

void InnerReduce::add(const InnerLoopStats& s) {
  ++trajectories;
  samples += s.samples;
  outside += s.samples_outside_zeta0;
  if (s.m1 > m1) {
    m1 = s.m1;
    m1_at = s.m1_at;
  }
  m1_whole = std::fmax(m1_whole, s.m1_whole);
  alpha1_min_sampled = std::fmax(alpha1_min_sampled, s.alpha1_min_sampled);
  e_growth = std::fmax(e_growth, s.e_growth);
  omega_max = std::fmax(omega_max, s.omega_max);
  omega_rms_max = std::fmax(omega_rms_max, s.omega_rms);
  v3dot.merge(s.v3dot_outside);
  v3dot_closed.merge(s.v3dot_closed_outside);
  e1.merge(s.e1_max);
  e2.merge(s.e2_max);
  zeta.merge(s.zeta_max);
  finite = finite && s.finite;
  growing = growing || s.eso_growing;
}

void InnerReduce::add_omega_bound(double omega_max_of_run, double bound_with_allowance, long traj) {
  // A zero bound (every amplitude 0) makes f constant, whose difference is exactly 0.
  const double ratio =
      bound_with_allowance > 0.0
          ? omega_max_of_run / bound_with_allowance
          : (omega_max_of_run > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
  if (omega_bound_trajectory < 0 || ratio > omega_bound_ratio || std::isnan(ratio)) {
    omega_bound_ratio = ratio;
    omega_bound_at_worst = bound_with_allowance;
    omega_bound_trajectory = traj;
  }
}

void thm1_claims(std::vector<ClaimEntry>& out, const ErrorSystemStats& st,
                 const std::string& system, const std::string& axis, long trajectories,
                 const PositionAxisGains& g, double h, const LyapunovCheckOptions& o,
                 bool closed_loop) {
  const auto& names = closed_loop ? closed_position_state_names() : error_state_names();
  const std::string away = "no sample with max(|x~1|,|x~2|) > " + format_number(o.origin_radius);
  {
    ClaimEntry c = entry("thm1.V1-positive-definite", system, axis, trajectories, st.samples_away);
    c.unit = "m/s^2";
    c.statement =
        "V1 > 0 at every sampled state with max(|x~1|,|x~2|) > " + format_number(o.origin_radius);
    const double min_v = st.v_nonpositive.has() ? -st.v_nonpositive.key : kNaN;
    c.values["min_V1_away_from_origin"] = min_v;
    if (st.v_nonpositive.has() && st.v_nonpositive.key >= 0.0) {
      set_judgement(c, judge_above(min_v, 0.0, "0 (positive definiteness)"));
      c.counterexample = make_cx(st.v_nonpositive, names);
    } else if (!st.finite) {
      set_judgement(c, not_judged(kNonFiniteEvaluation));
    } else if (st.samples_away == 0) {
      set_judgement(c, vacuous(away));
    } else {
      set_judgement(c, judge_above(min_v, 0.0, "0 (positive definiteness)"));
    }
    c.plot_trajectory = st.v_nonpositive.trajectory;
    out.push_back(c);
  }
  {
    ClaimEntry c =
        entry("thm1.V1dot-closed-form-matches-differenced", system, axis, trajectories, st.samples);
    c.unit = "-";
    const double scale = st.max_abs_closed > 0.0 ? st.max_abs_closed : 1.0;
    const double rel = st.disagreement.has() ? st.disagreement.key / scale : 0.0;
    const double tol = v1_agreement_tolerance(g, h);
    c.statement =
        closed_loop
            ? "the proof's closed form of V1' (ideal attitude) predicts the central difference of "
              "V1 along the full loop: max |closed - differenced| / max |differenced| (holds "
              "within " +
                  format_number(tol) + ", approximately within " +
                  format_number(kClosedLoopAgreement) + ")"
            : "max |closed form V1' - central difference of V1| / max |V1'| along the RK4 "
              "trajectory <= " +
                  format_number(tol) + " (10 (hL)^2/6, the central-difference truncation bound)";
    c.values["relative_disagreement"] = rel;
    c.values["tolerance"] = tol;
    c.values["max_abs_disagreement"] = st.disagreement.has() ? st.disagreement.key : 0.0;
    c.values["scale_max_abs_V1dot"] = st.max_abs_closed;
    if (st.disagreement.has()) c.counterexample = make_cx(st.disagreement, names);
    if (!st.finite || !std::isfinite(rel)) {
      set_judgement(c, not_judged(kNonFiniteEvaluation));
    } else if (st.samples == 0) {
      set_judgement(c, vacuous("no sample"));
    } else {
      Judgement j = judge_at_most(rel, tol, "10 (hL)^2/6, the central-difference truncation bound");
      if (j.verdict == Verdict::kViolated && closed_loop && rel <= kClosedLoopAgreement) {
        j = judge_at_most(rel, kClosedLoopAgreement,
                          "half of V1''s scale along the run (the closed form assumes ideal "
                          "attitude)",
                          Verdict::kHoldsApproximately);
      }
      set_judgement(c, j);
    }
    c.plot_trajectory = st.disagreement.trajectory;
    out.push_back(c);
  }
  {
    ClaimEntry c = entry("thm1.V1dot-negative", system, axis, trajectories, st.samples_away);
    c.unit = "m/s^3";
    c.statement =
        closed_loop ? "V1' (central difference along the full loop) < 0 at every sample with "
                      "max(|x~1|,|x~2|) > " +
                          format_number(o.origin_radius) + " (holds-approximately: only outside " +
                          format_number(o.closed_loop_radius) +
                          "; margin = closed-loop radius - the radius outside which V1' < 0)"
                    : "V1' < 0 at every sampled state with max(|x~1|,|x~2|) > " +
                          format_number(o.origin_radius);
    const double vmax = st.vdot_max.has() ? st.vdot_max.key : kNaN;
    const double radius = st.vdot_nonneg_norm.has() ? st.vdot_nonneg_norm.key : 0.0;
    c.values["max_V1dot_away_from_origin"] = vmax;
    c.values["radius_outside_which_V1dot_negative"] = radius;
    if (!st.vdot_nonneg_norm.has()) {
      if (!st.finite) {
        set_judgement(c, not_judged(kNonFiniteEvaluation));
      } else if (st.samples_away == 0) {
        set_judgement(c, vacuous(away));
      } else {
        set_judgement(c, judge_below(vmax, 0.0, "0 (V1' negative away from the origin)"));
      }
      c.plot_trajectory = st.vdot_max.trajectory;
    } else if (closed_loop && radius <= o.closed_loop_radius) {
      c.unit = kMaxNormUnit;
      set_judgement(c, judge_at_most(radius, o.closed_loop_radius,
                                     "the closed-loop radius (inside it attitude lag may make V1' "
                                     ">= 0): V1' < 0 outside the measured radius",
                                     Verdict::kHoldsApproximately));
      c.counterexample = make_cx(st.vdot_nonneg_norm, names);
      c.plot_trajectory = st.vdot_nonneg_norm.trajectory;
    } else {
      // Ideal systems: the sample with the largest V'; full loop: the largest state with V' >= 0.
      const MaxTracker& w = closed_loop ? st.vdot_nonneg_norm : st.vdot_max;
      if (closed_loop) {
        c.unit = kMaxNormUnit;
        set_judgement(c, judge_at_most(radius, o.closed_loop_radius,
                                       "the closed-loop radius (inside it attitude lag may make "
                                       "V1' >= 0)"));
      } else {
        set_judgement(c, judge_below(vmax, 0.0, "0 (V1' negative away from the origin)"));
      }
      c.counterexample = make_cx(w, names);
      c.plot_trajectory = w.trajectory;
    }
    out.push_back(c);
  }
}

void thm2_claims(std::vector<ClaimEntry>& out, const InnerReduce& r, const std::string& system,
                 const std::string& axis, const AdrcAxisParams& p, const LyapunovCheckOptions& o,
                 double settle_s, const WorstCaseSummary* worst_case) {
  const double zeta0_star = condition23_zeta0(p.nlsef, r.m1);
  const double alpha1_min = condition23_alpha1_min(p.nlsef, r.m1, o.zeta0);
  const auto& names = inner_state_names();
  const std::string no_sample =
      "no sample after the settle time of " + format_number(settle_s) + " s";
  {
    ClaimEntry c = entry("thm2.condition-23", system, axis, r.trajectories, r.samples);
    c.unit = "(rad/s)^(1-sigma1)/s";
    c.statement = "alpha1 > M1/fal(zeta0) for zeta0 = " + format_number(o.zeta0) +
                  " rad/s, with M1 = max |v' + beta1 e1| measured after " +
                  format_number(settle_s) + " s on every trajectory (worst trajectory reported)";
    c.values["alpha1"] = p.nlsef.alpha1;
    c.values["M1_rad_s2"] = r.m1;
    c.values["M1_whole_run_rad_s2"] = r.m1_whole;
    c.values["zeta0_target_rad_s"] = o.zeta0;
    c.values["zeta0_star_rad_s"] = zeta0_star;
    c.values["zeta0_star_note"] =
        "the smallest zeta0 that (23) allows with the configured alpha1: fal(zeta0*) = M1/alpha1";
    c.values["alpha1_min_condition_23"] = alpha1_min;
    c.values["alpha1_min_condition_23_note"] =
        "M1/fal(zeta0): the paper's (23) for the target zeta0";
    c.values["alpha1_min_sampled"] = r.alpha1_min_sampled;
    c.values["alpha1_min_sampled_note"] =
        "smallest alpha1 for which the closed-form V3' < 0 at every sampled point with |zeta| > "
        "zeta0 (on these fixed trajectories; <= the (23) value since |v'+beta1 e1| <= M1)";
    if (worst_case != nullptr) {
      c.values["M1_largest_sampled_rad_s2"] = worst_case->m1_sampled;
      c.values["M1_largest_found_by_search_rad_s2"] = worst_case->search->m1;
      c.values["M1_note"] =
          "M1_rad_s2 is the larger of the two: the sampled trajectories and those of the "
          "worst-case search (--worst-case) are judged together";
      c.values["alpha1_min_condition_23_search"] =
          condition23_alpha1_min(p.nlsef, worst_case->search->m1, o.zeta0);
    }
    if (r.m1_at.has()) c.counterexample = make_cx(r.m1_at, names);
    if (r.samples == 0) {
      set_judgement(c, vacuous(no_sample));
    } else if (!r.finite) {
      set_judgement(c, not_judged(kNonFiniteEvaluation));
    } else {
      set_judgement(c, judge_above(p.nlsef.alpha1, alpha1_min, "M1/fal(zeta0), condition (23)"));
    }
    c.plot_trajectory = r.m1_at.trajectory;
    out.push_back(c);
  }
  {
    ClaimEntry c =
        entry("thm2.V3dot-negative-outside-zeta0", system, axis, r.trajectories, r.outside);
    c.unit = "rad^2/s^3";
    c.statement =
        "V3' (central difference of V3 = zeta^2/2 along the sampled loop) < 0 at every "
        "sample after " +
        format_number(settle_s) + " s with |zeta| > zeta0* = fal^-1(M1/alpha1) of its trajectory";
    c.values["samples_outside_zeta0_star"] = r.outside;
    const double vmax = r.v3dot.has() ? r.v3dot.key : kNaN;
    c.values["max_V3dot_differenced_outside"] = vmax;
    c.values["max_V3dot_closed_form_outside"] = r.v3dot_closed.has() ? r.v3dot_closed.key : kNaN;
    if (worst_case != nullptr) {
      c.values["samples_outside_zeta0_star_from_search"] = worst_case->search->outside;
      c.values["samples_outside_zeta0_star_sampled"] = r.outside - worst_case->search->outside;
    }
    if (r.v3dot.has()) c.counterexample = make_cx(r.v3dot, names);
    if (r.v3dot.has() && r.v3dot.key >= 0.0) {
      set_judgement(c, judge_below(vmax, 0.0, "0 (V3' negative outside zeta0*)"));
    } else if (!r.finite) {
      set_judgement(c, not_judged(kNonFiniteEvaluation));
    } else if (r.outside == 0) {
      set_judgement(
          c,
          vacuous("no sample had |zeta| > zeta0* after the settle time (zeta0* = " +
                  format_significant(zeta0_star, 4) + " rad/s is larger than every sampled |zeta|" +
                  (worst_case != nullptr ? ", also on the trajectories of the worst-case search)"
                                         : ")")));
    } else {
      set_judgement(c, judge_below(vmax, 0.0, "0 (V3' negative outside zeta0*)"));
    }
    c.plot_trajectory = r.v3dot.has() ? r.v3dot.trajectory : r.m1_at.trajectory;
    out.push_back(c);
  }
  {
    ClaimEntry c = entry("eso.errors", system, axis, r.trajectories, r.samples);
    c.unit = "-";
    c.statement = "the ESO errors e1 = z1 - x1, e2 = z2 - f stay finite and do not grow after " +
                  format_number(settle_s) +
                  " s (largest error of the last quarter <= 2x the largest before)";
    c.values["max_abs_e1_rad_s"] = r.e1.has() ? r.e1.key : kNaN;
    c.values["max_abs_e2_rad_s2"] = r.e2.has() ? r.e2.key : kNaN;
    c.values["growth_ratio"] = r.e_growth;
    if (r.e2.has()) c.counterexample = make_cx(r.e2, names);
    if (r.samples == 0) {
      set_judgement(c, vacuous(no_sample));
    } else if (!r.finite) {
      // Errors that overflow have grown without bound: a finding, not a failed evaluation.
      Judgement j;
      j.verdict = Verdict::kViolated;
      j.reason = "an ESO error or the drive became non-finite";
      set_judgement(c, j);
    } else {
      set_judgement(c, judge_at_most(r.e_growth, kEsoGrowthFactor,
                                     "growth factor 2 (last quarter against the rest)"));
    }
    c.plot_trajectory = r.e2.trajectory;
    out.push_back(c);
  }
}

ClaimEntry sampled_loop_bound_claim(const InnerLoopInvariantResult& cert,
                                    const InnerLoopInvariantOptions& co, const InnerReduce& r,
                                    const std::string& axis, const WorstCaseSummary* worst_case) {
  ClaimEntry c =
      entry("thm2.sampled-loop-bound", "ideal-inner-loop", axis, r.trajectories, r.samples);
  c.kind = "certificate";
  c.statement =
      "Theorem 2's conclusion for the loop as it runs (forward-Euler ESO, NLSEF on the sampled "
      "estimates, torque held over T = " +
      format_number(co.sample_period_s) +
      " s, b = b0): the errors are ultimately bounded for every "
      "|omega| <= " +
      format_number(co.omega_bound) +
      " rad/s^3 and |v'| <= " + format_significant(co.v_dot_bound, 6) +
      " rad/s^2 (a certified invariant set, invariant/inner_loop_invariant.h)";
  const char* names[3] = {"zeta_rad_s", "e1_rad_s", "e2_rad_s2"};
  nlohmann::json certified = nlohmann::json::object(), invariant = nlohmann::json::object(),
                 basin = nlohmann::json::object();
  for (int i = 0; i < 3; ++i) {
    certified[names[i]] = cert.ultimate_bounds[i];
    invariant[names[i]] = cert.invariant_bounds[i];
    basin[names[i]] = cert.basin_half_widths[i];
  }
  c.values["omega_bound_rad_s3"] = co.omega_bound;
  c.values["v_dot_bound_rad_s2"] = co.v_dot_bound;
  c.values["sample_period_s"] = co.sample_period_s;
  c.values["certificate_reason"] = cert.reason;
  c.values["spectral_radius_of_linear_part"] = cert.spectral_radius;
  if (cert.verdict == Verdict::kCertified) {
    c.values["certified_ultimate_bounds"] = certified;
    c.values["certified_after_samples"] = cert.ultimate_samples;
    c.values["invariant_set_bounds"] = invariant;
    c.values["basin_half_widths"] = basin;
    c.values["basin_enters_set_after_samples"] = cert.basin_samples;
  }
  const auto observed = [&](const InnerReduce& red) {
    nlohmann::json j = nlohmann::json::object();
    j[names[0]] = red.zeta.has() ? red.zeta.key : kNaN;
    j[names[1]] = red.e1.has() ? red.e1.key : kNaN;
    j[names[2]] = red.e2.has() ? red.e2.key : kNaN;
    return j;
  };
  c.values["largest_after_settle"] = observed(r);
  if (worst_case != nullptr && worst_case->search != nullptr) {
    c.values["largest_after_settle_searched"] = observed(*worst_case->search);
  }
  c.values["certificate_wall_time_s"] = cert.wall_time_s;
  Judgement j;
  j.verdict = cert.verdict;
  if (cert.verdict == Verdict::kCertified) {
    j.value = cert.ultimate_bounds[0];
    if (r.zeta.has() && r.zeta.key > 0.0) {
      c.values["certified_over_largest_zeta"] = cert.ultimate_bounds[0] / r.zeta.key;
    }
  } else if (cert.verdict == Verdict::kFalsified) {
    Counterexample cx;
    cx.state = {{"zeta_rad_s", cert.divergence_start[0]},
                {"e1_rad_s", cert.divergence_start[1]},
                {"e2_rad_s2", cert.divergence_start[2]}};
    cx.t_s = double(cert.divergence_samples) * co.sample_period_s;
    cx.value = cert.divergence_reached_lo[1];
    j.counterexample = cx;
    j.reason = cert.reason;
  } else {
    j.reason = cert.reason;
  }
  if (cert.verdict == Verdict::kCertified) {
    const auto largest = [&](const MaxTracker& m) {
      return m.has() ? format_significant(m.key, 4) : std::string("none");
    };
    c.note = "certified after " + std::to_string(cert.ultimate_samples) +
             " samples in S: |zeta| <= " + format_significant(cert.ultimate_bounds[0], 4) +
             " rad/s, |e1| <= " + format_significant(cert.ultimate_bounds[1], 4) +
             " rad/s, |e2| <= " + format_significant(cert.ultimate_bounds[2], 4) +
             " rad/s^2; largest after the settle time: " + largest(r.zeta) + " rad/s, " +
             largest(r.e1) + " rad/s, " + largest(r.e2) + " rad/s^2";
    if (worst_case != nullptr && worst_case->search != nullptr) {
      c.note += "; searched: " + largest(worst_case->search->zeta) + " rad/s, " +
                largest(worst_case->search->e1) + " rad/s, " + largest(worst_case->search->e2) +
                " rad/s^2";
    }
  } else {
    c.note = cert.reason;
  }
  set_judgement(c, j);
  return c;
}

ClaimEntry bounded_omega_claim(const InnerReduce& r, const std::string& system,
                               const std::string& axis, bool has_a_priori_bound) {
  ClaimEntry c = entry("thm2.bounded-omega", system, axis, r.trajectories, r.samples);
  c.unit = "-";
  c.kind = "assumption";
  c.statement = "omega = f' is bounded (Theorem 2, (15)): max |f'| by central difference of f";
  c.values["max_abs_omega_rad_s3"] = r.omega_max;
  c.values["max_rms_omega_rad_s3"] = r.omega_rms_max;
  if (!has_a_priori_bound) {
    set_judgement(c, not_judged("no a-priori bound on f' in the full closed loop: a finite run "
                                "shows only that the sampled f' was finite; its size is what M1 "
                                "and the ESO errors absorb"));
    return c;
  }
  c.statement += ", against the a-priori bound sum |A_j| of each trajectory's omega(t)";
  c.values["a_priori_bound_rad_s3"] = r.omega_bound_at_worst;
  c.values["max_ratio_to_a_priori_bound"] = r.omega_bound_ratio;
  if (r.samples == 0) {
    set_judgement(c, vacuous("no sample after the settle time"));
  } else {
    set_judgement(c, judge_at_most(r.omega_bound_ratio, 1.0,
                                   "1: max|f'| / (sum |A_j| + the rounding allowance of the "
                                   "central difference) on every trajectory"));
    if (r.omega_bound_trajectory >= 0) {
      Counterexample x;
      x.trajectory = r.omega_bound_trajectory;
      x.value = r.omega_bound_ratio;
      c.counterexample = x;
    }
  }
  return c;
}

ClaimEntry ideal_attitude_claim(const std::vector<ClosedLoopRun>& runs, int axis,
                                const PositionAxisGains& g, const LyapunovCheckOptions& o,
                                const std::string& controller) {
  static const char* const kPositionAxis[3] = {"x", "y", "z"};
  ErrorSystemStats st;
  MaxTracker acc;
  double acc_rms = 0.0;
  bool finite = true;
  for (const auto& run : runs) {
    st.merge(run.v1[axis]);
    acc.merge(run.accel_err_at[axis]);
    acc_rms = std::fmax(acc_rms, run.accel_err_rms[axis]);
    finite = finite && run.accel_finite[axis];
  }
  ClaimEntry c = entry("thm1.ideal-attitude", "closed-loop", kPositionAxis[axis], long(runs.size()),
                       st.samples);
  c.unit = "m/s^2";
  c.kind = "assumption";
  c.statement =
      "the realised acceleration equals the virtual control tau (Theorem 1 assumes ideal "
      "attitude): |actual accel - tau| along the full loop (" +
      controller + ") at most " + format_number(o.ideal_attitude_tolerance) +
      " x the saturation bound (m+n)pi/2 of (9)";
  const double sat = g.saturation_bound();
  const double threshold = o.ideal_attitude_tolerance * sat;
  const double dev = acc.has() ? acc.key : kNaN;
  c.values["max_abs_m_s2"] = dev;
  c.values["max_rms_m_s2"] = acc_rms;
  c.values["saturation_bound_m_s2"] = sat;
  c.values["tolerance_fraction_of_saturation_bound"] = o.ideal_attitude_tolerance;
  c.values["threshold_m_s2"] = threshold;
  if (acc.has()) c.counterexample = make_cx(acc, closed_position_state_names());
  if (!finite || !st.finite) {
    set_judgement(c, not_judged(kNonFiniteEvaluation));
  } else if (!acc.has()) {
    set_judgement(c, vacuous("no sample with a central difference of the velocity"));
  } else {
    set_judgement(c, judge_at_most(dev, threshold,
                                   format_number(o.ideal_attitude_tolerance) +
                                       " x (m+n)pi/2: beyond it the realised acceleration need "
                                       "not have the sign of a saturated demand",
                                   Verdict::kHoldsApproximately));
  }
  c.plot_trajectory = acc.trajectory;
  return c;
}

ClaimEntry exact_b0_ideal_claim(const std::string& axis, long trajectories,
                                double max_relative_mismatch) {
  ClaimEntry c = entry("thm2.exact-b0", "ideal-inner-loop", axis, trajectories, 0);
  c.unit = "-";
  c.kind = "assumption";
  c.statement = "the plant gain equals b0 (b_true = b0 * scale, scale from --box inner.b_scale)";
  c.values["max_relative_mismatch"] = max_relative_mismatch;
  set_judgement(c, judge_at_most(max_relative_mismatch, kExactB0RelTol,
                                 "1e-12 (rounding of the scenario's decimal values)"));
  return c;
}

ClaimEntry exact_b0_closed_claim(const std::string& axis, long trajectories, double b0,
                                 double plant_inertia_kg_m2) {
  ClaimEntry c = entry("thm2.exact-b0", "closed-loop", axis, trajectories, 0);
  c.unit = "-";
  c.kind = "assumption";
  const double inv_i = 1.0 / plant_inertia_kg_m2;
  const double rel = b0 / inv_i - 1.0;
  c.statement =
      "b0 equals the plant's 1/I of this axis (including the scenario's inertia mismatch)";
  c.values["b0"] = b0;
  c.values["plant_inverse_inertia"] = inv_i;
  c.values["b0_times_I"] = b0 * plant_inertia_kg_m2;
  c.values["relative_mismatch"] = rel;
  set_judgement(c, judge_at_most(std::abs(rel), kExactB0RelTol,
                                 "1e-12 (rounding of the scenario's decimal values)"));
  return c;
}

ClaimEntry eso_condition_claim(const std::string& axis, const EsoGains& g) {
  ClaimEntry c = entry("eso.condition", "gains", axis, 0, 0);
  c.unit = "rad^0.5/s^2.5";
  c.statement =
      "beta2 > (3/4) beta1^2 on the configured ESO gains (the sufficient condition quoted from "
      "[30] after (19))";
  const double bound = eso_condition_bound(g.beta1);
  c.values["beta1"] = g.beta1;
  c.values["beta2"] = g.beta2;
  c.values["three_quarters_beta1_squared"] = bound;
  c.values["ratio_beta2_over_bound"] = g.beta2 / bound;
  set_judgement(c, judge_above(g.beta2, bound, "(3/4) beta1^2"));
  Counterexample x;
  x.state = {{"beta1", g.beta1}, {"beta2", g.beta2}};
  x.value = eso_condition_margin(g);
  c.counterexample = x;
  c.note =
      "a sufficient condition only: proofs/eso_condition.md shows that for omega = 0 the "
      "error system (18)-(19) is globally asymptotically stable for every beta1, beta2 > 0";
  return c;
}

ClaimEntry no_divergence_claim(const std::vector<ClosedLoopRun>& runs, long first_index,
                               double horizon_s) {
  ClaimEntry c = entry("sim.no-divergence", "closed-loop", "all", long(runs.size()), 0);
  c.statement = "every closed-loop run stays inside the scenario's divergence bounds for " +
                format_number(horizon_s) + " s";
  c.verdict = Verdict::kHolds;
  for (std::size_t j = 0; j < runs.size(); ++j) {
    c.samples += runs[j].samples;
    if (runs[j].diverged && c.verdict == Verdict::kHolds) {
      c.verdict = Verdict::kViolated;
      Counterexample x;
      x.trajectory = first_index + long(j);
      x.t_s = runs[j].diverged_at_s;
      c.note = runs[j].reason;
      c.values["diverged_cause"] = runs[j].cause;
      c.counterexample = x;
      c.plot_trajectory = first_index + long(j);
    }
  }
  return c;
}

}  // namespace qc
