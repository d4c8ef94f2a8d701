// SPDX-License-Identifier: MIT
// Bad input to every subcommand exits with 2 and writes nothing, and is rejected before the
// computation (a bad --out costs no run).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/cli_run.h"

namespace {

namespace fs = std::filesystem;

/// stdout and stderr go into files outside dir_, so dir_ shows exactly what quadcert wrote.
class BadInputCliTest : public qc::test::CliTest {
 protected:
  BadInputCliTest() {
    stdout_target_ = out_file().string();
    stderr_target_ = err_file().string();
  }
  ~BadInputCliTest() override {
    std::error_code ignored;
    fs::remove(out_file(), ignored);
    fs::remove(err_file(), ignored);
  }
  fs::path out_file() const { return dir_.string() + ".stdout"; }
  fs::path err_file() const { return dir_.string() + ".stderr"; }
  std::string err() const { return qc::test::read_text(err_file()); }
  /// The files in dir_ (nothing may have been written).
  std::size_t entries() const {
    return std::size_t(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}));
  }
  /// Exit status 2, an error message containing `needle`, and dir_ unchanged (`before` entries).
  void expect_bad(const std::string& args, const std::string& needle, std::size_t before = 0) {
    EXPECT_EQ(run(args), 2) << args << "\n" << err();
    EXPECT_NE(err().find(needle), std::string::npos) << args << "\n" << err();
    EXPECT_EQ(entries(), before) << args;
  }
};

TEST_F(BadInputCliTest, EmptyOutIsBadInputForEverySubcommand) {
  expect_bad("simulate --duration 0.01 --no-plots --out ''", "--out = '': must name a folder");
  expect_bad("lyapunov-check --samples 1 --closed-loop-samples 1 --no-plots --out ''",
             "--out = ''");
  expect_bad("estimator-bench --quick --no-plots --out ''", "--out = ''");
}

TEST_F(BadInputCliTest, OutThatIsARegularFileIsRejectedBeforeTheComputation) {
  std::ofstream(dir_ / "file") << "user data\n";
  // The default lyapunov-check takes seconds; the rejection must come before it.
  const auto start = std::chrono::steady_clock::now();
  expect_bad("lyapunov-check --out file", "exists and is not a folder", 1);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 5.0);
  expect_bad("simulate --out file", "exists and is not a folder", 1);
  expect_bad("estimator-bench --quick --out file/sub", "is not a folder", 1);
  std::ifstream in(dir_ / "file");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "user data");
}

TEST_F(BadInputCliTest, OutInAFolderThatCannotBeWrittenIsRejected) {
  if (::geteuid() == 0) GTEST_SKIP() << "root may write into any folder";
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  expect_bad("simulate --duration 0.01 --out ro/run", "cannot be created in", 1);
  expect_bad("simulate --duration 0.01 --out ro", "cannot be written", 1);
}

TEST_F(BadInputCliTest, OutWherePermissionsAllowButMkdirFailsIsRejectedForEverySubcommand) {
  // /proc refuses mkdir (ENOENT) whatever its permission bits say, and root passes access()
  // there: only trying tells. Each subcommand exits 2 before computing, writes nothing.
  if (!fs::is_directory("/proc/self")) GTEST_SKIP() << "no /proc here";
  const std::string cannot = "--out = '/proc/qc-x': cannot be created in '/proc' (";
  expect_bad("simulate --duration 0.01 --no-plots --out /proc/qc-x", cannot);
  expect_bad("estimator-bench --quick --no-plots --out /proc/qc-x", cannot);
  expect_bad("lyapunov-check --samples 1 --closed-loop-samples 1 --no-plots --out /proc/qc-x",
             cannot);
  expect_bad(
      "falsify --system error-system --objective peak-position-error --class "
      "piecewise-constant --method random --budget 2 --no-plots --out /proc/qc-x",
      cannot);
  expect_bad("gain-region --preset eso-gains --no-maps --out /proc/qc-x", cannot);
  expect_bad("simulate --duration 0.01 --no-plots --out /proc/qc-x/a/b",
             "--out = '/proc/qc-x/a/b': cannot be created in '/proc' (");
  // An existing folder that refuses new entries.
  expect_bad("simulate --duration 0.01 --no-plots --out /proc",
             "--out = '/proc': the folder cannot be written (");
  EXPECT_FALSE(fs::exists("/proc/qc-x"));
}

