// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The branch and bound of the gain-region certifier: splits an N-dimensional box of named
/// parameters until every box is certified, falsified or undecided at the configured depth or
/// width (certify/condition.h says what each verdict proves).
///
/// Rule: a box that is undecided is split in two at the midpoint of the dimension of largest
/// relative width (width over the initial range's width; the lowest index on ties), unless it
/// is at max_depth or every dimension is already at most min_relative_width.
///
/// A condition whose claim is monotone in one input (Condition::monotone_input: v1-decrease in
/// its annulus radius r) that is a box dimension is not bisected along it. Each box is decided
/// by decide_monotone into up to three leaves along that dimension: the part up to the falsified
/// threshold, the part from the certified threshold (both exact cuts, not bisections), and the
/// undecided part between them, which alone is split further, along the other dimensions by
/// the rule above. This is the smarter rule of the issue: for a monotone claim the undecided
/// set is the band between the two thresholds, and bisecting across it would only repeat the
/// same decision on halves of it. The leaves still tile the box, so volumes add up to 1. The boxes
/// are processed level by level; within a level they are decided in parallel (core/parallel.h),
/// each into its own slot, and the children are queued in slot order, so that the leaves, their
/// order and every number reported do not depend on the thread count.
///
/// Each level is decided in chunks of at most kRegionChunkBoxes boxes; after every chunk the
/// state (RegionState) is complete and consistent, so a run can be checkpointed there and
/// resumed from it (RegionRunControl::resume; the bytes: certify/checkpoint_codec.h) with the
/// same leaves, in the same order, as a run that never stopped. Across processes (MPI,
/// RegionRunControl::exchange) each process decides a contiguous slice of every chunk and the
/// decisions are gathered in rank order (certify/box_exchange.h), so every process holds the
/// same state and the result does not depend on the number of processes.
///
/// Volumes are relative: a leaf's volume is the product of its relative widths, so the
/// certified, falsified and undecided fractions add up to 1 (the leaves tile the box; adjacent
/// leaves share only faces, of volume zero).

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "quadcert/certify/condition.h"

