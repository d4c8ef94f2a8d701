// SPDX-License-Identifier: MIT
// SIGINT / SIGTERM stop `quadcert simulate` (and gain-region while it plots) with 130 / 143,
// remove every temporary file and leave no gnuplot behind. The run is held at the point under test
// by QUADCERT_TEST_HOLD (core/interrupt.h), which prints "quadcert: test hold at POINT ..." on
// stderr; the test sends the signal once it has read that line.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/cli_run.h"

namespace {

namespace fs = std::filesystem;

class InterruptCliTest : public ::testing::Test {
 protected:
  struct Outcome {
    int exit_status = -1;  ///< -1: killed by a signal or not started
    std::string stderr_text;
    std::string hold_line;  ///< the "test hold" line, empty if it never came
  };

  /// Runs quadcert with QUADCERT_TEST_HOLD=hold in dir_, waits for the hold line on stderr,
  /// sends `signal_number`, and returns how it ended.
  Outcome run_and_signal(const std::vector<std::string>& args, const std::string& hold,
                         int signal_number) {
    int pipe_fd[2];
    EXPECT_EQ(::pipe(pipe_fd), 0);
    std::vector<std::string> argv_text{QUADCERT_BINARY};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string env = "QUADCERT_TEST_HOLD=" + hold;
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(pipe_fd[0]);
      ::dup2(pipe_fd[1], STDERR_FILENO);
      const int out = ::open("/dev/null", O_WRONLY);
      ::dup2(out, STDOUT_FILENO);
      if (::chdir(dir_.c_str()) != 0) _exit(99);
      ::putenv(const_cast<char*>(env.c_str()));
      ::execv(argv[0], argv.data());
      _exit(98);
    }
    ::close(pipe_fd[1]);
    Outcome o;
    std::string buffer;
    char chunk[256];
    bool signalled = false;
    for (ssize_t n; (n = ::read(pipe_fd[0], chunk, sizeof chunk)) > 0;) {
      buffer.append(chunk, std::size_t(n));
      const auto at = buffer.find("test hold at " + hold);
      if (!signalled && at != std::string::npos && buffer.find('\n', at) != std::string::npos) {
        o.hold_line = buffer.substr(at, buffer.find('\n', at) - at);
        ::kill(pid, signal_number);
        signalled = true;
      }
    }
    ::close(pipe_fd[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    o.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.stderr_text = buffer;
    return o;
  }

  /// Hidden temporary files (".NAME.tmp.PID...") anywhere under dir_.
  std::vector<std::string> temporary_files() const {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name.find(".tmp.") != std::string::npos) found.push_back(e.path().string());
    }
    return found;
  }

  qc::test::TempDir temp_{"qc_int_"};
  fs::path dir_ = temp_.path();
};