TEST_F(BadInputCliTest, ThreadsOutsideTheirRangeAreRejectedWithTheRangeReadable) {
  const std::string range = ": must be an integer in [0, 1024] (0: all cores";
  for (const std::string cmd : {"lyapunov-check --samples 1 --closed-loop-samples 1 --no-plots",
                                "gain-region --preset eso-gains --no-maps"}) {
    expect_bad(cmd + " --threads -1 --out run", "--threads = -1" + range);
    // The message is one short line: no 309-digit bound of a double.
    EXPECT_LT(err().size(), 200u) << err();
    expect_bad(cmd + " --threads 1025 --out run", "--threads = 1025" + range);
    expect_bad(cmd + " --threads 99999999999 --out run", "--threads = 99999999999" + range);
    expect_bad(cmd + " --threads 2.5 --out run", "--threads = 2.5" + range);
  }
}

TEST_F(BadInputCliTest, SubcommandsWithoutMpiRefuseSeveralMpiProcesses) {
  // What mpirun -n 2 sets in each process (OpenMPI; Hydra sets PMI_SIZE): every copy would
  // run the whole job into the same folder. gain-region shares the work (or, built without
  // MPI, refuses by its own test); the others refuse before reading anything.
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    ::setenv(var, "2", 1);
    const std::string why = "started by mpirun with 2 processes, but ";
    expect_bad("simulate --duration 0.01 --no-plots --out run", "simulate: " + why);
    expect_bad("lyapunov-check --samples 1 --closed-loop-samples 1 --no-plots --out run",
               "lyapunov-check: " + why);
    expect_bad("estimator-bench --quick --no-plots --out run", "estimator-bench: " + why);
    expect_bad(
        "falsify --system error-system --objective peak-position-error --class "
        "piecewise-constant --method random --budget 2 --no-plots --out run",
        "falsify: " + why);
    ::unsetenv(var);
  }
  // One process under mpirun -n 1 is an ordinary run.
  ::setenv("OMPI_COMM_WORLD_SIZE", "1", 1);
  EXPECT_EQ(run("simulate --duration 0.01 --no-plots --out run"), 0) << err();
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
}

TEST_F(BadInputCliTest, ParseErrorsOfCli11AreBadInputWithThePrefix) {
  // Each of CLI11's own errors: stderr starts with the program's prefix, exit status 2.
  const auto expect_parse_error = [this](const std::string& args, const std::string& needle) {
    expect_bad(args, needle);
    EXPECT_EQ(err().rfind("quadcert: error: ", 0), 0u) << args << "\n" << err();
  };
  expect_parse_error("simulate --bogus --out run", "--bogus");
  expect_parse_error("simulate --duration", "--duration");
  expect_parse_error("simulate --duration abc --out run", "abc");
  expect_parse_error("lyapunov-check --samples many --out run", "many");
  expect_parse_error("", "subcommand");
  expect_parse_error("no-such-command", "no-such-command");
  expect_parse_error("gain-region --preset eso-gains --out run extra", "extra");
  // --help and --version are no errors.
  EXPECT_EQ(run("--help"), 0) << err();
  EXPECT_EQ(run("simulate --help"), 0) << err();
  EXPECT_EQ(run("--version"), 0) << err();
}

TEST_F(BadInputCliTest, WorstCaseMethodMessageListsExactlyTheMethodsAccepted) {
  // find_worst_case_omegas runs one method per search: falsify's "all" is not accepted, and
  // the message must not offer it.
  const std::string cmd = "lyapunov-check --samples 1 --closed-loop-samples 1 --no-plots --out run";
  expect_bad(cmd + " --worst-case --worst-case-method all",
             "--worst-case-method = all: must be one of random, isres, crs2, direct-l, mlsl, "
             "multistart, ipopt, cmaes (one method per search)");
  EXPECT_EQ(err().find(", all"), std::string::npos) << err();
  expect_bad(cmd + " --worst-case --worst-case-method nelder", "--worst-case-method = nelder");
  // Each method the message lists is accepted by the option (checked without running a
  // search: a bad --out after it is what stops the run).
  std::ofstream(dir_ / "file") << "x\n";
  for (const std::string m :
       {"random", "isres", "crs2", "direct-l", "mlsl", "multistart", "ipopt", "cmaes"}) {
    expect_bad("lyapunov-check --worst-case --worst-case-method " + m + " --out file",
               "exists and is not a folder", 1);
  }
}

