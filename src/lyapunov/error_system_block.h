// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The Lyapunov checker's block of the error system: kErrorSystemLanes trajectories of V1
/// (Theorem 1) in lockstep (run_error_system_lanes, lyapunov/subsystems.h), on SSE2 packs of 2
/// lanes or, where the processor has AVX2, on packs of 4. The choice is made at run time, so the
/// program still runs on baseline x86-64; both paths give the same bits (AVX2 without FMA
/// rounds every operation as SSE2 does; tests/lyapunov/error_system_block_test.cc checks it).

#include <array>
#include <vector>

#include "quadcert/lyapunov/subsystems.h"

namespace qc {

/// Which instructions a block runs on: kAuto takes AVX2 where the processor has it, else SSE2.
enum class SimdPath { kAuto, kSse2, kAvx2 };

/// Whether this processor can run the AVX2 path.
bool simd_avx2_available();

/// One block of kErrorSystemLanes trajectories (`runs`, `out` and, if given, `points` hold
/// kErrorSystemLanes entries) on the instructions of `path`. Throws std::invalid_argument for
/// kAvx2 on a processor without AVX2.
void run_error_system_block(const ErrorSystemRun* runs, const V1Candidate& candidate,
                            ErrorSystemStats* out, std::vector<std::array<double, 3>>* points,
                            long point_stride, SimdPath path = SimdPath::kAuto);

}  // namespace qc
