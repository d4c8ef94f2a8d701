// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// What the typed tests of tests/control/ need of each scalar: a value made from a double, the
/// point value back, and "encloses the exact double result" (equal for double, equal value
/// for AD, contained for intervals).

#include <random>

#include "quadcert/core/autodiff.h"
#include "quadcert/core/interval.h"

namespace qc::test {

template <class S>
struct ScalarOps;

template <>
struct ScalarOps<double> {
  static double make(double v) { return v; }
  static bool encloses(double s, double exact) { return s == exact; }
};

template <>
struct ScalarOps<AutoDiff> {
  static AutoDiff make(double v) { return AutoDiff(v); }
  static bool encloses(const AutoDiff& s, double exact) { return s.value() == exact; }
};

template <>
struct ScalarOps<Interval> {
  static Interval make(double v) { return Interval(v); }
  static bool encloses(const Interval& s, double exact) { return s.contains(exact); }
};

}  // namespace qc::test
