// SPDX-License-Identifier: MIT
// Compiled with -Wno-psabi (CMakeLists.txt): GCC warns that the 32-byte vectors of the AVX2
// instantiation would be passed differently without AVX. No such vector crosses a call: the
// instantiation is `flatten`ed into run_block_avx2 (every call inlined; `nm` of this object
// lists no function taking or returning one).
#include "quadcert/lyapunov/error_system_block.h"

#include <stdexcept>

namespace qc {

namespace {

/// The AVX2 instantiation: `flatten` inlines every call of the template into this function, so
/// that the whole block (the 32-byte vectors included) is compiled for AVX2 and nothing it
/// shares with the rest of the program is (functions it does not inline, such as a vector's
/// growth, stay the ordinary SSE2 ones).
__attribute__((target("avx2"), flatten)) void run_block_avx2(
    const ErrorSystemRun* runs, const V1Candidate& candidate, ErrorSystemStats* out,
    std::vector<std::array<double, 3>>* points, long point_stride) {
  run_error_system_lanes<kErrorSystemLanes, V1Candidate, 4>(runs, candidate, out, nullptr, points,
                                                            point_stride);
}

}  // namespace

bool simd_avx2_available() { return __builtin_cpu_supports("avx2") != 0; }

void run_error_system_block(const ErrorSystemRun* runs, const V1Candidate& candidate,
                            ErrorSystemStats* out, std::vector<std::array<double, 3>>* points,
                            long point_stride, SimdPath path) {
  const bool avx2 = simd_avx2_available();
  if (path == SimdPath::kAvx2 && !avx2)
    throw std::invalid_argument("run_error_system_block: this processor has no AVX2");
  if (path == SimdPath::kAvx2 || (path == SimdPath::kAuto && avx2)) {
    run_block_avx2(runs, candidate, out, points, point_stride);
  } else {
    run_error_system_lanes<kErrorSystemLanes>(runs, candidate, out, nullptr, points, point_stride);
  }
}

}  // namespace qc
