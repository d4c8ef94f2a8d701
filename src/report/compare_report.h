// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The §5.2 comparison: the same scenario (reference, initial state, plant, disturbances and
/// seed) run once with the ADRC attitude controller and once with the dual closed-loop PID
/// baseline. compare.md is a side-by-side table of every metric (ADRC, PID, ratio ADRC/PID) and
/// says how the PID gains were chosen; compare.json holds both summaries and the comparison claim
/// (sim/claims.h compare_claim).

#include <filesystem>
#include <string>

#include "quadcert/report/summary_json.h"
#include "quadcert/scenario/scenario.h"
#include "quadcert/sim/claims.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

struct CompareReport {
  Claim claim;           ///< compare.adrc-position-error-below-pid
  std::string markdown;  ///< content of compare.md
  Json json;             ///< content of compare.json
};

/// The project's PID tuning (qc::default_pid_params's rule) for `vehicle`'s inertia I about each
/// axis: rate kp = ln(9)·I/t_r with t_r the ADRC inner loop's rise time of
/// adrc_rate_rise_times_s() (Table 2 gains, exact-b0 plant), rate ki = kp·(kp/I)/
/// kPidIntegralCornerRatio, kd = 0, angle loop as Table 2. For the nominal vehicle it is
/// default_pid_params().
std::array<PidAxisParams, 3> pid_tuning_for_inertia(const VehicleParams& vehicle);

/// The PID baseline of `scenario`: its pid gains, except that each axis still holding the
/// tuning for the nominal vehicle (default_pid_params(), which the scenario files write out)
/// gets the tuning for the scenario's own inertia (pid_tuning_for_inertia), so that the
/// baseline follows `vehicle.inertia_*`. An axis whose pid gains the scenario changed is kept.
std::array<PidAxisParams, 3> pid_baseline_for(const Scenario& scenario);

/// Builds the comparison. `scenario` is the shared scenario (its adrc and pid sections are the
/// gains used; its controller field is ignored); the summaries are those written for each run.
CompareReport make_compare_report(const Scenario& scenario, const SimulationResult& adrc,
                                  const SimulationResult& pid, const Json& adrc_summary,
                                  const Json& pid_summary);

/// make_compare_report, then writes out_dir/compare.md and out_dir/compare.json atomically.
CompareReport write_compare_report(const std::filesystem::path& out_dir, const Scenario& scenario,
                                   const SimulationResult& adrc, const SimulationResult& pid,
                                   const Json& adrc_summary, const Json& pid_summary);

}  // namespace qc
