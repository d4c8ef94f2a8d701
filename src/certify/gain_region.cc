// SPDX-License-Identifier: MIT
#include "quadcert/certify/gain_region.h"

#include <algorithm>
#include <optional>

#include "quadcert/certify/sampled_region.h"
#include "quadcert/core/error.h"

namespace qc {

namespace {

/// The RegionOptions of `o` without the units of a condition's inputs.
RegionOptions region_options_base(const GainRegionOptions& o) {
  RegionOptions r;
  r.parameters = o.parameters;
  r.fixed = o.values;
  for (const auto& p : o.parameters) {
    const auto ref = o.reference.find(p.key);
    const auto val = o.values.find(p.key);
    if (ref != o.reference.end()) {
      r.reference_point.push_back(ref->second);
    } else if (val != o.values.end()) {
      r.reference_point.push_back(val->second);
    } else {
      r.reference_point.clear();  // no paper point for this parameter: report none
      break;
    }
  }
  if (r.reference_point.size() != r.parameters.size()) r.reference_point.clear();
  r.max_depth = o.max_depth;
  r.min_relative_width = o.min_relative_width > 0.0
                             ? o.min_relative_width
                             : (o.resolution >= 1 ? 1.0 / double(o.resolution) : 0.0);
  r.threads = o.threads;
  return r;
}

}  // namespace

RegionOptions region_options_for(const Condition& condition, const GainRegionOptions& o) {
  RegionOptions r = region_options_base(o);
  const auto inputs = condition.inputs();
  for (auto& p : r.parameters) {
    for (const auto& in : inputs) {
      if (in.key == p.key) p.unit = in.unit;
    }
  }
  return r;
}

std::vector<std::pair<std::string, double>> fixed_inputs_of(const Condition& condition,
                                                            const GainRegionOptions& o) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& in : condition.inputs()) {
    const bool ranged = std::any_of(o.parameters.begin(), o.parameters.end(),
                                    [&](const ParameterRange& p) { return p.key == in.key; });
    const auto v = o.values.find(in.key);
    if (!ranged && v != o.values.end()) out.emplace_back(in.key, v->second);
  }
  return out;
}

bool reference_is_papers(const Condition& condition, const GainRegionOptions& o) {
  const RegionOptions r = region_options_base(o);
  if (r.reference_point.size() != o.parameters.size()) return false;
  const auto matches = [&](const std::map<std::string, double>& paper) {
    for (const auto& in : condition.inputs()) {
      if (in.source != InputSource::kScenario) continue;  // the paper gives no analysis keys
      std::optional<double> value;
      for (std::size_t j = 0; j < o.parameters.size(); ++j) {
        if (o.parameters[j].key == in.key) value = r.reference_point[j];
      }
      if (!value) {
        const auto v = o.values.find(in.key);
        if (v != o.values.end()) value = v->second;
      }
      const auto p = paper.find(in.key);
      if (!value || p == paper.end() || *value != p->second) return false;
    }
    return true;
  };
  return std::any_of(o.paper_values.begin(), o.paper_values.end(), matches);
}

void GainRegionOptions::validate() const {
  if (conditions.empty()) throw InvalidInput("conditions: none given (known: eso-condition, ...)");
  require(max_depth >= 1, "max_depth", max_depth, ">= 1");
  require(resolution >= 1, "resolution", resolution, ">= 1");
  require(min_relative_width >= 0.0 && min_relative_width <= 1.0, "min_relative_width",
          min_relative_width, "in (0, 1] (0 or absent: 1 / resolution)");
  require(threads >= 0, "threads", threads, ">= 0 (0: all cores)");
  for (const auto& name : conditions) {
    const auto c = make_condition(name, settings);
    const RegionOptions r = region_options_for(*c, *this);
    r.validate();
    (void)condition_values(*c, r, std::vector<double>(r.parameters.size(), 0.0));  // binds
    std::vector<Interval> box;
    for (const auto& p : r.parameters) box.emplace_back(p.lo, p.hi);
    c->check_values(condition_values(*c, r, box));
  }
}

GainRegionResult run_gain_region(const GainRegionOptions& options,
                                 const GainRegionRunControl& control) {
  options.validate();
  if (control.resume != nullptr && control.resume->conditions.size() > options.conditions.size()) {
    throw InvalidInput("gain-region: the resume state holds more conditions than configured");
  }
  GainRegionResult out;
  out.options = options;
  std::vector<RegionState> finished;  // states of the conditions decided so far
  for (std::size_t i = 0; i < options.conditions.size(); ++i) {
    const auto c = make_condition(options.conditions[i], options.settings);
    const RegionOptions r = region_options_for(*c, options);
    if (out.regions.empty()) out.options.parameters = r.parameters;  // with units
    if (c->kind() == ConditionKind::kSimulated) {
      // Sampled, not decided by the branch and bound: it has no chunks and is sampled again
      // on a resume; its place in the checkpoint is an empty finished state.
      out.regions.push_back(sample_region(*c, r));
      out.claims.push_back(c->claim());
      out.fixed_inputs.push_back(fixed_inputs_of(*c, options));
      out.reference_is_papers.push_back(reference_is_papers(*c, options));
      if (control.after_chunk) finished.emplace_back();
      continue;
    }
    RegionRunControl rc;
    rc.exchange = control.exchange;
    if (control.resume != nullptr && i < control.resume->conditions.size()) {
      rc.resume = &control.resume->conditions[i];
    }
    if (control.after_chunk) {
      rc.after_chunk = [&, i](const RegionState& current, bool stopping) {
        std::vector<const RegionState*> states;
        for (const auto& f : finished) states.push_back(&f);
        states.push_back(&current);
        control.after_chunk(i, states, stopping);
      };
    }
    out.regions.push_back(certify_region(*c, r, rc));
    out.claims.push_back(c->claim());
    out.fixed_inputs.push_back(fixed_inputs_of(*c, options));
    out.reference_is_papers.push_back(reference_is_papers(*c, options));
    if (control.after_chunk) finished.push_back(finished_state(out.regions.back()));
  }
  if (options.recheck && control.recheck_here) {
    for (std::size_t i = 0; i < options.conditions.size(); ++i) {
      const auto c = make_condition(options.conditions[i], options.settings);
      if (c->kind() != ConditionKind::kRigorous) {
        out.rechecks.push_back(RecheckResult{});  // nothing certified: nothing to recheck
        continue;
      }
      out.rechecks.push_back(
          recheck_certified(*c, region_options_for(*c, options), out.regions[i]));
    }
  }
  return out;
}

}  // namespace qc
