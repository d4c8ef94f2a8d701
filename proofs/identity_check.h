// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The checking routine shared by the GiNaC proof programs: an identity lhs == rhs holds when
/// normal(expand(lhs - rhs)) is zero (atan, log and abstract function symbols are treated as
/// independent transcendental functions of their arguments). Each program also asserts that
/// deliberately wrong identities are rejected, so the check can fail.

#include <ginac/ginac.h>

#include <iostream>
#include <string>

namespace proofs {

/// Counts the checks whose outcome differed from the expectation.
inline int& failures() {
  static int count = 0;
  return count;
}

inline bool identity_holds(const GiNaC::ex& lhs, const GiNaC::ex& rhs) {
  return GiNaC::normal(GiNaC::expand(lhs - rhs)).is_zero();
}

/// Checks lhs == rhs, expecting it to hold (should_hold) or to be rejected; prints one line.
inline void expect(const std::string& what, const GiNaC::ex& lhs, const GiNaC::ex& rhs,
                   bool should_hold) {
  const bool holds = identity_holds(lhs, rhs);
  const bool ok = holds == should_hold;
  if (!ok) ++failures();
  std::cout << (ok ? "ok   " : "FAIL ") << what << ": identity "
            << (holds ? "holds" : "does not hold") << " (expected "
            << (should_hold ? "to hold" : "to be rejected") << ")\n";
  if (!holds && should_hold) {
    std::cout << "     residual: " << GiNaC::normal(GiNaC::expand(lhs - rhs)) << "\n";
  }
}

}  // namespace proofs
