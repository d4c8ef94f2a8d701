// SPDX-License-Identifier: MIT
// Checkpoint and resume of `quadcert gain-region` end to end: a run killed part-way (SIGKILL,
// then SIGTERM) and resumed by the same command gives the region of a run that never stopped;
// a checkpoint of another configuration, or a damaged one, is refused with exit status 2 and
// nothing written; a temporary checkpoint left by the killed run is removed by the next.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/cli_run.h"
#include "quadcert/report/gain_region_checkpoint.h"
#include "quadcert/report/gain_region_report.h"
#include "quadcert/scenario/gain_region_toml.h"

namespace {

namespace fs = std::filesystem;

/// Longest wait for a checkpoint to appear [s]; the run writes one within milliseconds.
constexpr double kWaitS = 120.0;

class GainRegionCheckpointCliTest : public qc::test::CliTest {
 protected:
  /// The run under test: the ESO gain plane at resolution 256 (about 6,200 boxes in some 30
  /// chunks: each level is at least one), checkpointing after every chunk.
  const std::vector<std::string> args_{"gain-region",
                                       "--preset",
                                       "eso-gains",
                                       "--set",
                                       "resolution=256",
                                       "--set",
                                       "max_depth=20",
                                       "--no-maps",
                                       "--checkpoint-interval-s",
                                       "0",
                                       "--out",
                                       "r"};

  /// Starts quadcert with `args` in dir_, stdout and stderr into the named files.
  pid_t spawn(const std::vector<std::string>& args, const std::string& out,
              const std::string& err) const {
    std::vector<std::string> text{QUADCERT_BINARY};
    text.insert(text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (::chdir(dir_.c_str()) != 0) _exit(99);
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, STDOUT_FILENO);
      ::dup2(e, STDERR_FILENO);
      ::execv(argv[0], argv.data());
      _exit(98);
    }
    return pid;
  }
  static int wait_exit(pid_t pid) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) return -WTERMSIG(status);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1000;
  }
  /// The inode of the checkpoint (each atomic write makes a new one), 0 when there is none.
  ino_t checkpoint_inode() const {
    struct stat st {};
    return ::stat(qc::gain_region_checkpoint_path(dir_ / "r").c_str(), &st) == 0 ? st.st_ino : 0;
  }
  /// Waits until the checkpoint exists with an inode other than `old`; false on timeout or
  /// when the process ended first.
  bool wait_for_new_checkpoint(pid_t pid, ino_t old) const {
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
           kWaitS) {
      const ino_t now = checkpoint_inode();
      if (now != 0 && now != old) return true;
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) return false;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return false;
  }
  /// region.json without what differs between two runs of one configuration: the wall times
  /// and the command line (its --out).
  nlohmann::json comparable(const fs::path& p) const {
    auto j = nlohmann::json::parse(read(p));
    j.erase("command");
    for (auto& c : j["conditions"]) c.erase("seconds");
    return j;
  }
};

