// SPDX-License-Identifier: MIT
#pragma once
// What the tests of the simulated performance condition share (tests/certify/performance_test.cc,
// sampled_region_test.cc): a linear stand-in for simulate and the plane it is sampled on.
#include <atomic>
#include <map>
#include <string>

#include "quadcert/certify/performance.h"
#include "quadcert/certify/sampled_region.h"

namespace qc::performance_test {

/// A stand-in for simulate: metric "max_tilt_deg" = 10·a + b at the box keys (a, b), so the
/// bound 30 holds exactly where 10a + b <= 30 (a line through the grid).
PerformanceSettings linear_metric(std::atomic<long>* calls = nullptr) {
  PerformanceSettings s;
  s.metric = "max_tilt_deg";
  s.bound = 30.0;
  s.samples_per_axis = 4;
  s.keys = {"a", "b"};
  s.simulate = [calls](const std::map<std::string, double>& v) {
    if (calls != nullptr) ++*calls;
    return std::map<std::string, double>{{"max_tilt_deg", 10.0 * v.at("a") + v.at("b")},
                                         {"diverged", 0.0}};
  };
  return s;
}

/// The performance condition under `s` (a simulated condition) sampled on the grid.
RegionResult sample_performance(const PerformanceSettings& s, const RegionOptions& o) {
  return sample_region(*make_performance_condition(s), o);
}

RegionOptions plane() {
  RegionOptions o;
  o.parameters = {{"a", "-", 0.0, 4.0}, {"b", "-", 0.0, 8.0}};
  o.reference_point = {1.0, 1.0};
  return o;
}

}  // namespace qc::performance_test
