// SPDX-License-Identifier: MIT
#include "quadcert/certify/inner_loop_invariant_condition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/mpfi_interval.h"

namespace qc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kName = "inner-loop-invariant";

/// Defaults of the own keys. W = 300 rad/s³ is falsify inner-loop's bound (issue 17's second
/// W); v constant (V' = 0) and D = 0 (b = b0 exactly needs no bound on f; see the header for
/// why the scenario's b = 1/I needs D > 0).
///
/// X0 and B, measured at Table 2 roll (paper-sim: β1 = 1400, β2 = 29000, b0 = 500,
/// α1 = 15, δ1 = δ2 = 0.01, T = 1 ms; W = 300, D = 100; the test
/// Table2RollIsCertifiedAtOneMillisecond prints the margins):
///  - X0 = (0.01 rad/s, 0.001 rad/s, 1 rad/s²): a rate tracking error of 0.01 rad/s
///    (0.6 deg/s), an observer rate error of δ1/10 and a disturbance estimate error of
///    1 rad/s² (0.002 N·m on I = 2e-3 kg·m²): the errors of a loop near hover after a small
///    step, not the worst possible ones. A basin ten times larger, (0.1, 0.01, 10), is
///    certified at the point (reach (0.243, 0.0149, 14.6)) but not over boxes of gains of a
///    few per cent (the enclosures of F^k(X0) over the box then never nest), which would leave
///    the presets' maps undecided.
///  - B = (0.2 rad/s, 0.01 rad/s, 10 rad/s²): the reach bounds certified from X0 at the point
///    are (0.0268, 0.00163, 1.66) (e1 and e2 grow beyond X0 in the transient), so the margins
///    are 0.173, 0.0084 and 8.34 (B is 7.5, 6.1 and 6.0 times the reach).
struct InnerLoopInvariantDefaults {
  double omega_bound = 300.0;
  double v_dot_bound = 0.0;
  double f_bound = 0.0;
  std::array<double, 3> bound{0.2, 0.01, 10.0};
  std::array<double, 3> basin{0.01, 0.001, 1.0};
};

/// Most samples a refutation trajectory is followed (the engine's default is 200000): a
/// trajectory that has not left B by then leaves the box undecided.
constexpr long kMaxRefutationSamples = 20000;
/// Most image enclosures of the basin iteration (the engine's default is 3000). A box whose
/// enclosures never nest runs until this budget is spent, which dominated the run time; the
/// certified boxes of the (β1, β2) preset nest within it: its map is the same leaf for leaf
/// at 60 and at 120 (engine of a60b970: 3935 boxes, 54.93 % certified; 94.5 s against 250 s; the
/// mean-value form in the gains certifies the same 54.93 %), while 40 loses a
/// few (54.74 %). Points near the stability boundary need more (52 at β1 = 2100), where the
/// reach exceeds B anyway.
constexpr int kMaxIterations = 60;

std::string range_text(const Interval& x) {
  return x.degenerate() ? format_number(x.lo())
                        : "[" + format_number(x.lo()) + ", " + format_number(x.hi()) + "]";
}

const char* const kErrorNames[3] = {"zeta", "e1", "e2"};

/// The inertia key of an attitude axis.
std::string inertia_key(const std::string& axis) {
  const char* c = axis == "roll" ? "x" : axis == "pitch" ? "y" : "z";
  return std::string("vehicle.inertia_") + c + "_kg_m2";
}

BoxDecision with_margins(Verdict v, std::vector<Interval> margins) {
  BoxDecision d;
  d.verdict = v;
  d.margins = std::move(margins);
  d.worst_margin_lo = kInf;
  for (const auto& m : d.margins) d.worst_margin_lo = std::min(d.worst_margin_lo, m.lo());
  return d;
}

