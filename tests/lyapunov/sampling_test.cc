// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/sampling.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/core/error.h"

namespace qc {
namespace {

TEST(SamplingTest, HaltonBase2IsVanDerCorput) {
  // index 1..7 in binary 1, 10, 11, 100, 101, 110, 111 mirrored: .1, .01, .11, .001, ...
  const double expected[] = {0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
  for (int i = 0; i < 7; ++i)
    EXPECT_DOUBLE_EQ(halton_radical_inverse(std::uint64_t(i + 1), 2), expected[i]);
}

TEST(SamplingTest, HaltonBase3FirstElements) {
  // index 1..5 in base 3: 1, 2, 10, 11, 12 → 1/3, 2/3, 1/9, 4/9, 7/9.
  const double expected[] = {1.0 / 3, 2.0 / 3, 1.0 / 9, 4.0 / 9, 7.0 / 9};
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(halton_radical_inverse(std::uint64_t(i + 1), 3), expected[i], 1e-15);
}

TEST(SamplingTest, FirstPrimes) {
  EXPECT_EQ(first_primes(6), (std::vector<unsigned>{2, 3, 5, 7, 11, 13}));
}

TEST(SamplingTest, HaltonPointUsesOneBasePerCoordinateAndSkipsIndexZero) {
  const auto p = unit_sample(SamplerKind::kHalton, 0, 0, 0, 3);
  EXPECT_DOUBLE_EQ(p[0], 0.5);
  EXPECT_NEAR(p[1], 1.0 / 3, 1e-15);
  EXPECT_NEAR(p[2], 0.2, 1e-15);
}

TEST(SamplingTest, RandomSamplerIsDeterministicPerPointAndInUnitCube) {
  const auto a = unit_sample(SamplerKind::kRandom, 42, 3, 17, 5);
  const auto b = unit_sample(SamplerKind::kRandom, 42, 3, 17, 5);
  const auto c = unit_sample(SamplerKind::kRandom, 43, 3, 17, 5);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (double x : a) {
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
}

TEST(SamplingTest, SampleRangeRejectsLowerAboveUpperAndNonFinite) {
  EXPECT_THROW((SampleRange{1.0, 0.0}.validate("box")), InvalidInput);
  EXPECT_THROW((SampleRange{std::nan(""), 0.0}.validate("box")), InvalidInput);
  EXPECT_NO_THROW((SampleRange{0.0, 0.0}.validate("box")));
  EXPECT_THROW(parse_sampler_kind("sobol"), InvalidInput);
}

}  // namespace
}  // namespace qc
