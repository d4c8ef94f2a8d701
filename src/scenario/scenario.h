// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A scenario: every parameter of one closed-loop run, as plain value types with the defaults
/// of shared/paper-notes.md. A default-constructed Scenario is the paper's §5.1 simulation
/// ("paper-sim") with the Table 1 and Table 2 gains. Scenario files (TOML) map onto this struct
/// key by key: see scenario/scenario_toml.h.

#include <array>
#include <cstdint>
#include <string>

#include "quadcert/sim/closed_loop.h"

namespace qc {

/// A scenario file's content: its name and description and the closed-loop set-up that
/// qc::simulate runs (sim/closed_loop.h; the set-up's fields are the file's sections).
struct Scenario : ClosedLoopSetup {
  std::string name = "paper-sim";
  std::string description = "Paper section 5.1: circle of radius 5 m at 5 m height, T = 1 ms";

  /// Throws InvalidInput naming the scenario key, its value and the allowed range.
  void validate() const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const Scenario&) const = default;
};

/// The paper's §5.1 scenario (same as Scenario{}).
Scenario paper_sim_scenario();
/// The paper's §5.2 experiment scenario with the notes' defaults (T = 2 ms, 70 s).
Scenario paper_experiment_scenario();

}  // namespace qc