TEST_F(GainRegionCheckpointCliTest, KilledAndResumedRunEqualsAnUninterruptedOne) {
  std::vector<std::string> whole = args_;
  whole.back() = "whole";
  ASSERT_EQ(wait_exit(spawn(whole, "whole.out", "whole.err")), 1) << read("whole.err");
  EXPECT_FALSE(fs::exists(qc::gain_region_checkpoint_path(dir_ / "whole")))
      << "a finished run removes its checkpoint";

  // 1. SIGKILL as soon as a checkpoint exists: no chance to clean up.
  pid_t pid = spawn(args_, "1.out", "1.err");
  ASSERT_TRUE(wait_for_new_checkpoint(pid, 0))
      << "the run ended before a checkpoint: " << read("1.err");
  ::kill(pid, SIGKILL);
  ASSERT_EQ(wait_exit(pid), -SIGKILL);
  ASSERT_FALSE(fs::exists(dir_ / "r/region.json")) << "killed after the end, not part-way";
  const ino_t after_kill = checkpoint_inode();
  ASSERT_NE(after_kill, 0u);
  // What a kill -9 between writing the temporary and renaming it leaves (the killed PID).
  const fs::path stale = dir_ / "r" / (".gain-region.checkpoint.tmp." + std::to_string(pid));
  std::ofstream(stale, std::ios::binary) << "partial";

  // 1b. The checkpoint damaged in the middle (4 bytes of 0xFF) is refused, left as it is.
  const fs::path ck = qc::gain_region_checkpoint_path(dir_ / "r");
  const std::string intact = read(ck);
  std::string damaged = intact;
  for (std::size_t i = 0; i < 4; ++i) damaged[damaged.size() / 2 + i] = char(0xFF);
  std::ofstream(ck, std::ios::binary | std::ios::trunc) << damaged;
  ASSERT_EQ(wait_exit(spawn(args_, "d.out", "d.err")), 2) << read("d.out");
  EXPECT_NE(read("d.err").find("is damaged"), std::string::npos) << read("d.err");
  EXPECT_NE(read("d.err").find("delete it"), std::string::npos) << read("d.err");
  EXPECT_EQ(read(ck), damaged);
  EXPECT_FALSE(fs::exists(dir_ / "r/region.json"));
  std::ofstream(ck, std::ios::binary | std::ios::trunc) << intact;
  ASSERT_EQ(checkpoint_inode(), after_kill);  // rewritten in place: the same file

  // 2. The same command resumes; SIGTERM once it has written a checkpoint of its own.
  pid = spawn(args_, "2.out", "2.err");
  ASSERT_TRUE(wait_for_new_checkpoint(pid, after_kill)) << read("2.err");
  ::kill(pid, SIGTERM);
  ASSERT_EQ(wait_exit(pid), 143) << read("2.err");
  EXPECT_NE(read("2.out").find("Resuming from"), std::string::npos) << read("2.out");
  EXPECT_NE(read("2.err").find("the same command resumes from it"), std::string::npos)
      << read("2.err");
  EXPECT_FALSE(fs::exists(dir_ / "r/region.json"));
  EXPECT_NE(checkpoint_inode(), 0u);

  // 3. The same command again finishes the run.
  ASSERT_EQ(wait_exit(spawn(args_, "3.out", "3.err")), 1) << read("3.err");
  EXPECT_NE(read("3.out").find("boxes already decided"), std::string::npos) << read("3.out");
  EXPECT_FALSE(fs::exists(qc::gain_region_checkpoint_path(dir_ / "r")));
  EXPECT_EQ(comparable("r/region.json"), comparable("whole/region.json"));
  EXPECT_NE(read("2.out").find("Removed " + ("r" / stale.filename()).string()), std::string::npos)
      << read("2.out");
  for (const auto& e : fs::directory_iterator(dir_ / "r")) {
    EXPECT_EQ(e.path().filename().string().find(".gain-region.checkpoint.tmp."), std::string::npos)
        << e.path() << " survived the resumed and finished run";
  }
}

TEST_F(GainRegionCheckpointCliTest, ACheckpointOfAnotherConfigurationIsRefused) {
  // A checkpoint of eso-gains at max_depth 8 (an empty state is enough to carry the hash).
  const auto other = qc::gain_region_preset("eso-gains", {"max_depth=8"});
  qc::write_gain_region_checkpoint(dir_ / "r", qc::gain_region_config_hash(other), {});
  const fs::path ck = qc::gain_region_checkpoint_path(dir_ / "r");
  const std::string before = read(ck);
  EXPECT_EQ(run("gain-region --preset eso-gains --set max_depth=9 --no-maps --out r"), 2);
  EXPECT_NE(read("stderr.txt").find("belongs to another configuration"), std::string::npos)
      << read("stderr.txt");
  EXPECT_EQ(read(ck), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "r"), fs::directory_iterator{}), 1)
      << "nothing but the checkpoint in r/";

  // A damaged checkpoint is refused the same way.
  std::ofstream(ck, std::ios::binary | std::ios::trunc) << "not a checkpoint";
  EXPECT_EQ(run("gain-region --preset eso-gains --set max_depth=8 --no-maps --out r"), 2);
  EXPECT_NE(read("stderr.txt").find("gain-region.checkpoint"), std::string::npos);
  EXPECT_EQ(read(ck), "not a checkpoint");

  // --restart ignores it; the finished run removes it.
  EXPECT_EQ(run("gain-region --preset eso-gains --set max_depth=8 --no-maps --restart --out r"), 1)
      << read("stderr.txt");
  EXPECT_FALSE(fs::exists(ck));
  EXPECT_TRUE(fs::exists(dir_ / "r/region.json"));
}

TEST_F(GainRegionCheckpointCliTest, ANegativeCheckpointIntervalIsBadInput) {
  EXPECT_EQ(run("gain-region --preset eso-gains --checkpoint-interval-s -1 --out r"), 2);
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

}  // namespace
