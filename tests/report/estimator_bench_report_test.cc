// SPDX-License-Identifier: MIT
#include "quadcert/report/estimator_bench_report.h"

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

TEST(BenchReportTest, MapScriptCirclesTheReferencePointAndStatesTheFixedValues) {
  EstimatorBenchOptions o = quick_options(EstimatorBenchOptions{});
  o.closed_loop_duration_s = 0.5;
  const auto r = run_estimator_bench(o);
  ASSERT_FALSE(r.maps.empty());
  const std::string gp = estimator_bench_map_script(r, 0);
  // kappa = 1 at the nominal delta1 (Table 2 roll: 0.01 rad/s), once in every panel.
  const std::string marker = "'+' using (1):(0.01) every ::0::0 with points pt 6";
  int panels = 0, markers = 0;
  for (auto at = gp.find("\nplot "); at != std::string::npos; at = gp.find("\nplot ", at + 1))
    ++panels;
  for (auto at = gp.find(marker); at != std::string::npos; at = gp.find(marker, at + 1)) ++markers;
  EXPECT_GT(panels, 0);
  EXPECT_EQ(markers, panels) << gp;
  // The fixed values in the title: T, the step, b0, alpha, the gains kappa scales, delta1.
  const std::string title = gp.substr(
      gp.find("set multiplot"), gp.find('\n', gp.find("set multiplot")) - gp.find("set multiplot"));
  for (const char* part :
       {"T = 1 ms", "step 10 rad/s^2", "b0 = 500", "alpha = 0.5", "beta1* = 1.4e+03 1/s",
        "reference point kappa = 1, delta1 = 0.01 rad/s"}) {
    EXPECT_NE(title.find(part), std::string::npos) << part << " in " << title;
  }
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