TEST_F(BadInputCliTest, NegativeOrNonDecimalSeedIsRejected) {
  expect_bad("lyapunov-check --seed -1 --out run", "--seed = -1: must be an integer in [0, ");
  expect_bad("lyapunov-check --seed 0x10 --out run", "--seed = 0x10");
  expect_bad("lyapunov-check --seed 18446744073709551616 --out run", "--seed");
}

TEST_F(BadInputCliTest, SeedIsAnUnsignedIntegerInTheHelp) {
  ASSERT_EQ(run("lyapunov-check --help"), 0);
  std::ifstream in(out_file());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string help = ss.str();
  const auto at = help.find("--seed");
  ASSERT_NE(at, std::string::npos);
  const std::string line = help.substr(at, help.find('\n', at) - at);
  EXPECT_NE(line.find("UINT"), std::string::npos) << line;
}

TEST_F(BadInputCliTest, SizesThatWouldExhaustMemoryOrTimeAreBoundedWithTheReason) {
  expect_bad("lyapunov-check --samples 1000000000000 --out run",
             "--samples = 1000000000000: "
             "must be at most 100000");
  expect_bad("lyapunov-check --closed-loop-samples 100000000000 --out run",
             "--closed-loop-samples = 100000000000: must be at most 10000");
  expect_bad("lyapunov-check --horizon 1e9 --out run", "--horizon = 1e+09: must be at most 1000");
  expect_bad("lyapunov-check --horizon 1e300 --out run", "--horizon = 1e+300");
  // Each within its own bound, together too much work.
  expect_bad("lyapunov-check --samples 100000 --horizon 1000 --out run", "RK4 steps in total");
  expect_bad("simulate --duration 1e300 --out run", "must be at most 1e+08 sample periods");
  expect_bad("simulate --duration 20000 --out run", "logged rows");
  std::ofstream(dir_.string() + ".map.toml") << "[map]\npoints = [100000, 100000]\n";
  expect_bad("estimator-bench --config '" + dir_.string() + ".map.toml' --out run",
             ".map.toml:2:10: map.points = 100000: must be at most 200");
  std::ofstream(dir_.string() + ".dur.toml") << "duration_s = 1e300\n";
  expect_bad("estimator-bench --config '" + dir_.string() + ".dur.toml' --out run",
             ".dur.toml:1:14: duration_s = 1e+300: must be at most 60 s");
  fs::remove(dir_.string() + ".map.toml");
  fs::remove(dir_.string() + ".dur.toml");
}

TEST_F(BadInputCliTest, DurationShorterThanOneSampleIsRejected) {
  expect_bad("simulate --duration 0.0001 --out run", "must be >= scenario.sample_period_s = 0.001");
}

TEST_F(BadInputCliTest, MessagesShowNumbersInTheirShortestForm) {
  expect_bad("simulate --set vehicle.gravity_m_s2=-9.81 --out run", "= -9.81:");
  EXPECT_EQ(err().find("9.8100000000000005"), std::string::npos) << err();
}

TEST_F(BadInputCliTest, DurationNotAMultipleOfTIsRoundedAndSaidSo) {
  ASSERT_EQ(run("simulate --duration 0.0015 --no-plots --out run"), 0) << err();
  std::ifstream in(out_file());
  std::stringstream ss;
  ss << in.rdbuf();
  // 0.0015 / 0.001 = 1.5 rounds (half away from zero) to 2 samples.
  EXPECT_NE(ss.str().find("simulated 0.002 of 0.002 s"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("duration 0.0015 s rounded to 2 samples"), std::string::npos);
  std::ifstream js(dir_ / "run/summary.json");
  std::stringstream j;
  j << js.rdbuf();
  EXPECT_NE(j.str().find("\"duration_s_rounded\": 0.002"), std::string::npos);
  EXPECT_NE(j.str().find("\"samples_planned\": 2"), std::string::npos);
  // Undefined metrics read "n/a", never "nan m".
  EXPECT_NE(ss.str().find("position error at 3 s:           n/a"), std::string::npos) << ss.str();
  EXPECT_EQ(ss.str().find("nan"), std::string::npos) << ss.str();
}

}  // namespace
