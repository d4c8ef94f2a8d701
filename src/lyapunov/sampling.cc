// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/sampling.h"

#include <cmath>
#include <random>

#include "quadcert/core/error.h"

namespace qc {

void SampleRange::validate(const std::string& key) const {
  require_finite(key + ".lo", lo);
  require_finite(key + ".hi", hi);
  require(lo <= hi, key, std::to_string(lo) + "," + std::to_string(hi), "a box with lo <= hi");
}

double halton_radical_inverse(std::uint64_t index, unsigned base) {
  const double inv_base = 1.0 / double(base);
  double f = inv_base;
  double r = 0.0;
  while (index > 0) {
    r += f * double(index % base);
    index /= base;
    f *= inv_base;
  }
  return r;
}

std::vector<unsigned> first_primes(int count) {
  std::vector<unsigned> p;
  for (unsigned c = 2; int(p.size()) < count; ++c) {
    bool prime = true;
    for (unsigned q : p) {
      if (q * q > c) break;
      if (c % q == 0) {
        prime = false;
        break;
      }
    }
    if (prime) p.push_back(c);
  }
  return p;
}

SamplerKind parse_sampler_kind(const std::string& name) {
  if (name == "halton") return SamplerKind::kHalton;
  if (name == "random") return SamplerKind::kRandom;
  throw InvalidInput("--sampler = " + name + ": must be halton or random");
}

std::string to_string(SamplerKind kind) {
  return kind == SamplerKind::kHalton ? "halton" : "random";
}

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t j) {
  // SplitMix64 finaliser applied to a combination of the three; distinct (stream, j) pairs
  // give unrelated generator states.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream * 0x100000001B3ULL + j + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::vector<double> unit_sample(SamplerKind kind, std::uint64_t seed, std::uint64_t stream,
                                std::uint64_t j, int dim) {
  std::vector<double> u(static_cast<std::size_t>(dim));
  if (kind == SamplerKind::kHalton) {
    const auto bases = first_primes(dim);
    for (int d = 0; d < dim; ++d) u[d] = halton_radical_inverse(j + 1, bases[d]);
  } else {
    std::mt19937_64 rng(derive_seed(seed, stream, j));
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    for (int d = 0; d < dim; ++d) u[d] = uni(rng);
  }
  return u;
}

}  // namespace qc
