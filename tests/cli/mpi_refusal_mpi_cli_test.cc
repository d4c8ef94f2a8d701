// SPDX-License-Identifier: MIT
// `mpirun -n 2 quadcert simulate ...` (and every subcommand but gain-region) exits 2 with a
// message and writes nothing, instead of running twice into one folder (built only with MPI:
// tests/CMakeLists.txt; the OpenMPI settings are those of gain_region_mpi_cli_test.cc).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../support/cli_run.h"

namespace {

namespace fs = std::filesystem;

const std::string kMpiEnvironment =
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
    "OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1 "
    "OMPI_MCA_btl=self,vader OMPI_MCA_plm=isolated ";

class MpiRefusalCliTest : public qc::test::CliTest {
 protected:
  /// Runs `mpirun -n 2 quadcert <args>` in dir_; returns the exit status (-1: no normal exit).
  int run_two_ranks(const std::string& args) const {
    const std::string cmd = "cd '" + dir_.string() + "' && " + kMpiEnvironment + "'" +
                            QUADCERT_MPIEXEC + "' -n 2 --oversubscribe '" + QUADCERT_BINARY + "' " +
                            args + " > mpi.out 2> mpi.err";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

TEST_F(MpiRefusalCliTest, SimulateUnderTwoRanksIsRefusedAndWritesNothing) {
  EXPECT_EQ(run_two_ranks("simulate --duration 0.01 --no-plots --out run"), 2) << read("mpi.err");
  EXPECT_NE(read("mpi.err").find("quadcert: error: simulate: started by mpirun with 2 processes"),
            std::string::npos)
      << read("mpi.err");
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

}  // namespace