/// The margin enclosure [lo, B − X0] with lo a lower bound (−inf: none): sup_k |x_i[k]| >= X0_i
/// since x[0] ranges over X0.
Interval margin_from(double lo, double b, double x0) {
  const double hi = (Interval(b) - Interval(x0)).hi();
  return Interval(std::min(lo, hi), hi);
}

}  // namespace

std::map<std::string, double> inner_loop_invariant_defaults() {
  const InnerLoopInvariantDefaults d;
  return {{kIliOmegaBoundKey, d.omega_bound}, {kIliVDotBoundKey, d.v_dot_bound},
          {kIliFBoundKey, d.f_bound},         {kIliZetaBoundKey, d.bound[0]},
          {kIliE1BoundKey, d.bound[1]},       {kIliE2BoundKey, d.bound[2]},
          {kIliBasinZetaKey, d.basin[0]},     {kIliBasinE1Key, d.basin[1]},
          {kIliBasinE2Key, d.basin[2]}};
}

InnerLoopInvariantCondition::InnerLoopInvariantCondition(std::string axis)
    : axis_(std::move(axis)),
      period_(in_.scenario_key(kSamplePeriodKey, "s")),
      eso_(EsoGainSlots::declare(in_, axis_, EsoGainInputs::kAll)),
      b0_(in_.scenario_key(attitude_key(axis_, "b0"), "1/(kg m^2)")),
      alpha1_(in_.scenario_key(attitude_key(axis_, "alpha1"), "(rad/s)^(1-sigma1)/s")),
      sigma1_(in_.scenario_key(attitude_key(axis_, "sigma1"), "-")),
      delta2_(in_.scenario_key(attitude_key(axis_, "delta2"), "rad/s")),
      inertia_(in_.scenario_key(inertia_key(axis_), "kg m^2")),
      omega_(in_.condition_key(kIliOmegaBoundKey, "rad/s^3")),
      v_dot_(in_.condition_key(kIliVDotBoundKey, "rad/s^2")),
      f_bound_(in_.condition_key(kIliFBoundKey, "rad/s^2")),
      bound_{in_.condition_key(kIliZetaBoundKey, "rad/s"),
             in_.condition_key(kIliE1BoundKey, "rad/s"),
             in_.condition_key(kIliE2BoundKey, "rad/s^2")},
      basin_{in_.condition_key(kIliBasinZetaKey, "rad/s"),
             in_.condition_key(kIliBasinE1Key, "rad/s"),
             in_.condition_key(kIliBasinE2Key, "rad/s^2")} {}

std::string InnerLoopInvariantCondition::claim() const {
  return "the sampled inner (rate) loop of " + axis_ +
         " as it runs (forward-Euler fal-ESO (16)-(17), NLSEF (20) on the sampled estimates, "
         "torque held over T, plant b = 1/I): every trajectory of its errors (zeta, e1, e2) "
         "from the basin box |x_i| <= inner_loop_invariant.basin_*, under every |omega| <= "
         "omega_bound, |v'| <= v_dot_bound (and |f| <= f_bound when b != b0), stays in "
         "|x_i| <= inner_loop_invariant.{zeta,e1,e2}_bound at every sample (a positively "
         "invariant set containing the basin lies inside the bound); falsified where a "
         "validated trajectory from the basin leaves the bound. The PD outer loop (24) is not "
         "part of the map: kp and T_D are not read";
}

std::vector<MarginSpec> InnerLoopInvariantCondition::margin_specs() const {
  std::vector<MarginSpec> m;
  for (int i = 0; i < 3; ++i) {
    const std::string e = kErrorNames[i];
    m.push_back({e + "_bound_minus_reach",
                 e + "_bound - sup over k, the basin, the inputs and the box of |" + e + "[k]|",
                 true});
  }
  return m;
}

