// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The engine of the simulated conditions (ConditionKind::kSimulated, e.g. performance): the
/// box is cut into a grid of condition.samples_per_axis() cells per dimension, and each cell is
/// judged at its centre by the condition's point evaluation (a simulation): holds-on-samples
/// where every margin holds there, falsified (the centre is the witness) where one fails.
/// Nothing is certified and nothing is said between samples. The cells are judged in parallel,
/// each into its own slot, so the result does not depend on the thread count. The branch and
/// bound of the rigorous conditions is certify/region.h.

#include "quadcert/certify/condition.h"
#include "quadcert/certify/region.h"

namespace qc {

/// Judges `condition` at the grid's cell centres and at the reference point. Leaves are the grid
/// cells in index order (the first dimension fastest), verdict holds-on-samples or falsified;
/// certified_fraction is 0; falsified_fraction is the cells' volume where a sample violated;
/// undecided_fraction the rest. summary: samples, violations, holds_on_samples (1/0). Checks
/// the options and the condition's values (Condition::check_values) before any sample; throws
/// std::logic_error for a condition that is not simulated.
RegionResult sample_region(const Condition& condition, const RegionOptions& options);

}  // namespace qc
