// SPDX-License-Identifier: MIT
#include "quadcert/certify/condition.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "quadcert/core/error.h"

namespace qc {

BoxDecision decide_from_margins(const std::vector<Interval>& margins,
                                const std::vector<MarginSpec>& specs) {
  if (margins.size() != specs.size()) {
    throw NumericalFailure("decide_from_margins: " + std::to_string(margins.size()) +
                           " margins for " + std::to_string(specs.size()) + " specs");
  }
  BoxDecision d;
  d.margins = margins;
  d.worst_margin_lo = std::numeric_limits<double>::infinity();
  bool all_hold = true;
  bool one_fails = false;
  for (std::size_t i = 0; i < margins.size(); ++i) {
    const Interval& m = margins[i];
    d.worst_margin_lo = std::min(d.worst_margin_lo, m.lo());
    const bool holds = specs[i].strict ? m.lo() > 0.0 : m.lo() >= 0.0;
    const bool fails = specs[i].strict ? m.hi() <= 0.0 : m.hi() < 0.0;
    all_hold = all_hold && holds;
    one_fails = one_fails || fails;
  }
  d.verdict =
      one_fails ? Verdict::kFalsified : (all_hold ? Verdict::kCertified : Verdict::kUndecided);
  return d;
}

BoxDecision Condition::decide(const std::vector<Interval>& values) const {
  return decide_from_margins(evaluate(values), margin_specs());
}

BoxDecision Condition::decide(const std::vector<MpfiInterval>& values) const {
  std::vector<Interval> margins;
  for (const auto& m : evaluate(values)) margins.push_back(m.to_interval());
  return decide_from_margins(margins, margin_specs());
}

MonotoneDecision Condition::decide_monotone(const std::vector<Interval>& values) const {
  (void)values;
  throw std::logic_error("condition " + name() + " has no monotone input");
}

Verdict point_verdict(const Condition& condition, const std::vector<double>& point) {
  std::vector<Interval> box(point.begin(), point.end());
  return condition.decide(box).verdict;
}

}  // namespace qc