void InnerLoopInvariantCondition::check_values(const std::vector<Interval>& v) const {
  const InputValues<Interval> in(v);
  const std::string n = kName;
  const auto fixed = [&](InputSlot s) { fixed_input_value(in[s], n, key(s)); };
  const auto positive = [&](InputSlot s, const std::string& why) {
    if (!(in[s].lo() > 0.0)) {
      throw InvalidInput(n + ": " + key(s) + " = " + range_text(in[s]) + ": must be > 0" + why);
    }
  };
  const auto exponent = [&](InputSlot s) {
    fixed(s);
    if (!(in[s].lo() > 0.0 && in[s].lo() <= 1.0)) {
      throw InvalidInput(n + ": " + key(s) + " = " + range_text(in[s]) + ": must lie in (0, 1]");
    }
  };
  exponent(*eso_.alpha);
  exponent(sigma1_);
  for (const InputSlot s :
       {period_, eso_.beta1, eso_.beta2, *eso_.delta1, b0_, alpha1_, delta2_, inertia_}) {
    positive(s, "");
  }
  for (const InputSlot s : {omega_, v_dot_, f_bound_}) {
    fixed(s);
    if (!(in[s].lo() >= 0.0) || !std::isfinite(in[s].lo())) {
      throw InvalidInput(n + ": " + key(s) + " = " + range_text(in[s]) +
                         ": must be a finite value >= 0");
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (const InputSlot s : {bound_[std::size_t(i)], basin_[std::size_t(i)]}) {
      fixed(s);
      if (!(in[s].lo() > 0.0) || !std::isfinite(in[s].lo())) {
        throw InvalidInput(n + ": " + key(s) + " = " + range_text(in[s]) +
                           ": must be a finite value > 0");
      }
    }
  }
  const Interval b = Interval(1.0) / in[inertia_];
  const bool exact_b0 = b.degenerate() && in[b0_].degenerate() && b.lo() == in[b0_].lo();
  if (!exact_b0 && !(in[f_bound_].lo() > 0.0)) {
    throw InvalidInput(n + ": " + key(f_bound_) + " = " + range_text(in[f_bound_]) +
                       ": must be > 0 when the plant's b = 1/" + key(inertia_) + " = " +
                       range_text(b) + " and " + key(b0_) + " = " + range_text(in[b0_]) +
                       " are not one fixed equal value (the loop then depends on f itself)");
  }
}

InnerLoopInvariantProblem InnerLoopInvariantCondition::problem(
    const std::vector<Interval>& v) const {
  const InputValues<Interval> in(v);
  InnerLoopInvariantProblem p;
  InnerLoopInvariantOptions& o = p.options;
  // o.params, o.b_true and o.sample_period_s are not used by the box overload (they keep
  // their defaults, which validate() accepts).
  o.omega_bound = in[omega_].lo();
  o.v_dot_bound = in[v_dot_].lo();
  o.f_bound = in[f_bound_].lo();
  for (std::size_t i = 0; i < 3; ++i) {
    o.basin_half_widths[i] = in[basin_[i]].lo();
    o.divergence_bound[i] = in[bound_[i]].lo();
    p.bound[i] = in[bound_[i]].lo();
  }
  o.basin_retries = 0;  // X0 is part of the claim
  o.stop_at_first_invariant = true;
  o.ultimate_bound = false;
  o.max_refutation_samples = kMaxRefutationSamples;
  o.max_iterations = kMaxIterations;
  // The defaults' f_bound rule (validate) compares the unused point params with b_true.
  o.b_true = o.params.eso.b0;

  InnerLoopGainBox& g = p.box;
  g.params.eso = eso_.read(in);
  g.params.eso.b0 = in[b0_];
  g.params.nlsef.alpha1 = in[alpha1_];
  g.params.nlsef.sigma1 = in[sigma1_];
  g.params.nlsef.delta2 = in[delta2_];
  g.b_true = Interval(1.0) / in[inertia_];
  g.sample_period_s = in[period_];
  return p;
}

BoxDecision InnerLoopInvariantCondition::decide_impl(const std::vector<Interval>& v,
                                                     InnerLoopInvariantResult* certified,
                                                     InnerLoopInvariantProblem* problem_out) const {
  check_values(v);
  const InnerLoopInvariantProblem p = problem(v);
  if (problem_out != nullptr) *problem_out = p;
  const auto& x0 = p.options.basin_half_widths;
  const auto& b = p.bound;
  std::vector<Interval> unknown;
  for (std::size_t i = 0; i < 3; ++i) unknown.push_back(margin_from(-kInf, b[i], x0[i]));
  // X0 outside B: x[0] at a corner of X0 is outside B (margin_from's upper end < 0).
  for (const auto& m : unknown) {
    if (m.hi() < 0.0) return with_margins(Verdict::kFalsified, unknown);
  }

  try {
    const InnerLoopInvariantResult r = certify_inner_loop_invariant(p.options, p.box);
    // The engine stops at an interrupt with verdict undecided: that is no decision of the box,
    // and a checkpoint must not record it as one (the chunk is dropped instead).
    throw_if_interrupted();
    if (r.verdict == Verdict::kCertified) {
      std::vector<Interval> m;
      bool all = true;
      for (std::size_t i = 0; i < 3; ++i) {
        // reach_bounds is the hull of the basin box and the enclosures of F^k(X0): never
        // below X0. Below it the certificate does not say what the contract says; decide
        // nothing.
        if (!(r.reach_bounds[i] >= x0[i])) {
          return with_margins(Verdict::kUndecided, unknown);
        }
        m.push_back(margin_from((Interval(b[i]) - Interval(r.reach_bounds[i])).lo(), b[i], x0[i]));
        all = all && m.back().lo() > 0.0;
      }
      if (all) {
        if (certified != nullptr) *certified = r;
        return with_margins(Verdict::kCertified, m);
      }
      unknown = m;  // reach above B somewhere: try to refute
    }
  } catch (const NumericalFailure&) {
    // undecided below (the refutation may still decide it)
  }

  const auto refuted = [](const InnerLoopInvariantProblem& q, std::vector<Interval>* margins) {
    try {
      const InnerLoopInvariantResult r = refute_inner_loop_bound(q.options, q.box);
      throw_if_interrupted();
      if (r.verdict != Verdict::kFalsified) return false;
      bool outside = false;
      for (std::size_t i = 0; i < 3; ++i) {
        // |x_i| >= reached_lo_i at that sample: the margin B_i − sup_k |x_i[k]| is at most this.
        const double hi = (Interval(q.bound[i]) - Interval(r.divergence_reached_lo[i])).hi();
        outside = outside || hi < 0.0;
        if (margins != nullptr) {
          const Interval& old = (*margins)[i];
          (*margins)[i] = Interval(-kInf, std::min(old.hi(), hi));
        }
      }
      return outside;
    } catch (const NumericalFailure&) {
      return false;
    }
  };
  std::vector<Interval> m = unknown;
  if (!refuted(p, &m)) return with_margins(Verdict::kUndecided, unknown);
  // The branch and bound requires a falsified box's midpoint to be falsified by decide()
  // (certify/region.h). The midpoint cannot be certified (the box's refutation covers it), so
  // decide() falsifies it when this refutation also works there; if not, the box is left
  // undecided.
  const bool is_point =
      std::all_of(v.begin(), v.end(), [](const Interval& x) { return x.degenerate(); });
  if (!is_point) {
    std::vector<Interval> mid;
    for (const auto& x : v) mid.emplace_back(x.mid());
    if (!refuted(problem(mid), nullptr)) return with_margins(Verdict::kUndecided, unknown);
  }
  return with_margins(Verdict::kFalsified, m);
}

BoxDecision InnerLoopInvariantCondition::decide(const std::vector<Interval>& v) const {
  return decide_impl(v, nullptr, nullptr);
}

BoxDecision InnerLoopInvariantCondition::decide(const std::vector<MpfiInterval>& v) const {
  std::vector<Interval> iv;
  long bits = MpfiInterval::kDoublePrecisionBits;
  for (const auto& x : v) {
    iv.push_back(x.to_interval());
    bits = std::max(bits, x.precision());
  }
  InnerLoopInvariantResult r;
  InnerLoopInvariantProblem p;
  BoxDecision d = decide_impl(iv, &r, &p);
  if (d.verdict != Verdict::kCertified) return d;
  if (!recheck_inner_loop_invariant(p.options, p.box, r, bits)) d.verdict = Verdict::kUndecided;
  return d;
}

std::vector<double> InnerLoopInvariantCondition::evaluate(const std::vector<double>& v) const {
  const std::vector<Interval> iv(v.begin(), v.end());
  const BoxDecision d = decide(iv);
  std::vector<double> out;
  for (const auto& m : d.margins) {
    // Certified: the certified lower bound B − reach; falsified: the upper bound from the
    // refutation; undecided: nothing is known at this point.
    out.push_back(d.verdict == Verdict::kCertified   ? m.lo()
                  : d.verdict == Verdict::kFalsified ? m.hi()
                                                     : kNaN);
  }
  return out;
}

std::vector<Interval> InnerLoopInvariantCondition::evaluate(const std::vector<Interval>& v) const {
  return decide(v).margins;
}

std::vector<MpfiInterval> InnerLoopInvariantCondition::evaluate(
    const std::vector<MpfiInterval>& v) const {
  long bits = MpfiInterval::kDoublePrecisionBits;
  for (const auto& x : v) bits = std::max(bits, x.precision());
  std::vector<MpfiInterval> out;
  for (const auto& m : decide(v).margins) out.emplace_back(m, bits);
  return out;
}

std::map<std::string, double> InnerLoopInvariantCondition::summarize(
    const std::vector<std::vector<Interval>>& values, const std::vector<Verdict>& verdicts,
    const std::vector<bool>& touches) const {
  (void)touches;
  std::map<std::string, double> out;
  if (values.empty()) return out;
  double certified = 0, falsified = 0, undecided = 0;
  for (const Verdict v : verdicts) {
    certified += v == Verdict::kCertified;
    falsified += v == Verdict::kFalsified;
    undecided += v == Verdict::kUndecided;
  }
  out["certified_leaves"] = certified;
  out["falsified_leaves"] = falsified;
  out["undecided_leaves"] = undecided;
  // The centre of the box of the leaves: one engine run with the ultimate bound (step 5).
  std::vector<Interval> centre;
  for (std::size_t k = 0; k < values[0].size(); ++k) {
    double lo = kInf, hi = -kInf;
    for (const auto& leaf : values) {
      lo = std::min(lo, leaf[k].lo());
      hi = std::max(hi, leaf[k].hi());
    }
    centre.emplace_back(0.5 * (lo + hi));
  }
  try {
    check_values(centre);
    InnerLoopInvariantProblem p = problem(centre);
    p.options.ultimate_bound = true;
    const InnerLoopInvariantResult r = certify_inner_loop_invariant(p.options, p.box);
    out["centre_certified"] = r.verdict == Verdict::kCertified ? 1.0 : 0.0;
    out["centre_spectral_radius"] = r.spectral_radius;
    if (r.verdict == Verdict::kCertified) {
      for (std::size_t i = 0; i < 3; ++i) {
        const std::string e = kErrorNames[i];
        out["centre_reach_" + e] = r.reach_bounds[i];
        out["centre_invariant_" + e] = r.invariant_bounds[i];
        out["centre_ultimate_" + e] = r.ultimate_bounds[i];
      }
      out["centre_ultimate_samples"] = double(r.ultimate_samples);
    }
  } catch (const std::exception&) {
    out["centre_certified"] = 0.0;
  }
  return out;
}

std::unique_ptr<Condition> make_inner_loop_invariant_condition(const std::string& axis) {
  return std::make_unique<InnerLoopInvariantCondition>(axis);
}

}  // namespace qc
