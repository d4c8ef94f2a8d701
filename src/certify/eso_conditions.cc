// SPDX-License-Identifier: MIT
#include "quadcert/certify/eso_conditions.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "quadcert/certify/condition_inputs.h"
#include "quadcert/control/eso.h"
#include "quadcert/core/error.h"
#include "quadcert/core/mpfi_interval.h"

namespace qc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The largest power of two <= x (x > 0): scaling by it is exact in binary floating point.
double power_of_two_at_most(double x) {
  int exp = 0;
  std::frexp(x, &exp);  // x = f·2^exp, f in [0.5, 1)
  return std::ldexp(1.0, exp - 1);
}

/// Lower end of a scalar (the value of a double).
template <class S>
double lower(const S& x) {
  if constexpr (IntervalScalar<S>) {
    return x.lo();
  } else {
    return x;
  }
}

/// A margin that decides nothing: NaN on double, the whole line on an interval scalar.
template <class S>
S unknown_margin() {
  if constexpr (std::is_same_v<S, Interval>) {
    return Interval(-kInf, kInf);
  } else if constexpr (std::is_same_v<S, MpfiInterval>) {
    return MpfiInterval(-kInf, kInf, MpfiInterval::kDoublePrecisionBits);
  } else {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

/// The 2×2 linear-region error map A of the forward-Euler ESO: the one error map
/// (eso_error_euler_step, ω = 0) evaluated on ε·(unit vector), divided by ε, column by column,
/// with ε a power of two inside the linear region for every δ1 of the box (so fal is linear
/// there and the scaling is exact). Needs δ1 > 0 on the whole box.
template <class S>
std::array<std::array<S, 2>, 2> linear_region_map(const EsoGainsOf<S>& g, const S& t) {
  const double eps = power_of_two_at_most(lower(g.delta1));
  const S e(eps), zero(0.0), inv_eps(1.0 / eps);
  const auto c0 = eso_error_euler_step(g, t, e, zero, zero);
  const auto c1 = eso_error_euler_step(g, t, zero, e, zero);
  return {{{S(c0[0] * inv_eps), S(c1[0] * inv_eps)}, {S(c0[1] * inv_eps), S(c1[1] * inv_eps)}}};
}

/// The Jury margins of the linear-region map A (linear_region_map): 1 - det A, 1 + det A,
/// p(1) = (1 - A00)(1 - A11) - A01·A10 and p(-1) = (1 + A00)(1 + A11) - A01·A10 of
/// p(λ) = λ² - tr·λ + det. All four > 0 iff ρ(A) < 1. Each one < 0 implies an eigenvalue of
/// modulus > 1: p(1) < 0 a real root > 1, p(-1) < 0 a real root < -1 (p → +∞ at ±∞), and
/// |det| = |λ1·λ2| > 1 one of modulus > 1. Needs δ1 > 0 on the whole box.
template <class S>
std::array<S, 4> jury_margins(const EsoGainsOf<S>& g, const S& t) {
  const auto a = linear_region_map(g, t);
  const S det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
  return {S(1.0) - det, S(1.0) + det, (S(1.0) - a[0][0]) * (S(1.0) - a[1][1]) - a[0][1] * a[1][0],
          (S(1.0) + a[0][0]) * (S(1.0) + a[1][1]) - a[0][1] * a[1][0]};
}

/// The names and meanings of jury_margins, with a suffix ("_roll", "_linear_part").
std::vector<MarginSpec> jury_margin_specs(const std::string& suffix) {
  return {{"one_minus_det" + suffix, "1 - det A", true},
          {"one_plus_det" + suffix, "1 + det A", true},
          {"p_at_1" + suffix, "p(1) = (1 - A00)(1 - A11) - A01 A10", true},
          {"p_at_minus_1" + suffix, "p(-1) = (1 + A00)(1 + A11) - A01 A10", true}};
}

/// eso-condition: β2 > ¾·β1² on every configured axis.
class EsoConditionCondition : public TemplatedCondition<EsoConditionCondition> {
 public:
  explicit EsoConditionCondition(const std::vector<std::string>& axes) : axes_(axes) {
    for (const auto& a : axes_)
      gains_.push_back(EsoGainSlots::declare(in_, a, EsoGainInputs::kBetas));
  }
  std::string name() const override { return "eso-condition"; }
  std::string claim() const override {
    return "beta2 > (3/4) beta1^2: the sufficient condition for the ESO (16)-(17) quoted after "
           "(19) from [30]; a certificate says only that the quoted inequality holds on the box";
  }
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
  std::vector<MarginSpec> margin_specs() const override {
    std::vector<MarginSpec> m;
    for (const auto& a : axes_)
      m.push_back({"beta2_minus_bound_" + a, "beta2 - 0.75 beta1^2", true});
    return m;
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    const InputValues<S> in(v);
    std::vector<S> out;
    for (const auto& axis : gains_) out.push_back(eso_condition_margin(axis.read(in)));
    return out;
  }

 private:
  std::vector<std::string> axes_;
  InputList in_;
  std::vector<EsoGainSlots> gains_;  ///< per axis of axes_
};

/// eso-linear-discrete: the forward-Euler ESO error map at period T in fal's linear region has
/// spectral radius < 1, by the Jury conditions on its characteristic polynomial
/// p(λ) = λ² - tr·λ + det:  1 - det > 0, 1 + det > 0, p(1) > 0, p(-1) > 0 (equivalent to
/// |det| < 1 and |tr| < 1 + det).
class EsoLinearDiscreteCondition : public TemplatedCondition<EsoLinearDiscreteCondition> {
 public:
  explicit EsoLinearDiscreteCondition(const std::vector<std::string>& axes)
      : axes_(axes), period_(in_.scenario_key(kSamplePeriodKey, "s")) {
    for (const auto& a : axes_)
      gains_.push_back(EsoGainSlots::declare(in_, a, EsoGainInputs::kAll));
  }
  std::string name() const override { return "eso-linear-discrete"; }
  std::string claim() const override {
    return "the ESO (16)-(17) as it runs (forward Euler at T) is stable in fal's linear region "
           "|e1| <= delta1: spectral radius of the error map (18)-(19) < 1 (Jury). A certificate "
           "covers small errors only (eso-discrete-roa goes beyond)";
  }
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
  std::vector<MarginSpec> margin_specs() const override {
    std::vector<MarginSpec> m;
    for (const auto& a : axes_) {
      for (auto& spec : jury_margin_specs("_" + a)) m.push_back(std::move(spec));
    }
    return m;
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    const InputValues<S> in(v);
    const S& t = in[period_];
    std::vector<S> out;
    for (const auto& axis : gains_) {
      const EsoGainsOf<S> g = axis.read(in);
      if (!(lower(g.delta1) > 0.0)) {
        // No linear region on this box (δ1 = 0 is in it): nothing to decide here.
        for (int k = 0; k < 4; ++k) out.push_back(unknown_margin<S>());
        continue;
      }
      for (auto& m : jury_margins(g, t)) out.push_back(std::move(m));
    }
    return out;
  }

 private:
  std::vector<std::string> axes_;
  InputList in_;
  InputSlot period_;
  std::vector<EsoGainSlots> gains_;  ///< per axis of axes_
};

/// Steps of the nonlinear error map the witness trajectory of an unstable linear part may take
/// before it leaves the box of errors, and the precisions [bits] of its MPFI re-check.
constexpr int kWitnessMaxSteps = 10000;
/// The precision [bits] of the MPFI re-check of an unstable linear part (as --recheck).
constexpr long kJuryRecheckPrecisionBits = 113;
constexpr long kWitnessFirstPrecisionBits = 128;
constexpr long kWitnessLastPrecisionBits = 1 << 15;
/// The witness starts at δ1·2^-20 along the unstable direction: deep inside the linear strip.
constexpr double kWitnessStartFraction = 1.0 / 1048576.0;

/// eso-discrete-roa: with ω = 0, V(e) = eᵀPe (P from AᵀPA - P = -Q of the linear-region map A,
/// Q = diag(1, T²)) decreases along the nonlinear forward-Euler error map F:
/// ΔV = V(e + T·d) - V(e) = 2T·eᵀPd + T²·dᵀPd < 0 with d = eso_error_rhs(e, ω = 0). The box
/// dimensions are the errors (eso_discrete_roa.e1_rad_s, eso_discrete_roa.e2_rad_s2); the
/// gains and T are fixed values. The claim at a point e: e lies in a sublevel set {V < c} on
/// which V strictly decreases along F, hence in a region of attraction of the asymptotically
/// stable fixed point e = 0. A box with ΔV >= 0 over all of it fails that claim (falsified by
/// the margin, as the rule of certify/condition.h says).
///
/// Margins: minus_delta_v = V(e) - V(F(e)), and the four Jury margins of A (jury_margins,
/// suffix "_linear_part"); a box is certified only when all five are > 0. Boxes inside fal's
/// linear strip |e1| <= δ1 are certified by the linear argument (ΔV = eᵀ(AᵀPA - P)e < 0, with
/// AᵀPA - P ≺ 0 and P ≻ 0 checked in interval arithmetic; minus_delta_v reported as [0, 0]).
/// The summary's certified_level c* is the largest c such that every leaf meeting {V < c} is
/// certified and inside the box: {V < c*} is then a certified region of attraction of e = 0
/// (forward invariant, V strictly decreasing).
///
/// Falsified: some Jury margin of A has an upper bound < 0 (in Interval and again in MPFI at
/// 113 bits), so A has an eigenvalue of modulus > 1. Since δ1 > 0, fal is linear on
/// |e1| <= δ1 and F equals A exactly on that strip, a neighbourhood of 0. Then e = 0 is not
/// Lyapunov stable: for x0 = ε·v (v an eigenvector of the eigenvalue |λ| > 1 if real, any
/// x0 != 0 if the pair is complex, |λ|² = det > 1), F^k(x0) = A^k(x0) while it stays in the
/// ball of radius δ1, and |A^k x0| grows without bound, so it leaves that ball for every ε > 0
/// (the theorem for a C¹ map, an eigenvalue of the Jacobian at a fixed point outside the unit
/// circle makes the fixed point unstable, gives the same; here F is even exactly linear near
/// 0). A set {V < c} on which V (or any positive definite function) strictly decreases would
/// make e = 0 asymptotically stable, so no point lies in such a set and no set is a region of
/// attraction of a stable e = 0: every box is falsified, whatever its errors. (Attraction without
/// stability is not excluded by this argument.) The summary adds a witness: a trajectory of F from
/// a small error along the unstable direction that leaves the box of errors of the run, re-checked
/// in MPFI (witness_*).
class EsoDiscreteRoaCondition : public TemplatedCondition<EsoDiscreteRoaCondition> {
 public:
  explicit EsoDiscreteRoaCondition(const std::string& axis)
      : period_(in_.scenario_key(kSamplePeriodKey, "s")),
        gains_(EsoGainSlots::declare(in_, axis, EsoGainInputs::kAll)),
        e1_(in_.condition_key(kEsoDiscreteRoaE1Key, "rad/s")),
        e2_(in_.condition_key(kEsoDiscreteRoaE2Key, "rad/s^2")) {}
  std::string name() const override { return "eso-discrete-roa"; }
  std::string claim() const override {
    return "the discrete ESO error map (omega = 0, forward Euler at T, nonlinear fal) converges "
           "to 0 from the certified sublevel set {V < c*} of the quadratic Lyapunov function of "
           "its linear part; falsified where the linear part has an eigenvalue of modulus > 1 "
           "(a Jury margin < 0): e = 0 is then not stable and no set is a region of attraction "
           "of it; says nothing for omega != 0";
  }
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
  std::vector<MarginSpec> margin_specs() const override {
    std::vector<MarginSpec> m = {{"minus_delta_v", "V(e) - V(F(e))", true}};
    for (auto& spec : jury_margin_specs("_linear_part")) m.push_back(std::move(spec));
    return m;
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    const InputValues<S> in(v);
    const auto g = gains_.read(in);
    const S& t = in[period_];
    const EsoGains pg = point_gains(g);  // throws unless δ1 > 0
    std::vector<S> out;
    const auto p = lyapunov_matrix(pg, point_value(t));
    if (!p) {
      out.push_back(unknown_margin<S>());
    } else {
      const S& e1 = in[e1_];
      const S& e2 = in[e2_];
      const auto d = eso_error_rhs(g, e1, e2, S(0.0));
      const S pd0 = S((*p)[0]) * d[0] + S((*p)[1]) * d[1];
      const S pd1 = S((*p)[1]) * d[0] + S((*p)[2]) * d[1];
      const S delta_v = 2.0 * t * (e1 * pd0 + e2 * pd1) + square(t) * (d[0] * pd0 + d[1] * pd1);
      out.push_back(-delta_v);
    }
    for (auto& m : jury_margins(g, t)) out.push_back(std::move(m));
    return out;
  }
  BoxDecision decide(const std::vector<Interval>& v) const override { return decide_impl(v); }
  BoxDecision decide(const std::vector<MpfiInterval>& v) const override { return decide_impl(v); }

  std::map<std::string, double> summarize(const std::vector<std::vector<Interval>>& values,
                                          const std::vector<Verdict>& verdicts,
                                          const std::vector<bool>& touches) const override {
    if (values.empty()) return {};
    const InputValues<Interval> first(values[0]);
    const auto gi = gains_.read(first);
    const auto p = lyapunov_matrix(point_gains(gi), point_value(first[period_]));
    std::map<std::string, double> out;
    out["linear_part_schur_stable"] =
        p && linear_argument_holds(gi, first[period_], *p) ? 1.0 : 0.0;
    out["linear_part_unstable"] = linear_part_unstable(gi, first[period_]) ? 1.0 : 0.0;
    if (out["linear_part_unstable"] == 1.0) {
      add_instability_witness(values, out);
      return out;
    }
    if (out["linear_part_schur_stable"] == 0.0) return out;
    double level = kInf;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (verdicts[i] == Verdict::kCertified && !touches[i]) continue;
      const InputValues<Interval> leaf(values[i]);
      const Interval& e1 = leaf[e1_];
      const Interval& e2 = leaf[e2_];
      // V = p00·(e1 + (p01/p00)·e2)² + (p11 - p01²/p00)·e2² (completed square: both terms
      // are enclosed from below by >= 0, without the cross term's dependency problem).
      const Interval p00((*p)[0]), p01((*p)[1]), p11((*p)[2]);
      const Interval vlo =
          p00 * square(e1 + (p01 / p00) * e2) + (p11 - square(p01) / p00) * square(e2);
      level = std::min(level, std::max(0.0, vlo.lo()));
    }
    out["P00"] = (*p)[0];
    out["P01"] = (*p)[1];
    out["P11"] = (*p)[2];
    out["certified_level"] = level;
    // Extent of {V < c}: |e1| < sqrt(c·(P⁻¹)00), |e2| < sqrt(c·(P⁻¹)11).
    const double det = (*p)[0] * (*p)[2] - (*p)[1] * (*p)[1];
    out["certified_max_abs_e1_rad_s"] = std::sqrt(level * (*p)[2] / det);
    out["certified_max_abs_e2_rad_s2"] = std::sqrt(level * (*p)[0] / det);
    return out;
  }

 private:
  /// A has an eigenvalue of modulus > 1: some Jury margin's upper bound is < 0 in `I` and in
  /// MPFI at 113 bits (the re-check of the witness values: the fixed gains and T).
  template <IntervalScalar I>
  static bool linear_part_unstable(const EsoGainsOf<I>& g, const I& t) {
    return linear_part_unstable(g, t, jury_margins(g, t));
  }
  /// The same with the Jury margins `jury` of (g, t) already computed in `I`.
  template <IntervalScalar I>
  static bool linear_part_unstable(const EsoGainsOf<I>& g, const I& t,
                                   const std::array<I, 4>& jury) {
    const auto below = [](const auto& margins) {
      return std::any_of(margins.begin(), margins.end(),
                         [](const auto& m) { return m.hi() < 0.0; });
    };
    if (!below(jury)) return false;
    const auto mp = [](const I& x) {
      if constexpr (std::is_same_v<I, MpfiInterval>) {
        return MpfiInterval(x.to_interval(), std::max(kJuryRecheckPrecisionBits, x.precision()));
      } else {
        return MpfiInterval(x, kJuryRecheckPrecisionBits);
      }
    };
    EsoGainsOf<MpfiInterval> gm;
    gm.beta1 = mp(g.beta1);
    gm.beta2 = mp(g.beta2);
    gm.b0 = mp(g.b0);
    gm.alpha = mp(g.alpha);
    gm.delta1 = mp(g.delta1);
    return below(jury_margins(gm, mp(t)));
  }

  /// The witness of an unstable linear part (see the class comment): from x0 = δ1·2^-20·v, v
  /// the eigenvector (1, (λ - 1 + T·β1)/T) of the real eigenvalue λ of largest modulus, or
  /// (1, 0) for a complex pair, the trajectory of the nonlinear map F (eso_error_euler_step,
  /// ω = 0) in double until it leaves the box of errors of the run (the hull of the leaves);
  /// then the same steps in MPFI from the same x0, at doubling precisions, until the enclosure
  /// of F^k(x0) lies outside the box. witness_validated = 1 when it does.
  void add_instability_witness(const std::vector<std::vector<Interval>>& values,
                               std::map<std::string, double>& out) const {
    const InputValues<Interval> first(values[0]);
    const EsoGains g = point_gains(gains_.read(first));
    const double t = point_value(first[period_]);
    double lo1 = kInf, hi1 = -kInf, lo2 = kInf, hi2 = -kInf;
    for (const auto& leaf_values : values) {
      const InputValues<Interval> leaf(leaf_values);
      lo1 = std::min(lo1, leaf[e1_].lo());
      hi1 = std::max(hi1, leaf[e1_].hi());
      lo2 = std::min(lo2, leaf[e2_].lo());
      hi2 = std::max(hi2, leaf[e2_].hi());
    }
    const auto m = linear_region_map(g, t);
    const double tr = m[0][0] + m[1][1], det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    const double disc = 0.25 * tr * tr - det;
    double x1 = 1.0, x2 = 0.0;
    if (disc >= 0.0) {
      const double root = std::sqrt(disc);
      const double lambda = tr >= 0.0 ? 0.5 * tr + root : 0.5 * tr - root;
      out["unstable_eigenvalue"] = lambda;
      // (A - λI)·v = 0 from the first row: (A00 - λ)·v1 + A01·v2 = 0.
      x2 = (lambda - m[0][0]) / m[0][1];
    } else {
      out["unstable_eigenvalue_modulus"] = std::sqrt(det);
    }
    const double scale = g.delta1 * kWitnessStartFraction / std::max(1.0, std::abs(x2));
    x1 *= scale;
    x2 *= scale;
    out["witness_e1_0"] = x1;
    out["witness_e2_0"] = x2;
    const auto outside = [&](double lo_a, double hi_a, double lo_b, double hi_b) {
      return lo_a > hi1 || hi_a < lo1 || lo_b > hi2 || hi_b < lo2;
    };
    double y1 = x1, y2 = x2;
    int steps = 0;
    while (steps < kWitnessMaxSteps && !outside(y1, y1, y2, y2)) {
      const auto n = eso_error_euler_step(g, t, y1, y2, 0.0);
      y1 = n[0];
      y2 = n[1];
      ++steps;
    }
    out["witness_validated"] = 0.0;
    if (!outside(y1, y1, y2, y2)) return;  // stays in the box (in double): no witness
    out["witness_steps"] = steps;
    out["witness_exit_e1_rad_s"] = y1;
    out["witness_exit_e2_rad_s2"] = y2;
    for (long bits = kWitnessFirstPrecisionBits; bits <= kWitnessLastPrecisionBits; bits *= 2) {
      const auto gm = to_mpfi(g, bits);
      const MpfiInterval tm(t, t, bits);
      MpfiInterval z1(x1, x1, bits), z2(x2, x2, bits);
      for (int k = 0; k < steps; ++k) {
        auto n = eso_error_euler_step(gm, tm, z1, z2, MpfiInterval(0.0, 0.0, bits));
        z1 = std::move(n[0]);
        z2 = std::move(n[1]);
      }
      if (outside(z1.lo(), z1.hi(), z2.lo(), z2.hi())) {
        out["witness_validated"] = 1.0;
        out["witness_mpfi_precision_bits"] = double(bits);
        out["witness_exit_e1_lo"] = z1.lo();
        out["witness_exit_e1_hi"] = z1.hi();
        out["witness_exit_e2_lo"] = z2.lo();
        out["witness_exit_e2_hi"] = z2.hi();
        break;
      }
    }
    release_mpfr_thread_caches();
  }
  static EsoGainsOf<MpfiInterval> to_mpfi(const EsoGains& g, long bits) {
    EsoGainsOf<MpfiInterval> m;
    m.beta1 = MpfiInterval(g.beta1, g.beta1, bits);
    m.beta2 = MpfiInterval(g.beta2, g.beta2, bits);
    m.b0 = MpfiInterval(g.b0, g.b0, bits);
    m.alpha = MpfiInterval(g.alpha, g.alpha, bits);
    m.delta1 = MpfiInterval(g.delta1, g.delta1, bits);
    return m;
  }

  template <IntervalScalar I>
  BoxDecision decide_impl(const std::vector<I>& v) const {
    const InputValues<I> in(v);
    const auto g = gains_.read(in);
    const EsoGains pg = point_gains(g);
    const auto jury = jury_margins(g, in[period_]);
    BoxDecision d;
    const auto with_jury = [&](Interval minus_delta_v) {
      d.margins = {minus_delta_v};
      for (const auto& m : jury) d.margins.push_back(to_interval(m));
      d.worst_margin_lo = kInf;
      for (const auto& m : d.margins) d.worst_margin_lo = std::min(d.worst_margin_lo, m.lo());
    };
    if (linear_part_unstable(g, in[period_], jury)) {
      d.verdict = Verdict::kFalsified;  // no region of attraction at all (class comment)
      with_jury(Interval(-kInf, kInf));
      return d;
    }
    const auto p = lyapunov_matrix(pg, point_value(in[period_]));
    const bool jury_holds =
        std::all_of(jury.begin(), jury.end(), [](const I& m) { return m.lo() > 0.0; });
    if (!p || !jury_holds || !linear_argument_holds(g, in[period_], *p)) {
      with_jury(Interval(-kInf, kInf));
      return d;  // undecided: no quadratic Lyapunov function of the linear part
    }
    const double delta = pg.delta1;
    if (in[e1_].lo() >= -delta && in[e1_].hi() <= delta) {
      d.verdict = Verdict::kCertified;  // the linear strip: exact linear decrease
      with_jury(Interval(0.0));
      // minus_delta_v > 0 there is proved by the linear argument, not by this enclosure.
      d.worst_margin_lo = 0.0;
      return d;
    }
    std::vector<Interval> m;
    for (const auto& x : evaluate(v)) m.push_back(to_interval(x));
    return decide_from_margins(m, margin_specs());
  }
  static Interval to_interval(const Interval& x) { return x; }
  static Interval to_interval(const MpfiInterval& x) { return x.to_interval(); }
  static double point_value(double x) { return x; }
  template <IntervalScalar I>
  static double point_value(const I& x) {
    if (!x.degenerate()) {
      throw InvalidInput("eso-discrete-roa: the gains, delta1 and T must be fixed values");
    }
    return x.lo();
  }
  /// The gains as doubles (each a fixed value); δ1 must be > 0 (a linear region).
  template <class S>
  static EsoGains point_gains(const EsoGainsOf<S>& g) {
    EsoGains p;
    p.beta1 = point_value(g.beta1);
    p.beta2 = point_value(g.beta2);
    p.alpha = point_value(g.alpha);
    p.delta1 = point_value(g.delta1);
    if (!(p.delta1 > 0.0)) throw InvalidInput("eso-discrete-roa: delta1 must be > 0");
    return p;
  }
  /// P = [p00, p01, p11] solving AᵀPA - P = -diag(1, T²) in double, or nothing if A is not
  /// Schur stable (then no positive definite solution exists).
  static std::optional<std::array<double, 3>> lyapunov_matrix(const EsoGains& g, double t) {
    const auto m = linear_region_map(g, t);
    const double a = m[0][0], b = m[0][1], c = m[1][0], dd = m[1][1];
    const double tr = a + dd, det = a * dd - b * c;
    if (!(std::abs(det) < 1.0 && std::abs(tr) < 1.0 + det)) return std::nullopt;
    Eigen::Matrix3d k;
    k << a * a - 1.0, 2.0 * a * c, c * c, a * b, a * dd + b * c - 1.0, c * dd, b * b, 2.0 * b * dd,
        dd * dd - 1.0;
    const Eigen::Vector3d rhs(-1.0, 0.0, -t * t);
    const Eigen::Vector3d p = k.fullPivLu().solve(rhs);
    return std::array<double, 3>{p[0], p[1], p[2]};
  }
  /// P ≻ 0 and AᵀPA - P ≺ 0, in interval arithmetic with A from the one error map.
  template <IntervalScalar I>
  static bool linear_argument_holds(const EsoGainsOf<I>& g, const I& t,
                                    const std::array<double, 3>& pd) {
    const auto a = linear_region_map(g, t);
    const I p00(pd[0]), p01(pd[1]), p11(pd[2]);
    if (!(p00.lo() > 0.0 && (p00 * p11 - square(p01)).lo() > 0.0)) return false;
    // M = AᵀPA - P, entries m00, m01, m11.
    const I pa00 = p00 * a[0][0] + p01 * a[1][0], pa01 = p00 * a[0][1] + p01 * a[1][1];
    const I pa10 = p01 * a[0][0] + p11 * a[1][0], pa11 = p01 * a[0][1] + p11 * a[1][1];
    const I m00 = a[0][0] * pa00 + a[1][0] * pa10 - p00;
    const I m01 = a[0][0] * pa01 + a[1][0] * pa11 - p01;
    const I m11 = a[0][1] * pa01 + a[1][1] * pa11 - p11;
    return m00.hi() < 0.0 && (m00 * m11 - square(m01)).lo() > 0.0;
  }

  InputList in_;
  InputSlot period_;
  EsoGainSlots gains_;
  InputSlot e1_, e2_;
};

}  // namespace

std::unique_ptr<Condition> make_eso_condition_condition(const std::vector<std::string>& axes) {
  return std::make_unique<EsoConditionCondition>(axes);
}

std::unique_ptr<Condition> make_eso_linear_discrete_condition(
    const std::vector<std::string>& axes) {
  return std::make_unique<EsoLinearDiscreteCondition>(axes);
}

std::unique_ptr<Condition> make_eso_discrete_roa_condition(const std::string& axis) {
  return std::make_unique<EsoDiscreteRoaCondition>(axis);
}

std::map<std::string, double> eso_discrete_roa_defaults() {
  return {{kEsoDiscreteRoaE1Key, 0.0}, {kEsoDiscreteRoaE2Key, 0.0}};
}

}  // namespace qc
