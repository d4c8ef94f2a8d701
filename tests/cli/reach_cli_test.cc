// SPDX-License-Identifier: MIT
// `quadcert reach`: bad input exits 2 writing nothing; a run writes reach.json with the verdict
// of each requirement and exits 0 when all are certified; SIGINT stops it within a second with
// 130 and nothing written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "../support/cli_run.h"

namespace {

namespace fs = std::filesystem;

class ReachCliTest : public qc::test::CliTest {
 protected:
  ReachCliTest() {
    stdout_target_ = dir_.string() + ".stdout";
    stderr_target_ = dir_.string() + ".stderr";
  }
  ~ReachCliTest() override {
    std::error_code ignored;
    fs::remove(stdout_target_, ignored);
    fs::remove(stderr_target_, ignored);
  }
  std::string err() const { return qc::test::read_text(stderr_target_); }
  std::string out() const { return qc::test::read_text(stdout_target_); }
  bool empty_dir() const { return fs::directory_iterator(dir_) == fs::directory_iterator{}; }
};

TEST_F(ReachCliTest, BadInputExitsTwoAndWritesNothing) {
  for (const auto& [args, needle] : std::vector<std::pair<std::string, std::string>>{
           {"reach --system paper-sim --out r", "--system = 'paper-sim'"},
           {"reach --system arch-quad --delta -1 --out r", "--delta = -1"},
           {"reach --system arch-quad --step 0 --out r", "--step = 0"},
           {"reach --system arch-quad --max-pieces 0 --out r", "--max-pieces = 0"},
           {"reach --system arch-quad --max-pieces 70000 --out r", "--max-pieces = 70000"},
           {"reach --system arch-quad --step 1e-5 --out r", "--step = 1e-05"},
           {"reach --system arch-quad --seed -1 --out r", "--seed"},
           {"reach --system arch-quad --out ''", "--out = ''"},
           {"reach --out r", "--system"},
           {"reach --system arch-quad --spec nothing.toml --out r", "--spec = 'nothing.toml'"}}) {
    EXPECT_EQ(run(args), 2) << args << "\n" << err();
    EXPECT_NE(err().find(needle), std::string::npos) << args << "\n" << err();
    EXPECT_TRUE(empty_dir()) << args;
  }
}

TEST_F(ReachCliTest, DeltaPointOneIsCertifiedAndReported) {
  ASSERT_EQ(run("reach --system arch-quad --delta 0.1 --simulations 10 --no-plots --out r"), 0)
      << err();
  const auto j = nlohmann::json::parse(read("r/reach.json"));
  EXPECT_EQ(j["verdict"], "certified");
  ASSERT_EQ(j["runs"].size(), 1u);
  const auto& run0 = j["runs"][0];
  EXPECT_EQ(run0["delta"], 0.1);
  ASSERT_EQ(run0["requirements"].size(), 3u);
  for (const auto& q : run0["requirements"]) {
    EXPECT_EQ(q["verdict"], "certified") << q.dump();
    EXPECT_GT(q["margin"].get<double>(), 0.0);
  }
  EXPECT_EQ(run0["per_step"]["t1_s"].size(), 500u);
  EXPECT_EQ(run0["per_step"]["outputs"]["x3"]["lo"].size(), 500u);
  EXPECT_NE(j["command"].get<std::string>().find("--delta 0.1"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "r/flowpipe-delta-0.1.csv"));
  EXPECT_NE(out().find("Delta = 0.1: certified"), std::string::npos) << out();
}

// A specification file's mistake is reported at its line and column, before any work.
TEST_F(ReachCliTest, SpecFileMistakesExitTwoWithLineAndColumn) {
  {
    std::ofstream(dir_ / "spec.toml") << "[[requirement]]\noutput = \"height\"\nbelow = 1.4\n"
                                         "at_s = 4.995\n";
  }
  EXPECT_EQ(run("reach --system arch-quad --spec spec.toml --out r"), 2) << err();
  EXPECT_NE(err().find("spec.toml:4:8: requirement[0].at_s = 4.995"), std::string::npos) << err();
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

TEST_F(ReachCliTest, SigintStopsWithinASecondWritingNothing) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir_.c_str()) != 0) _exit(99);
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(QUADCERT_BINARY, QUADCERT_BINARY, "reach", "--system", "arch-quad", "--out", "r",
            static_cast<char*>(nullptr));
    _exit(98);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const auto sent = std::chrono::steady_clock::now();
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_LT(seconds, 1.0);
  EXPECT_FALSE(fs::exists(dir_ / "r/reach.json"));
}

}  // namespace
