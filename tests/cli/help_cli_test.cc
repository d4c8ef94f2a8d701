// SPDX-License-Identifier: MIT
// Every subcommand's --help states its exit statuses, and gain-region's lists every preset of
// the registry (scenario/gain_region_toml.h), eso-roa included.
#include <gtest/gtest.h>

#include <string>

#include "../support/cli_run.h"
#include "quadcert/scenario/gain_region_toml.h"

namespace {

class HelpCliTest : public qc::test::CliTest {
 protected:
  /// stdout of `quadcert <subcommand> --help` (exit status 0 expected).
  std::string help(const std::string& subcommand) const {
    EXPECT_EQ(run(subcommand + " --help"), 0) << read("stderr.txt");
    return read("stdout.txt");
  }
};

TEST_F(HelpCliTest, EverySubcommandStatesItsExitStatuses) {
  for (const std::string sub :
       {"simulate", "lyapunov-check", "estimator-bench", "falsify", "gain-region"}) {
    const std::string h = help(sub);
    const auto at = h.find("Exit status: 0 ");
    ASSERT_NE(at, std::string::npos) << sub << "\n" << h;
    // The statuses in order after it: 1, 2 (bad input), 3, 130 / 143.
    const auto one = h.find(" 1 ", at);
    const auto two = h.find(" 2 bad input", at);
    const auto three = h.find(" 3 ", at);
    const auto signals = h.find("130 / 143 stopped by SIGINT / SIGTERM", at);
    EXPECT_TRUE(one < two && two < three && three < signals && signals != std::string::npos)
        << sub << "\n"
        << h;
  }
}

TEST_F(HelpCliTest, GainRegionHelpListsEveryPresetOfTheRegistry) {
  const std::string h = help("gain-region");
  const auto at = h.find("--preset");
  ASSERT_NE(at, std::string::npos) << h;
  const std::string line = h.substr(at, h.find('\n', at) - at);
  const auto names = qc::gain_region_preset_names();
  ASSERT_FALSE(names.empty());
  for (const auto& name : names) {
    EXPECT_NE(line.find(name), std::string::npos) << name << " missing from: " << line;
  }
  EXPECT_NE(line.find("eso-roa"), std::string::npos) << line;
}

}  // namespace
