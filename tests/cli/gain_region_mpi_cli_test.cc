// SPDX-License-Identifier: MIT
// `mpirun -n 2 quadcert gain-region ...` gives the region.json of one process (built only with
// MPI: tests/CMakeLists.txt). The environment lets OpenMPI run as root (CI runs the suite as root
// in a fresh Debian root), launch on this machine only without ssh (plm=isolated: a minimal
// root has no ssh, which the default launcher looks for even for local ranks), oversubscribe
// the cores, and skip the single-copy mechanism that containers forbid.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/cli_run.h"

namespace {

namespace fs = std::filesystem;

class GainRegionMpiCliTest : public qc::test::CliTest {
 protected:
  /// Runs `args` in one process (--out one) and under mpirun with 2 ranks (--out two), expects
  /// exit status `code` from both and the same region.json apart from the command and times.
  void expect_two_ranks_match(const std::string& args, int code);
};

/// OpenMPI settings for a test run (see the file comment).
const std::string kMpiEnvironment =
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
    "OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1 "
    "OMPI_MCA_btl=self,vader OMPI_MCA_plm=isolated ";

/// Sanitised builds: full stacks for LeakSanitizer in the ranks, so that OpenMPI's own
/// allocations match scripts/lsan-suppressions.txt (see there).
#ifdef QUADCERT_SANITIZED
const std::string kSanitizerEnvironment =
    "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=0\" ";
#else
const std::string kSanitizerEnvironment;
#endif

nlohmann::json comparable(const std::string& text) {
  auto j = nlohmann::json::parse(text);
  j.erase("command");
  for (auto& c : j["conditions"]) c.erase("seconds");
  return j;
}

void GainRegionMpiCliTest::expect_two_ranks_match(const std::string& args, int code) {
  ASSERT_EQ(run(args + " --out one"), code) << read("stderr.txt");
  const std::string cmd = "cd '" + dir_.string() + "' && " + kMpiEnvironment +
                          kSanitizerEnvironment + "'" + QUADCERT_MPIEXEC +
                          "' -n 2 --oversubscribe '" + QUADCERT_BINARY + "' " + args +
                          " --out two > mpi.out 2> mpi.err";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << read("mpi.err");
  EXPECT_EQ(WEXITSTATUS(status), code) << read("mpi.err");
  EXPECT_NE(read("mpi.out").find("Decided on 2 MPI processes"), std::string::npos)
      << read("mpi.out") << read("mpi.err");
  ASSERT_TRUE(fs::exists(dir_ / "two/region.json")) << read("mpi.err");
  EXPECT_EQ(comparable(read("two/region.json")), comparable(read("one/region.json")));
}

TEST_F(GainRegionMpiCliTest, TwoRanksGiveTheRegionOfOneProcess) {
  expect_two_ranks_match(
      "gain-region --preset eso-gains --set resolution=64 --set max_depth=14 --no-maps "
      "--threads 1 --recheck",
      1);  // the paper's point is falsified
}

TEST_F(GainRegionMpiCliTest, TwoRanksGiveTheRegionOfOneProcessForAMonotoneCondition) {
  // v1-decrease is decided in up to three parts per box (monotone in r): the ranks exchange
  // the parts.
  expect_two_ranks_match(
      "gain-region --preset v1-ultimate-bound --set resolution=64 --set max_depth=6 --no-maps "
      "--threads 1 --recheck",
      0);  // the paper's point is certified
}

}  // namespace
