// SPDX-License-Identifier: MIT
#include "report/lyapunov_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace qc {
namespace {

LyapunovCheckResult sample_result() {
  LyapunovCheckResult r;
  ClaimEntry held;
  held.id = "thm1.ideal-attitude";
  held.kind = "assumption";
  held.system = "closed-loop";
  held.axis = "y";
  static_cast<Judgement&>(held) = judge_at_most(5.0, 8.0, "S", Verdict::kHoldsApproximately);
  held.values["max_abs_m_s2"] = 5.0;
  held.values["never"] = std::numeric_limits<double>::quiet_NaN();
  r.claims.push_back(held);
  ClaimEntry broken = held;
  broken.axis = "x";
  static_cast<Judgement&>(broken) = judge_at_most(9.77, 8.64, "S", Verdict::kHoldsApproximately);
  Counterexample x;
  x.trajectory = 1536;
  x.t_s = 0.02;
  x.replay = "quadcert lyapunov-check --replay 1536";
  broken.counterexample = x;
  r.claims.push_back(broken);
  ClaimEntry empty;
  empty.id = "thm2.V3dot-negative-outside-zeta0";
  empty.system = "ideal-inner-loop";
  empty.axis = "roll";
  static_cast<Judgement&>(empty) = vacuous("no sample had |zeta| > zeta0*");
  r.claims.push_back(empty);
  r.trajectories = 3;
  return r;
}

TEST(LyapunovReportTest, EntriesKeepTheirKeysAndAddTheJudgement) {
  const LyapunovCheckResult r = sample_result();
  const Json e = claim_entry_to_json(r.claims[0]);
  for (const char* key :
       {"id", "kind", "system", "axis", "statement", "verdict", "margin", "trajectories_checked",
        "samples_checked", "values", "threshold", "threshold_name", "value", "shown"}) {
    EXPECT_TRUE(e.contains(key)) << key;
  }
  EXPECT_EQ(e["verdict"], "holds-approximately");
  EXPECT_DOUBLE_EQ(e["margin"].get<double>(), 3.0);
  EXPECT_TRUE(e["values"]["never"].is_null());
  const Json v = claim_entry_to_json(r.claims[1]);
  EXPECT_EQ(v["verdict"], "violated");
  EXPECT_EQ(v["counterexample"]["trajectory"], 1536);
  EXPECT_EQ(v["counterexample"]["replay"], "quadcert lyapunov-check --replay 1536");
  const Json z = claim_entry_to_json(r.claims[2]);
  EXPECT_EQ(z["verdict"], "vacuous");
  EXPECT_EQ(z["shown"], false);
  EXPECT_EQ(z["reason"], "no sample had |zeta| > zeta0*");
}

TEST(LyapunovReportTest, SummaryCountsVacuousApartAndStatesTheExitRule) {
  const LyapunovCheckResult r = sample_result();
  const Json j = lyapunov_json(Scenario{}, LyapunovCheckOptions{}, LyapunovInvocation{}, r);
  EXPECT_EQ(j["summary"]["holds_approximately"], 1);
  EXPECT_EQ(j["summary"]["violated"], 1);
  EXPECT_EQ(j["summary"]["vacuous"], 1);
  EXPECT_EQ(j["summary"]["not_shown"], 1);
  EXPECT_EQ(j["summary"]["exit_status_rule"], kLyapunovExitRule);
  EXPECT_EQ(j["claims"].size(), 3u);
  for (const char* key : {"scenario", "controller", "options", "trajectories", "threads",
                          "wall_time_s", "claims", "summary"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const std::string text = lyapunov_text(r);
  EXPECT_NE(
      text.find("violated  thm1.ideal-attitude [closed-loop, x] (value 9.77, threshold 8.64)"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("summary: holds-approximately 1, violated 1, vacuous 1 of 3 entries; 1 not "
                      "shown"),
            std::string::npos)
      << text;
}

int run(const std::string& args) {
  return WEXITSTATUS(std::system((std::string(QUADCERT_BINARY) + " " + args).c_str()));
}

// The CLI: a non-finite evaluation is reported as not-judged and makes the exit status 1
// ("not shown") even where nothing is violated.
TEST(LyapunovReportCliTest, NonFiniteEvaluationIsNotJudgedAndNotShown) {
  namespace fs = std::filesystem;
  const fs::path out =
      fs::temp_directory_path() / ("qc_lyapunov_report_nonfinite_" + std::to_string(::getpid()));
  fs::remove_all(out);
  EXPECT_EQ(run("lyapunov-check --trajectory ideal --samples 2 --horizon 1 --no-plots --box "
                "error.e1=-1e300,1e300 --out " +
                out.string() + " > /dev/null"),
            1);
  std::ifstream in(out / "lyapunov.json");
  const Json j = Json::parse(in);
  bool seen = false;
  for (const auto& c : j["claims"]) {
    if (c["id"] == "thm1.V1-positive-definite" && c["axis"] == "x") {
      EXPECT_EQ(c["verdict"], "not-judged");
      EXPECT_EQ(c["reason"], kNonFiniteEvaluation);
      seen = true;
    }
    EXPECT_FALSE(c["verdict"] == "violated" && c.contains("value") && c["value"].is_null())
        << c.dump();
  }
  EXPECT_TRUE(seen);
  fs::remove_all(out);
}

}  // namespace
}  // namespace qc