namespace qc {

/// One dimension of the box: a value the condition reads and its range.
struct ParameterRange {
  std::string key;   ///< scenario key or condition key (`attitude.roll.beta1`, `theorem2_23.m1`)
  std::string unit;  ///< SI unit for labels
  double lo = 0.0;
  double hi = 0.0;
};

/// Options of certify_region.
struct RegionOptions {
  std::vector<ParameterRange> parameters;  ///< the box (1 or more dimensions)
  /// Values of the condition's inputs that are not box dimensions (from the scenario, the
  /// condition's defaults or the config).
  std::map<std::string, double> fixed;
  /// The point reported as "the paper's point" (one value per box dimension); empty: none.
  std::vector<double> reference_point;
  int max_depth = 24;                       ///< splits along any path, >= 1
  double min_relative_width = 1.0 / 256.0;  ///< no split below this relative width, in (0, 1]
  int threads = 0;                          ///< 0: all cores
  /// Throws InvalidInput on an empty or inverted range, a non-finite bound, duplicate keys,
  /// max_depth < 1 or min_relative_width outside (0, 1].
  void validate() const;
};

/// A leaf of the branch and bound.
struct RegionLeaf {
  std::vector<Interval> box;  ///< one interval per parameter
  int depth = 0;
  BoxDecision decision;
  /// For a falsified box: its midpoint, where the claim fails (double and point-interval check
  /// agree). For an undecided box: its midpoint if the claim provably fails there (a
  /// counterexample inside a box that is not wholly falsified), otherwise empty.
  std::optional<std::vector<double>> witness;
  double relative_volume = 0.0;  ///< product of relative widths
};

/// Verdict and margins of one point (the paper's point).
struct PointResult {
  std::vector<double> point;
  Verdict verdict = Verdict::kUndecided;  ///< from point-interval enclosures (rigorous)
  std::vector<double> margins;            ///< in double
  std::vector<Interval> margin_enclosures;
};

/// Result of certify_region (or of sample_region, certify/sampled_region.h).
struct RegionResult {
  std::string condition;
  /// How the verdicts were reached (Condition::kind): the CLI and the reports read this, never
  /// the condition's name.
  ConditionKind kind = ConditionKind::kRigorous;
  std::vector<ParameterRange> parameters;
  std::vector<MarginSpec> margin_specs;
  std::vector<RegionLeaf> leaves;  ///< in a deterministic order
  long boxes_evaluated = 0;        ///< every box decided, leaves and split ones
  double certified_fraction = 0.0;
  double falsified_fraction = 0.0;
  double undecided_fraction = 0.0;
  long counterexamples_in_undecided = 0;  ///< undecided leaves with a witness
  std::optional<PointResult> reference;   ///< the paper's point, if given
  /// Index into leaves of the certified leaf with the smallest worst_margin_lo (the tightest
  /// certificate), if any leaf is certified.
  std::optional<std::size_t> tightest_certified;
  double seconds = 0.0;                   ///< wall time
  std::map<std::string, double> summary;  ///< Condition::summarize() of the leaves
};

/// Boxes decided between two consecutive chances to checkpoint, poll interrupts and show
/// progress: about 10 ms of eso-linear-discrete on one core, and small enough that the slowest
/// condition still reaches a chunk boundary every few seconds on two cores.
inline constexpr std::size_t kRegionChunkBoxes = 2048;

/// A box waiting to be decided.
struct RegionBox {
  std::vector<Interval> box;  ///< one interval per parameter
  int depth = 0;              ///< splits from the initial box
};

/// The state of certify_region between two chunks (see the file comment): enough to resume.
struct RegionState {
  std::vector<RegionLeaf> leaves;  ///< decided leaves so far, in their final order
  std::vector<RegionBox> level;    ///< the current level; boxes before level_done are decided
  std::size_t level_done = 0;      ///< boxes of `level` decided so far
  std::vector<RegionBox> next;     ///< children of the current level's split boxes, in order
  long boxes_evaluated = 0;        ///< boxes decided so far (leaves and split ones)
  double seconds = 0.0;            ///< wall time spent so far, earlier runs included [s]
  /// Relative volume of the certified, falsified and undecided leaves so far.
  double certified_volume = 0.0, falsified_volume = 0.0, undecided_volume = 0.0;
  /// True when no box is left to decide.
  bool finished() const { return level_done >= level.size() && next.empty(); }
  /// Boxes known to be waiting (the rest of this level and the next level so far).
  std::size_t pending_boxes() const { return level.size() - level_done + next.size(); }
};

/// The exchange of the decisions of a chunk between the processes of one run (MPI):
/// certify/box_exchange.h.
class BoxExchange;

/// How certify_region runs (none of it changes the result).
struct RegionRunControl {
  /// Start from this state (a checkpoint of the same condition and options) instead of the
  /// initial box; finished states only compute the summaries.
  const RegionState* resume = nullptr;
  /// Processes sharing the work; nullptr: this process alone.
  const BoxExchange* exchange = nullptr;
  /// Called after every chunk with the consistent state; `stopping` is true when a signal was
  /// received (on any process): certify_region then throws qc::Interrupted right after.
  std::function<void(const RegionState&, bool stopping)> after_chunk{};
  /// Boxes per chunk (>= 1; the same on every process). Smaller chunks only mean more calls
  /// of after_chunk (tests use them to stop inside small levels).
  std::size_t chunk_boxes = kRegionChunkBoxes;
};

/// Runs the branch and bound of the file comment for a rigorous condition
/// (ConditionKind::kRigorous; a simulated one is sampled by sample_region instead: logic_error).
/// Throws InvalidInput when the options are
/// bad, when a box parameter is not one of the condition's inputs (the condition does not apply
/// to it), or when an input has neither a box range nor a fixed value; qc::Interrupted at a
/// chunk boundary after SIGINT or SIGTERM (after calling after_chunk with stopping = true);
/// NumericalFailure when a decision is inconsistent (on any process).
RegionResult certify_region(const Condition& condition, const RegionOptions& options,
                            const RegionRunControl& control = {});

/// The state of a finished result (its leaves before the summaries), e.g. for a checkpoint
/// that holds a finished condition.
RegionState finished_state(const RegionResult& result);

/// Result of recheck_certified.
struct RecheckResult {
  long precision_bits = 0;                 ///< MPFI precision used
  long certified_boxes = 0;                ///< certified leaves re-evaluated
  long agreed = 0;                         ///< of which MPFI also certifies
  std::vector<std::size_t> disagreements;  ///< leaf indices where it does not
};

/// Re-evaluates every certified leaf's margins with qc::MpfiInterval at `precision_bits`
/// (the same templated margins, MPFR's correctly rounded outward bounds) and checks that they
/// certify it too (--recheck). Disagreement means a bug in one of the two interval types.
RecheckResult recheck_certified(const Condition& condition, const RegionOptions& options,
                                const RegionResult& result, long precision_bits = 113);

/// A box's volume relative to the options' box: the product of its relative widths.
double relative_volume(const std::vector<Interval>& box, const RegionOptions& options);

/// The midpoint of a box (a falsified leaf's witness).
std::vector<double> box_midpoint(const std::vector<Interval>& box);

/// Values of the condition's inputs (in inputs() order) at a point of the box, and over a box.
std::vector<double> condition_values(const Condition& condition, const RegionOptions& options,
                                     const std::vector<double>& point);
std::vector<Interval> condition_values(const Condition& condition, const RegionOptions& options,
                                       const std::vector<Interval>& box);

}  // namespace qc
