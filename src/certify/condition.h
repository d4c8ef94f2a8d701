// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A condition of the gain-region certifier: a claim about the controller's parameters that is
/// decided box by box. A condition reads a fixed list of named values (scenario keys such as
/// `attitude.roll.beta1`, or its own keys such as `theorem2_23.m1`), in the order of keys(),
/// and computes margins: the claim holds at a point when every margin is > 0 (strict) or
/// >= 0 (non-strict).
///
/// Evaluated on qc::Interval values, the margins are enclosures over the whole box (outward
/// rounding), which makes the decision rigorous:
///  - every margin's lower bound > 0 (>= 0 if non-strict): certified for every point of the box;
///  - some margin's upper bound <= 0 (< 0 if non-strict): the claim fails at every point of
///    the box (falsified);
///  - otherwise undecided.
/// Each condition computes its margins with one function template, evaluate_margins<S>, that
/// calls the project's templated equations; the double and interval evaluations are the same
/// code instantiated twice.

#include <cstddef>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "quadcert/core/error.h"
#include "quadcert/core/interval.h"
#include "quadcert/core/mpfi_interval.h"
#include "quadcert/core/scalar.h"
#include "quadcert/core/verdict.h"

namespace qc {

/// The one value of a condition input that must be a fixed value, not a range (an exponent of
/// fal, R and D of v1-decrease, g). On double the value itself; on an interval scalar its lower
/// bound, after checking that the interval is a point. Throws InvalidInput
/// "<condition>: <key> must be a fixed value, not a range".
inline double fixed_input_value(double x, const std::string&, const std::string&) { return x; }
template <IntervalScalar I>
double fixed_input_value(const I& x, const std::string& condition, const std::string& key) {
  if (!x.degenerate()) {
    throw InvalidInput(condition + ": " + key + " must be a fixed value, not a range");
  }
  return x.lo();
}

/// One margin of a condition: the claim needs margin > 0 (strict) or >= 0.
struct MarginSpec {
  std::string name;     ///< e.g. "jury_det_roll"
  std::string meaning;  ///< what it is, in maths ("1 - |det A|")
  bool strict = true;   ///< > 0 (true) or >= 0 (false)
};

/// Where the key of a condition input is defined: by scenario/ (a number key of the scenario,
/// scenarios/README.md; the config reader checks at start-up that it exists there, so that a
/// renamed scenario key fails before any work) or by the condition itself (its own key, with a
/// default in condition_defaults()).
enum class InputSource { kScenario, kCondition };

/// One value a condition reads, with its unit for axis labels and reports.
struct ConditionInput {
  std::string key;   ///< scenario key or condition key
  std::string unit;  ///< SI unit, "-" for dimensionless
  InputSource source = InputSource::kScenario;
};

/// How a condition's verdicts are reached. The engines and the CLI read it, never the name.
enum class ConditionKind {
  /// Interval enclosures over boxes, decided by the branch and bound (region.h): certified,
  /// falsified or undecided.
  kRigorous,
  /// Simulation at the centres of a grid of cells (sampled_region.h): holds-on-samples or
  /// falsified, never certified; what happens between samples is not known.
  kSimulated,
};

/// Outcome of deciding one box.
struct BoxDecision {
  Verdict verdict = Verdict::kUndecided;  ///< certified, falsified or undecided
  std::vector<Interval> margins;          ///< the enclosures that decide it (the certificate)
  /// Smallest lower bound over the margins (the certified slack) [margin units].
  double worst_margin_lo = 0.0;
};

/// The decision of a box for a condition whose claim is monotone in one input
/// (Condition::monotone_input): along that input, the part of the box at or above
/// `certified_from` is certified and the part at or below `falsified_to` is falsified; between
/// the two (where the claim's threshold can lie for some point of the other inputs) it is
/// undecided. Either part may be empty (certified_from above the box, falsified_to below it).
struct MonotoneDecision {
  double certified_from = std::numeric_limits<double>::infinity();
  BoxDecision certified;  ///< the certificate of the certified part
  double falsified_to = -std::numeric_limits<double>::infinity();
  BoxDecision falsified;  ///< the margins of the falsified part (from its witness)
};

/// A condition decided on boxes (see the file comment). Implementations are immutable after
/// construction and safe to call from several threads at once.
class Condition {
 public:
  virtual ~Condition() = default;
  /// The condition's name in configs and reports ("eso-linear-discrete").
  virtual std::string name() const = 0;
  /// The paper's claim it checks, and what a certificate does and does not say.
  virtual std::string claim() const = 0;
  /// The values it reads, in the order of the vectors passed to evaluate().
  virtual std::vector<ConditionInput> inputs() const = 0;
  /// How its verdicts are reached (default: rigorous).
  virtual ConditionKind kind() const { return ConditionKind::kRigorous; }
  /// For a simulated condition: grid cells per box dimension, one simulation at each centre
  /// (sampled_region.h). Rigorous conditions are not sampled (default 0).
  virtual int samples_per_axis() const { return 0; }
  /// The verdict of a box or point where every margin holds: certified (rigorous) or
  /// holds-on-samples (simulated).
  Verdict holds_verdict() const {
    return kind() == ConditionKind::kRigorous ? Verdict::kCertified : Verdict::kHoldsOnSamples;
  }
  virtual std::vector<MarginSpec> margin_specs() const = 0;
  /// Margins in double (a point evaluation: fast, not rigorous).
  virtual std::vector<double> evaluate(const std::vector<double>& values) const = 0;
  /// Margin enclosures over a box of values (rigorous).
  virtual std::vector<Interval> evaluate(const std::vector<Interval>& values) const = 0;
  /// The same enclosures computed with MPFI at the precision of the values (--recheck).
  virtual std::vector<MpfiInterval> evaluate(const std::vector<MpfiInterval>& values) const = 0;
  /// Decides one box (default: from the margin enclosures as in the file comment). Conditions
  /// that search over states inside a box of parameters (v1-decrease) override it.
  virtual BoxDecision decide(const std::vector<Interval>& values) const;
  /// The same decision from MPFI enclosures (--recheck); default: from the margins.
  virtual BoxDecision decide(const std::vector<MpfiInterval>& values) const;
  /// The input in which the claim is monotone, if any: wherever it holds at a value, it holds
  /// at every larger value of that input, the other inputs fixed (v1-decrease's annulus radius
  /// r: a larger r removes states from the annulus). The branch and bound (region.h) then asks
  /// decide_monotone for the two thresholds instead of bisecting that input. Default: none.
  virtual std::optional<std::size_t> monotone_input() const { return std::nullopt; }
  /// For a condition with a monotone input: decides the box in up to three parts along it
  /// (MonotoneDecision). A falsified part must have its midpoint (the witness the reports show)
  /// falsified by decide() at that point: the implementation checks it, and the branch and
  /// bound does not repeat that point decision. Default: throws std::logic_error.
  virtual MonotoneDecision decide_monotone(const std::vector<Interval>& values) const;
  /// Checks the values the condition will read over the whole box (inputs() order) before any
  /// work, and throws InvalidInput naming the key, the value and the allowed range when one is
  /// outside what the condition is defined for. Default: accepts everything.
  virtual void check_values(const std::vector<Interval>& values) const { (void)values; }
  /// Condition-specific numbers derived from the leaves (e.g. the largest certified sublevel
  /// set of eso-discrete-roa), written to the reports. `leaf_values` are the values over each
  /// leaf (inputs() order) and `touches_boundary` whether the leaf touches the outer box.
  virtual std::map<std::string, double> summarize(
      const std::vector<std::vector<Interval>>& leaf_values, const std::vector<Verdict>& verdicts,
      const std::vector<bool>& touches_boundary) const {
    (void)leaf_values;
    (void)verdicts;
    (void)touches_boundary;
    return {};
  }
};

/// Decision from margin enclosures and their specs (the rule of the file comment).
BoxDecision decide_from_margins(const std::vector<Interval>& margins,
                                const std::vector<MarginSpec>& specs);

/// The verdict of a point from rigorous enclosures at that point (point intervals):
/// certified (the claim provably holds there), falsified (provably fails) or undecided (the
/// enclosure straddles the threshold).
Verdict point_verdict(const Condition& condition, const std::vector<double>& point);

/// Implements evaluate() twice from one template `Derived::template margins<S>(values)`.
template <class Derived>
class TemplatedCondition : public Condition {
 public:
  std::vector<double> evaluate(const std::vector<double>& values) const override {
    return static_cast<const Derived*>(this)->template margins<double>(values);
  }
  std::vector<Interval> evaluate(const std::vector<Interval>& values) const override {
    return static_cast<const Derived*>(this)->template margins<Interval>(values);
  }
  std::vector<MpfiInterval> evaluate(const std::vector<MpfiInterval>& values) const override {
    return static_cast<const Derived*>(this)->template margins<MpfiInterval>(values);
  }
};

}  // namespace qc
