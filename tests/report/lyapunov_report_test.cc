// SPDX-License-Identifier: MIT
#include "quadcert/report/lyapunov_report.h"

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

TEST(LyapunovReportTest, TextGivesTheUnitOfEveryValueThresholdAndMargin) {
  LyapunovCheckResult r = sample_result();
  r.claims[0].unit = "m/s^2";
  r.claims[1].unit = "m/s^2";
  ClaimEntry ratio = r.claims[1];
  ratio.id = "thm2.exact-b0";
  ratio.unit = "-";
  r.claims.push_back(ratio);
  const std::string text = lyapunov_text(r);
  EXPECT_NE(text.find("[closed-loop, y] margin 3 m/s^2 (value 5 m/s^2 <= threshold 8 m/s^2)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("[closed-loop, x] (value 9.77 m/s^2, threshold 8.64 m/s^2)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("thm2.exact-b0 [closed-loop, x] (value 9.77, threshold 8.64, dimensionless)"),
            std::string::npos)
      << text;
  EXPECT_EQ(claim_entry_to_json(r.claims[0])["unit"], "m/s^2");
  EXPECT_FALSE(claim_entry_to_json(r.claims[2]).contains("unit"));  // no value: no unit
}

TEST(LyapunovReportTest, TrajectoryScriptMarksTheCounterexampleTimeAndTheThreshold) {
  ClaimEntry c;
  c.id = "thm1.V1dot-negative";
  c.system = "ideal-error-system";
  c.axis = "x";
  c.unit = "m/s^3";
  c.plot_trajectory = 7;
  static_cast<Judgement&>(c) = judge_below(0.25, 0.0, "0 (V1' negative away from the origin)");
  Counterexample x;
  x.trajectory = 7;
  x.t_s = 2.5;
  c.counterexample = x;
  const TrajectoryRef ref{TrajectoryRef::kErrorSystem, 0, 7};
  const std::string gp = lyapunov_trajectory_script(c, ref, "/tmp/trajectory-7.csv");
  EXPECT_NE(gp.find("set arrow 1 from 2.5, graph 0 to 2.5, graph 1 nohead"), std::string::npos)
      << gp;
  EXPECT_NE(gp.find("'counterexample t = 2.5 s'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("violated: value 0.25 m/s^3, threshold 0 m/s^3 (0 (V1' negative"),
            std::string::npos)
      << gp;
  EXPECT_NE(gp.find("0 with lines dt 3 lw 2 lc rgb '#c00000' title 'threshold 0 m/s^3'"),
            std::string::npos)
      << gp;
  EXPECT_NE(gp.find("noenhanced"), std::string::npos) << gp;
  // A value that is not the plotted V' (condition (23): alpha1) gets its threshold in the title
  // only, and a sample that is not a counterexample is called the worst one.
  c.id = "thm2.condition-23";
  c.unit = "(rad/s)^(1-sigma1)/s";
  static_cast<Judgement&>(c) = judge_above(60.0, 56.9524, "M1/fal(zeta0), condition (23)");
  c.counterexample = x;
  const std::string g2 = lyapunov_trajectory_script(c, {TrajectoryRef::kInnerLoop, 0, 7}, "t.csv");
  EXPECT_NE(g2.find("holds: value 60 (rad/s)^(1-sigma1)/s, threshold 56.9524 (rad/s)^(1-sigma1)/s"),
            std::string::npos)
      << g2;
  EXPECT_NE(g2.find("'worst sample t = 2.5 s'"), std::string::npos) << g2;
  EXPECT_EQ(g2.find("title 'threshold"), std::string::npos) << g2;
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

// Every value and threshold lyapunov-check prints carries a unit (or says it is
// dimensionless).
TEST(LyapunovReportCliTest, EveryPrintedValueAndThresholdHasAUnit) {
  namespace fs = std::filesystem;
  const fs::path out =
      fs::temp_directory_path() / ("qc_lyapunov_report_units_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  run("lyapunov-check --samples 16 --closed-loop-samples 2 --no-plots --no-invariant --out " +
      (out / "run").string() + " > " + (out / "stdout.txt").string());
  std::ifstream in(out / "stdout.txt");
  int judged = 0;
  for (std::string line; std::getline(in, line);) {
    for (const std::string word : {"(value ", "threshold ", "margin "}) {
      for (auto at = line.find(word); at != std::string::npos; at = line.find(word, at + 1)) {
        std::size_t end = at + word.size();
        while (end < line.size() &&
               std::string("0123456789.e+-").find(line[end]) != std::string::npos)
          ++end;
        if (end == at + word.size()) continue;  // a word, not a number ("threshold 8 ...")
        ++judged;
        const std::string rest = line.substr(end);
        const bool unit = rest.size() > 1 && rest[0] == ' ' && rest[1] != '(';
        const bool unit_in_parens = rest.rfind(" (", 0) == 0 || rest.rfind(" (rad/s)", 0) == 0;
        EXPECT_TRUE(unit || unit_in_parens || line.find(", dimensionless") != std::string::npos)
            << line;
      }
    }
  }
  EXPECT_GT(judged, 0);
  fs::remove_all(out);
}

}  // namespace
}  // namespace qc
