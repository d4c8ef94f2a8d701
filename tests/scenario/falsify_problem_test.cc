// SPDX-License-Identifier: MIT
#include "quadcert/scenario/falsify_problem.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "quadcert/core/error.h"

namespace qc {
namespace {

FalsifySpec basic() {
  FalsifySpec s;
  s.system = "error-system";
  s.axis = "y";
  s.objective = "peak-position-error";
  s.disturbance_class = "piecewise-constant";
  return s;
}

std::string message_of(const FalsifySpec& s) {
  try {
    build_falsify_problem(s);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(FalsifyProblemSpecTest, ScenarioGivesTheAxisGainsAndSettingsApplyInOrder) {
  FalsifySpec s = basic();
  s.settings = {{"bound", "3"}, {"pieces", "4"}, {"bound", "1.5"}};
  const FalsifyProblem p = build_falsify_problem(s);
  EXPECT_EQ(p.axis, 1);
  EXPECT_EQ(p.error.gains.l, 7.6);  // Table 1: l = 7.6 on y
  EXPECT_EQ(p.disturbance.bound, 1.5);
  EXPECT_EQ(p.disturbance.pieces, 4);
}

TEST(FalsifyProblemSpecTest, BadInputNamesWhatIsWrong) {
  FalsifySpec s = basic();
  s.settings = {{"bond", "3"}};
  EXPECT_NE(message_of(s).find("bond"), std::string::npos);
  s.settings = {{"bound", "-1"}};
  EXPECT_NE(message_of(s).find("bound"), std::string::npos);
  s.settings = {{"bound", "x"}};
  EXPECT_NE(message_of(s).find("number"), std::string::npos);
  s = basic();
  s.disturbance_class = "steps";
  EXPECT_NE(message_of(s).find("steps"), std::string::npos);
  s = basic();
  s.objective = "m1";
  EXPECT_NE(message_of(s).find("does not fit"), std::string::npos);
  EXPECT_THROW(split_falsify_setting("bound"), InvalidInput);
}

TEST(FalsifyProblemSpecTest, ProblemFileHasStrictKeysAndCommandLineOverridesIt) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("qc_falsify_spec_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.toml", bad = dir / "bad.toml";
  std::ofstream(good) << "system = \"inner-loop\"\naxis = \"yaw\"\nobjective = \"m1\"\n"
                         "class = \"sinusoids\"\nbudget = 20\n[set]\nbound = 50.0\n";
  std::ofstream(bad) << "system = \"inner-loop\"\nbugdet = 20\n";
  const FalsifySpec f = load_falsify_problem_file(good.string());
  EXPECT_EQ(f.system, "inner-loop");
  EXPECT_EQ(*f.budget, 20);
  FalsifySpec over;
  over.settings = {{"bound", "10"}};
  over.budget = 30;
  const FalsifySpec m = merge_falsify_specs(f, over);
  EXPECT_EQ(*m.budget, 30);
  const FalsifyProblem p = build_falsify_problem(m);
  EXPECT_EQ(p.axis, 2);
  EXPECT_EQ(p.disturbance.bound, 10.0);
  try {
    load_falsify_problem_file(bad.string());
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("bugdet"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

/// The message of load_falsify_problem_file for a file holding `text`.
std::string problem_file_error(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("qc_falsify_where_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  std::string message;
  try {
    load_falsify_problem_file(path);
  } catch (const InvalidInput& e) {
    message = e.what();
  }
  std::filesystem::remove_all(dir);
  return message;
}

TEST(FalsifyProblemSpecTest, ProblemFileErrorsGiveFileLineAndColumn) {
  // Line and column (1-based) of the key or value, as the scenario and gain-region readers
  // give them: "bugdet" starts at line 2, column 3; "bonud" at line 3, column 1; the string
  // budget's value at line 2, column 10.
  const auto has = [](const std::string& message, const std::string& needle) {
    return message.find(needle) != std::string::npos;
  };
  std::string m = problem_file_error("a.toml", "system = \"inner-loop\"\n  bugdet = 20\n");
  EXPECT_TRUE(has(m, "a.toml:2:3: unknown key 'bugdet' (allowed: system, ")) << m;
  m = problem_file_error("b.toml", "system = \"inner-loop\"\n[set]\nbonud = 2.0\n");
  EXPECT_TRUE(has(m, "b.toml:3:1: unknown key 'set.bonud' (allowed: bound, ")) << m;
  m = problem_file_error("c.toml", "system = 3\n");
  EXPECT_TRUE(has(m, "c.toml:1:10: system: expected a string, got an integer")) << m;
  m = problem_file_error("d.toml", "system = \"inner-loop\"\nbudget = \"20\"\n");
  EXPECT_TRUE(has(m, "d.toml:2:10: budget: expected an integer, got a string")) << m;
  m = problem_file_error("e.toml", "system = \"inner-loop\"\n[set]\nchannels = 1\n");
  EXPECT_TRUE(has(m, "e.toml:3:12: set.channels: expected a string, got an integer")) << m;
  m = problem_file_error("f.toml", "system = \"inner-loop\nbudget = 1\n");
  EXPECT_TRUE(has(m, "f.toml:1:") && has(m, "malformed TOML")) << m;
}

/// The message of build_falsify_problem for the problem file holding `text`, merged with
/// `over` (the command line).
std::string problem_error(const std::string& text, const FalsifySpec& over = {}) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("qc_falsify_value_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "v.toml").string();
  std::ofstream(path) << text;
  std::string message;
  try {
    build_falsify_problem(merge_falsify_specs(load_falsify_problem_file(path), over));
  } catch (const InvalidInput& e) {
    message = e.what();
  }
  std::filesystem::remove_all(dir);
  return message;
}

TEST(FalsifyProblemSpecTest, ValueErrorsOfTheProblemFileGiveWhereTheFileSetThem) {
  const std::string head =
      "system = \"inner-loop\"\nobjective = \"m1\"\nclass = \"sinusoids\"\n[set]\n";
  // Line 5, column 9: the value of bound.
  std::string m = problem_error(head + "bound = -2.0\n");
  EXPECT_NE(m.find("v.toml:5:9: bound = -2: must be"), std::string::npos) << m;
  m = problem_error(head + "pieces = \"x\"\n");
  EXPECT_NE(m.find("v.toml:5:10: set.pieces = x: the value must be a number"), std::string::npos)
      << m;
  m = problem_error("system = \"inner-lop\"\nobjective = \"m1\"\nclass = \"sinusoids\"\n");
  EXPECT_NE(m.find("v.toml:1:10: system = inner-lop: unknown system"), std::string::npos) << m;
  // A value the command line overrides is not the file's: no place in the file.
  FalsifySpec over;
  over.settings = {{"bound", "-3"}};
  m = problem_error(head + "bound = 2.0\n", over);
  EXPECT_EQ(m.rfind("bound = -3: must be", 0), 0u) << m;
}

TEST(FalsifyProblemSpecTest, ClosedLoopTextSettingsFromTheCommandLineAndTheProblemFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("qc_falsify_closed_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "closed.toml";
  std::ofstream(file) << "system = \"closed-loop\"\nobjective = \"spec\"\n"
                         "class = \"piecewise-constant\"\n[set]\nhorizon_s = 2.0\n"
                         "channels = \"torque.yaw,force.z\"\nspec = \"max_tilt_deg<=30\"\n"
                         "[set.search]\n\"initial.z\" = \"-1,1\"\n";
  const FalsifySpec f = load_falsify_problem_file(file.string());
  std::filesystem::remove_all(dir);
  FalsifySpec over;
  over.settings = {{"search.initial.z", "-2,2"}, {"search.gust.start_s", "0,1"}};
  const FalsifyProblem p = build_falsify_problem(merge_falsify_specs(f, over));
  EXPECT_EQ(p.system, FalsifySystem::kClosedLoop);
  EXPECT_EQ(p.closed.channels, (std::vector<int>{5, 2}));
  EXPECT_EQ(p.closed.spec.metric, "max_tilt_deg");
  EXPECT_EQ(p.closed.spec.bound, 30.0);
  EXPECT_EQ(p.closed.scenario.duration_s, 2.0);
  EXPECT_EQ(p.disturbance.horizon_s, 2.0);
  ASSERT_EQ(p.closed.variables.size(), 2u);  // the later initial.z replaced the file's
  EXPECT_EQ(p.closed.variables[0].lo, -2.0);
  EXPECT_EQ(p.closed.variables[1].name, "gust.start_s");
  EXPECT_EQ(p.lower().size(), 2u * 10u + 2u);  // two channels of 10 pieces, two variables
  FalsifySpec other = basic();
  other.settings = {{"channels", "force.x"}};
  EXPECT_NE(message_of(other).find("closed-loop only"), std::string::npos);
}

// Found by fuzz/falsify_problem_fuzz.cc in CI: a scenario name longer than NAME_MAX escaped as
// std::filesystem::filesystem_error; it is an unknown scenario (InvalidInput, exit 2).
TEST(FalsifyProblemSpecTest, FuzzRegressionsAScenarioNameTooLongForTheFileSystemIsUnknown) {
  const std::string path =
      std::string(QUADCERT_SOURCE_DIR) +
      "/tests/data/fuzz-regressions/falsify_problem/scenario-name-too-long.toml";
  try {
    FalsifySpec spec = merge_falsify_specs(load_falsify_problem_file(path), FalsifySpec{});
    if (spec.method.empty()) spec.method = "all";
    (void)build_falsify_problem(spec);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("unknown scenario"), std::string::npos) << e.what();
  }
}

// Found by fuzz/falsify_problem_fuzz.cc: toml++'s value<int64_t>() converted the float 1e200
// before checking its range (undefined behaviour); budget and seed beyond 2^63 are now refused
// as any other non-integer. An integral float within range is still read (budget = 30.0).
TEST(FalsifyProblemSpecTest, FuzzRegressionsAFloatBudgetOrSeedBeyondInt64IsRefused) {
  const std::string dir = std::string(QUADCERT_SOURCE_DIR) + "/tests/data/fuzz-regressions/";
  const auto message = [](const std::string& path) {
    try {
      load_falsify_problem_file(path);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(dir + "falsify_problem/budget-1e200.toml").find("budget: expected an integer"),
            std::string::npos);
  EXPECT_NE(message(dir + "falsify_problem/seed-1e300.toml")
                .find("seed: expected a non-negative integer"),
            std::string::npos);
  const auto file = std::filesystem::temp_directory_path() /
                    ("qc_falsify_float_budget_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(file) << "system = \"error-system\"\nbudget = 30.0\nseed = 2.0\n";
  const FalsifySpec f = load_falsify_problem_file(file.string());
  std::filesystem::remove(file);
  EXPECT_EQ(*f.budget, 30);
  EXPECT_EQ(*f.seed, 2u);
}

}  // namespace
}  // namespace qc
