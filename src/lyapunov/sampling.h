// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Sampling of initial states and disturbance parameters from boxes: the Halton
/// low-discrepancy sequence (no scrambling) or seeded std::mt19937_64. Point j of a sampler
/// depends only on (kind, seed, stream, j), never on the order of evaluation or the thread
/// count.

#include <cstdint>
#include <string>
#include <vector>

namespace qc {

/// A closed interval [lo, hi] of one sampled coordinate; lo == hi fixes the coordinate.
struct SampleRange {
  double lo = 0.0;
  double hi = 0.0;
  /// Throws InvalidInput naming `key` unless lo, hi are finite and lo <= hi.
  void validate(const std::string& key) const;
  double at(double u) const { return lo + u * (hi - lo); }  ///< u in [0, 1)
};

/// The radical inverse of `index` in `base` (van der Corput): digits of index in base b
/// mirrored about the radix point. halton_radical_inverse(1, 2) = 1/2, (2, 2) = 1/4,
/// (3, 2) = 3/4, (1, 3) = 1/3, (2, 3) = 2/3, (3, 3) = 1/9. Result in [0, 1).
double halton_radical_inverse(std::uint64_t index, unsigned base);

/// The first `count` primes (2, 3, 5, ...), the Halton bases of the coordinates.
std::vector<unsigned> first_primes(int count);

enum class SamplerKind { kHalton, kRandom };
SamplerKind parse_sampler_kind(const std::string& name);  ///< "halton" | "random"
std::string to_string(SamplerKind kind);

/// Point j in [0, 1)^dim. Halton: the point of index j + 1 (index 0 is the corner 0, skipped)
/// in bases 2, 3, 5, ...; random: uniform from std::mt19937_64 seeded by (seed, stream, j).
std::vector<double> unit_sample(SamplerKind kind, std::uint64_t seed, std::uint64_t stream,
                                std::uint64_t j, int dim);

/// A seed for trajectory j of `stream` derived from `seed` (SplitMix64 mixing), used where a
/// trajectory needs its own random numbers (random-phase ω, disturbance seeds).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t j);

}  // namespace qc
