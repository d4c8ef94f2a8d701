// SPDX-License-Identifier: MIT
#include "quadcert/report/falsify_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace qc {
namespace {

FalsifyProblem small_problem() {
  FalsifyProblem p;
  p.disturbance.bound = 1.0;
  p.disturbance.pieces = 2;
  p.error.step_s = 0.02;
  p.error.horizon_s = 2.0;
  p.validate();
  return p;
}

TEST(FalsifyReportTest, SingleMethodJsonHasTheIssueKeysAndAStringStatus) {
  const FalsifyProblem p = small_problem();
  SearchOptions o;
  o.budget = 10;
  const FalsifyResult r = run_falsify(p, {FalsifyMethod::kRandom}, o);
  const FalsifyReportInput in{&p, &o, "random", "quadcert falsify ..."};
  const nlohmann::json j = falsify_json(in, r);
  for (const char* key :
       {"system", "axis", "objective", "class", "method", "budget", "evaluations", "best_value",
        "best_parameters", "wall_time_s", "optimizer_status", "verdict", "history", "replay"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_FALSE(j.contains("comparison"));
  EXPECT_TRUE(j["optimizer_status"].is_string());
  EXPECT_EQ(j["evaluations"], 10);
  EXPECT_EQ(j["best_parameters"].size(), 2u);
  EXPECT_TRUE(j["verdict"]["threshold"].is_null());  // no claim: +infinity is written as null
  // The history is non-decreasing and ends at the best value.
  double last = -1e300;
  for (const auto& h : j["history"]) {
    EXPECT_GE(h[1].get<double>(), last);
    last = h[1].get<double>();
  }
  EXPECT_EQ(last, j["best_value"].get<double>());
}

TEST(FalsifyReportTest, WritesTheDisturbanceOfTheBestMethodOnTheSystemGrid) {
  const FalsifyProblem p = small_problem();
  SearchOptions o;
  o.budget = 10;
  const FalsifyResult r = run_falsify(p, {FalsifyMethod::kRandom, FalsifyMethod::kDirectL}, o);
  const FalsifyReportInput in{&p, &o, "all", ""};
  const auto dir =
      std::filesystem::temp_directory_path() / ("qc_falsify_report_" + std::to_string(::getpid()));
  write_falsify_outputs(in, r, dir, false);
  std::ifstream csv(dir / "disturbance.csv");
  std::string line;
  long rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line, "t_s,d_m_s2");  // the acceleration disturbance, named with its unit
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 101);  // 2 s at 0.02 s, both ends
  const auto j = nlohmann::json::parse(std::ifstream(dir / "falsify.json"));
  EXPECT_EQ(j["comparison"].size(), 2u);
  EXPECT_TRUE(j["optimizer_status"].is_object());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace qc
