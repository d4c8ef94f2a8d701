// SPDX-License-Identifier: MIT
#include "estimators/bench_report.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace qc {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("qc_estimator_bench_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

int run(const std::string& args) {
  const std::string cmd =
      std::string(QUADCERT_BINARY) + " estimator-bench " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(BenchReportTest, JsonHasEveryRecordAndNullForUndefined) {
  EstimatorBenchOptions o = quick_options(EstimatorBenchOptions{});
  o.closed_loop_duration_s = 0.5;
  const auto r = run_estimator_bench(o);
  const fs::path dir = temp_dir("json");
  const auto out = write_bench_outputs(r, dir, false);
  ASSERT_EQ(out.files.size(), 2u);
  std::ifstream in(dir / "estimators.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["records"].size(), r.records.size());
  EXPECT_EQ(j["seed"], o.seed);
  bool saw_null_noise_gain = false;
  for (const auto& rec : j["records"]) {
    if (rec["noise_std"] == 0.0) {
      EXPECT_TRUE(rec["noise_gain"].is_null());
      saw_null_noise_gain = true;
    }
  }
  EXPECT_TRUE(saw_null_noise_gain);
  EXPECT_FALSE(j["verdict"]["paper_eso_stable_at_all_periods"].get<bool>());
  EXPECT_EQ(j["verdict"]["paper_eso_stability"]["verdict"], "violated");
  EXPECT_EQ(j["stability"].size(), r.stability.size());
  fs::remove_all(dir);
}

TEST(BenchReportTest, BadConfigExitsTwoAndWritesNothing) {
  const fs::path dir = temp_dir("bad");
  const fs::path cfg = dir.string() + ".toml";
  std::ofstream(cfg) << "[signals]\nunknown_key = 1\n";
  EXPECT_EQ(run("--config " + cfg.string() + " --out " + dir.string()), 2);
  EXPECT_FALSE(fs::exists(dir));
  std::ofstream(cfg) << "sample_periods_s = [0.0]\n";
  EXPECT_EQ(run("--config " + cfg.string() + " --out " + dir.string()), 2);
  EXPECT_FALSE(fs::exists(dir));
  fs::remove(cfg);
}

TEST(BenchReportTest, QuickRunExitsOneBecauseThePaperEsoIsUnstableAtTwoMilliseconds) {
  const fs::path dir = temp_dir("quick");
  EXPECT_EQ(run("--quick --no-plots --out " + dir.string()), 1);
  EXPECT_TRUE(fs::exists(dir / "estimators.json"));
  EXPECT_TRUE(fs::exists(dir / "estimators.md"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace qc