TEST_F(InterruptCliTest, SigintDuringTheCsvWriteExits130AndLeavesNoTemporaryFile) {
  // 20 s at T = 1 ms: 2000 logged rows, so the write polls (every 1000 rows) before it ends.
  const Outcome o = run_and_signal({"simulate", "--duration", "20", "--out", "run"}, "csv", SIGINT);
  ASSERT_FALSE(o.hold_line.empty()) << o.stderr_text;
  EXPECT_NE(o.hold_line.find(".trajectory.csv.tmp."), std::string::npos) << o.hold_line;
  EXPECT_EQ(o.exit_status, 130) << o.stderr_text;
  EXPECT_TRUE(temporary_files().empty()) << temporary_files().front();
  EXPECT_FALSE(fs::exists(dir_ / "run/trajectory.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "run/summary.json"));
  EXPECT_NE(o.stderr_text.find("interrupted by SIGINT"), std::string::npos) << o.stderr_text;
  EXPECT_NE(o.stderr_text.find("kept: no file of this run"), std::string::npos) << o.stderr_text;
  // The one temporary file open at the hold, the CSV's, was removed, and is counted and named
  // (its destructor removes it while the interrupt unwinds, before the clean-up reports).
  const auto at = o.hold_line.find("run/.trajectory.csv.tmp.");
  ASSERT_NE(at, std::string::npos) << o.hold_line;
  const std::string tmp_name = o.hold_line.substr(at, o.hold_line.find(')', at) - at);
  EXPECT_NE(o.stderr_text.find("removed 1 temporary file(s) " + tmp_name), std::string::npos)
      << o.stderr_text;
}

TEST_F(InterruptCliTest, SigtermDuringTheCsvWriteExits143) {
  const Outcome o =
      run_and_signal({"simulate", "--duration", "20", "--out", "run"}, "csv", SIGTERM);
  ASSERT_FALSE(o.hold_line.empty()) << o.stderr_text;
  EXPECT_EQ(o.exit_status, 143) << o.stderr_text;
  EXPECT_TRUE(temporary_files().empty());
  EXPECT_NE(o.stderr_text.find("interrupted by SIGTERM"), std::string::npos) << o.stderr_text;
}

TEST_F(InterruptCliTest, SigintWhileGnuplotRunsStopsItAndKeepsTheCompleteCsv) {
  const Outcome o =
      run_and_signal({"simulate", "--duration", "0.1", "--out", "run"}, "plot", SIGINT);
  if (o.hold_line.empty() && o.exit_status == 0) GTEST_SKIP() << "gnuplot cannot be run here";
  ASSERT_FALSE(o.hold_line.empty()) << o.stderr_text;
  EXPECT_EQ(o.exit_status, 130) << o.stderr_text;
  // The gnuplot child named in the hold line is gone (stopped and reaped by quadcert).
  const auto at = o.hold_line.find("gnuplot pid ");
  ASSERT_NE(at, std::string::npos) << o.hold_line;
  const pid_t gnuplot = pid_t(std::stol(o.hold_line.substr(at + 12)));
  EXPECT_EQ(::kill(gnuplot, 0), -1);
  EXPECT_EQ(errno, ESRCH);
  EXPECT_TRUE(temporary_files().empty()) << temporary_files().front();
  // The CSV was complete before plotting started: it is kept, and said so; no figure is.
  EXPECT_TRUE(fs::exists(dir_ / "run/trajectory.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "run/fig2_xy_path.png"));
  EXPECT_NE(o.stderr_text.find("trajectory.csv"), std::string::npos) << o.stderr_text;
  std::ifstream manifest(dir_ / "run/.quadcert-manifest");
  std::stringstream ss;
  ss << manifest.rdbuf();
  EXPECT_NE(ss.str().find("trajectory.csv"), std::string::npos);
}

TEST_F(InterruptCliTest, SigintWhileAGainRegionMapIsPlottedRemovesAndCountsItsDataFile) {
  // The map's leaves are written to a temporary data file for gnuplot: an interrupt while the
  // map is rendered removes it with the script (and gnuplot's error file when gnuplot has
  // started), and counts each.
  const Outcome o = run_and_signal(
      {"gain-region", "--preset", "eso-gains", "--set", "max_depth=8", "--out", "run"}, "plot",
      SIGINT);
  if (o.hold_line.empty() && o.exit_status == 0) GTEST_SKIP() << "gnuplot cannot be run here";
  ASSERT_FALSE(o.hold_line.empty()) << o.stderr_text;
  EXPECT_EQ(o.exit_status, 130) << o.stderr_text;
  EXPECT_TRUE(temporary_files().empty()) << temporary_files().front();
  for (const auto& e : fs::directory_iterator(dir_ / "run")) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "region.json" || name == ".quadcert-manifest") << name;
  }
  const auto at = o.stderr_text.find("; removed ");
  ASSERT_NE(at, std::string::npos) << o.stderr_text;
  const std::string removed = o.stderr_text.substr(at, o.stderr_text.find("; kept", at + 1) - at);
  EXPECT_NE(removed.find("run/.map-eso-linear-discrete.dat.tmp."), std::string::npos) << removed;
  // The count is the number of files named after it.
  const long count = std::stol(removed.substr(std::string("; removed ").size()));
  long named = 0;
  for (auto p = removed.find(" run/"); p != std::string::npos; p = removed.find(" run/", p + 1))
    ++named;
  EXPECT_EQ(count, named) << removed;
  // The data file and the script exist at the hold point; gnuplot's error file only once the
  // child has been started, which the signal may precede (it did in 1 run of 3).
  EXPECT_NE(removed.find("run/.map-eso-linear-discrete.gp.tmp."), std::string::npos) << removed;
  EXPECT_GE(count, 2) << removed;
}

}  // namespace
