// SPDX-License-Identifier: MIT
#include "quadcert/scenario/reach_spec_toml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace qc {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_reach_spec(text, "spec.toml");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(ReachSpecTomlTest, RequirementsAreReadWithTheirKeys) {
  const ReachSpecFile f = parse_reach_spec(R"(
[[requirement]]
name = "ceiling"
output = "height"
below = 1.4

[[requirement]]
output = "x8"
above = -0.5
below = 0.5
from_s = 1
to_s = 2.5

[[requirement]]
output = "w"
above = -1
at_s = 5.0
)",
                                           "spec.toml");
  ASSERT_EQ(f.requirements.size(), 3u);
  EXPECT_EQ(f.requirements[0].name, "ceiling");
  EXPECT_EQ(f.requirements[0].output, 2u);
  EXPECT_EQ(f.requirements[0].below, 1.4);
  EXPECT_TRUE(std::isinf(f.requirements[0].above));
  EXPECT_EQ(f.requirements[1].name, "requirement-2");
  EXPECT_EQ(f.requirements[1].output, 7u);
  EXPECT_EQ(f.requirements[1].from_s, 1.0);  // an integer where a float is expected
  EXPECT_EQ(f.requirements[1].to_s, 2.5);
  ASSERT_TRUE(f.requirements[2].at_s);
  EXPECT_EQ(*f.requirements[2].at_s, 5.0);
  EXPECT_EQ(f.origins.at("requirement[2].at_s"), "spec.toml:17:8");
}

TEST(ReachSpecTomlTest, MistakesAreNamedWithLineAndColumn) {
  EXPECT_EQ(error_of("[[requirement]]\noutput = \"height\"\nbelow = 1\nbelo = 2\n")
                .rfind("spec.toml:4:1: unknown key 'requirement[0].belo'", 0),
            0u);
  EXPECT_EQ(error_of("[[requirement]]\noutput = \"altitude\"\nbelow = 1\n")
                .rfind("spec.toml:2:10: requirement[0].output = 'altitude': not a state", 0),
            0u);
  EXPECT_EQ(error_of("[[requirement]]\noutput = \"height\"\nbelow = \"1\"\n")
                .rfind("spec.toml:3:9: requirement[0].below: expected a number, got a string", 0),
            0u);
  EXPECT_NE(error_of("[[requirement]]\nbelow = 1\n").find("requirement[0].output: missing"),
            std::string::npos);
  EXPECT_NE(error_of("").find("no [[requirement]] table"), std::string::npos);
  EXPECT_NE(error_of("requirement = 3\n").find("expected [[requirement]] tables"),
            std::string::npos);
  EXPECT_NE(error_of("[other]\n").find("unknown key 'other'"), std::string::npos);
  EXPECT_NE(error_of("[[requirement]]\noutput = \"height\"\nbelow = 1\nat_s = 5\nfrom_s = 1\n")
                .find("either at_s or a window"),
            std::string::npos);
  EXPECT_NE(error_of("[[requirement]\n").find("malformed TOML"), std::string::npos);
}

// A range error of the run's validation is reported where the file set the key.
TEST(ReachSpecTomlTest, RangeErrorsPointAtTheKey) {
  const ReachSpecFile f =
      parse_reach_spec("[[requirement]]\noutput = \"height\"\nbelow = 1\nat_s = 7\n", "spec.toml");
  ArchQuadReachOptions o;
  o.requirements = f.requirements;
  try {
    o.validate();
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    const std::string m = spec_range_error(e, f).what();
    EXPECT_EQ(m.rfind("spec.toml:4:8: requirement[0].at_s = 7", 0), 0u) << m;
  }
}

// The example shipped beside the scenarios reads.
TEST(ReachSpecTomlTest, ShippedExampleLoads) {
  const ReachSpecFile f = load_reach_spec(std::string(QUADCERT_SOURCE_DIR) +
                                          "/scenarios/reach/arch-quad-attitude.toml");
  EXPECT_EQ(f.requirements.size(), 6u);
  EXPECT_THROW(load_reach_spec("/nonexistent/spec.toml"), InvalidInput);
}

}  // namespace
}  // namespace qc
