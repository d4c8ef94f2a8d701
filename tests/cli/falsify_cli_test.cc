// SPDX-License-Identifier: MIT
// End-to-end tests of `quadcert falsify`: run the built program (QUADCERT_BINARY) in a fresh
// folder and read what it wrote.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "../support/cli_run.h"

namespace {

namespace fs = std::filesystem;

using FalsifyCliTest = qc::test::CliTest;

/// A fast problem: the x error system over 4 s (200 RK4 steps), 2 pieces of |d| <= 2.
const std::string kSmall =
    "falsify --system error-system --axis x --objective peak-position-error --class "
    "piecewise-constant --set bound=2 --set pieces=2 --set horizon_s=4 --set step_s=0.02 "
    "--budget 30 --no-plots --out out";

TEST_F(FalsifyCliTest, MethodAllWritesTheJsonWithEveryKeyAndOneEntryPerMethod) {
  ASSERT_EQ(run(kSmall), 0) << read("stderr.txt");
  const auto j = nlohmann::json::parse(read("out/falsify.json"));
  for (const char* key : {"system", "axis", "objective", "class", "method", "budget", "evaluations",
                          "best_value", "best_parameters", "wall_time_s", "optimizer_status",
                          "verdict", "history", "methods", "comparison", "replay"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // peak-position-error makes no claim without --set threshold=...: nothing is judged.
  EXPECT_EQ(j["verdict"]["word"], "not-judged");
  EXPECT_EQ(j["verdict"]["verdict"], "not-judged");
  EXPECT_TRUE(j["verdict"]["threshold"].is_null());
  EXPECT_NE(j["verdict"]["reason"].get<std::string>().find("no threshold set"), std::string::npos);
  EXPECT_EQ(j["axis"], "x");
  EXPECT_EQ(j["class"]["bound"], 2.0);
  // random, isres, crs2, direct-l, mlsl, multistart, ipopt, cmaes
  EXPECT_EQ(j["methods"].size(), 8u);
  for (const auto& m : j["methods"]) EXPECT_LE(m["evaluations"].get<long>(), 30);
  // d ≡ D is in the class: the best is at least the constant-D response, and the supremum
  // tan(D/m)/k = 0.1838 is an upper bound.
  EXPECT_LE(j["best_value"].get<double>(), std::tan(2.0 / 5.0) / 2.3 * (1.0 + 1e-4));
  EXPECT_TRUE(fs::exists(dir_ / "out/disturbance.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out/response.csv"));
}

TEST_F(FalsifyCliTest, ThresholdBelowTheReachablePeakIsACounterexampleWithExitOne) {
  ASSERT_EQ(run(kSmall + " --method direct-l --set threshold=0.05"), 1) << read("stderr.txt");
  const auto j = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_EQ(j["verdict"]["word"], "counterexample");
  EXPECT_TRUE(j["optimizer_status"].is_string());
}

TEST_F(FalsifyCliTest, BadInputExitsTwoAndWritesNothing) {
  const std::string base = "falsify --out out --budget 5 ";
  for (const std::string& args :
       {base + "--system error-system --objective peak-position-error --class steps",
        base + "--system plant --objective m1 --class sinusoids",
        base + "--system error-system --objective m1 --class sinusoids",
        base + "--system error-system --axis roll --objective v1dot --class sinusoids",
        base + "--system error-system --objective v1dot --class sinusoids --method newton",
        base + "--system error-system --objective v1dot --class sinusoids --set bound=0",
        base + "--system error-system --objective v1dot --class sinusoids "
               "--set frequency_lo_hz=3 --set frequency_hi_hz=1",
        base + "--system inner-loop --objective v3dot --class sinusoids --method ipopt",
        base + "--system inner-loop --objective v3dot --class piecewise-constant --method ipopt",
        std::string("falsify --out out --budget 0 --system error-system --objective v1dot "
                    "--class sinusoids")}) {
    EXPECT_EQ(run(args), 2) << args << "\n" << read("stderr.txt");
    EXPECT_FALSE(fs::exists(dir_ / "out")) << args;
  }
}

TEST_F(FalsifyCliTest, SizesSeedAndOutAreCheckedFirstExitTwoNamingTheLimit) {
  const std::string base =
      "falsify --system error-system --axis x --objective peak-position-error --class "
      "piecewise-constant ";
  const std::pair<std::string, std::string> cases[] = {
      {base + "--set pieces=100000000 --out out", "pieces = 100000000"},
      {base + "--budget 1000000000000 --out out", "budget = 1000000000000"},
      {base + "--set step_s=1e-9 --out out", "samples per evaluation"},
      {"falsify --system error-system --objective v1dot --class sinusoids --set "
       "sinusoids=100000 --out out",
       "sinusoids = 100000"},
      {base + "--budget 300000 --out out", "integration steps"},  // 7 x 300000 x 2000 steps
      {base + "--seed -1 --out out", "--seed = -1"},
      {base + "--budget 5 --out ''", "--out = ''"},
      {base + "--budget 5 --out file.txt", "--out = 'file.txt'"},
  };
  std::ofstream(dir_ / "file.txt") << "mine\n";
  for (const auto& [args, message] : cases) {
    EXPECT_EQ(run(args), 2) << args << "\n" << read("stderr.txt");
    EXPECT_NE(read("stderr.txt").find(message), std::string::npos) << args << "\n"
                                                                   << read("stderr.txt");
    EXPECT_FALSE(fs::exists(dir_ / "out")) << args;
  }
  EXPECT_EQ(read("file.txt"), "mine\n");
  if (::geteuid() != 0) {  // root writes into a read-only folder
    fs::create_directory(dir_ / "ro");
    fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_EQ(run(base + "--budget 5 --out ro"), 2) << read("stderr.txt");
    EXPECT_TRUE(fs::is_empty(dir_ / "ro"));
  }
}

TEST_F(FalsifyCliTest, ARerunRemovesThePreviousRunsFilesListedInTheManifestOnly) {
  // A previous run's plot, listed in the manifest, and a user's own file beside it.
  fs::create_directory(dir_ / "out");
  std::ofstream(dir_ / "out" / "disturbance.png") << "old plot";
  std::ofstream(dir_ / "out" / "notes.txt") << "mine";
  std::ofstream(dir_ / "out" / ".quadcert-manifest") << "disturbance.png\n";
  ASSERT_EQ(run(kSmall + " --method random"), 0) << read("stderr.txt");
  EXPECT_FALSE(fs::exists(dir_ / "out" / "disturbance.png"));  // --no-plots: no new PNG
  EXPECT_EQ(read("out/notes.txt"), "mine");
  const std::string manifest = read("out/.quadcert-manifest");
  for (const char* f : {"falsify.json", "history.csv", "disturbance.csv", "response.csv"})
    EXPECT_NE(manifest.find(f), std::string::npos) << f << "\n" << manifest;
  EXPECT_EQ(manifest.find("notes.txt"), std::string::npos) << manifest;
  EXPECT_EQ(manifest.find(".png"), std::string::npos) << manifest;
}

TEST_F(FalsifyCliTest, SigtermStopsALongSearchWithinTwoSecondsExit143NothingWritten) {
  // isres over 200000 simulations of 2000 RK4 steps runs for about 90 s.
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir_.c_str()) != 0) _exit(99);
    if (std::freopen("stderr.txt", "w", stderr) == nullptr ||
        std::freopen("/dev/null", "w", stdout) == nullptr)
      _exit(97);
    ::execl(QUADCERT_BINARY, QUADCERT_BINARY, "falsify", "--system", "error-system", "--axis", "x",
            "--objective", "peak-position-error", "--class", "piecewise-constant", "--method",
            "isres", "--budget", "200000", "--out", "out", "--no-plots",
            static_cast<char*>(nullptr));
    _exit(98);
  }
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_LT(stop_s, 2.0);
  EXPECT_FALSE(fs::exists(dir_ / "out"));  // no file of the run was complete
  EXPECT_NE(read("stderr.txt").find("interrupted by SIGTERM"), std::string::npos)
      << read("stderr.txt");
}

TEST_F(FalsifyCliTest, V1dotWithARadiusNoSampleReachesIsVacuousWithoutANumber) {
  ASSERT_EQ(run("falsify --system error-system --axis x --objective v1dot --class "
                "piecewise-constant --set bound=0.01 --set pieces=2 --set horizon_s=4 --set "
                "radius=10 --method random --budget 5 --no-plots --out out"),
            0)
      << read("stderr.txt");
  const auto j = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_EQ(j["verdict"]["verdict"], "vacuous");
  EXPECT_EQ(j["verdict"]["word"], "vacuous");
  EXPECT_TRUE(j["best_value"].is_null());
  EXPECT_EQ(j["details"]["samples_in_domain"], 0.0);
  const std::string out = read("stdout.txt");
  EXPECT_NE(out.find("Verdict: vacuous"), std::string::npos) << out;
  EXPECT_EQ(out.find("e+308"), std::string::npos) << out;
}

TEST_F(FalsifyCliTest, DefaultThresholdsAreTheClaimsOfTheirObjectives) {
  // v1dot: Theorem 1 (V1' < 0 at the radius), threshold 0, judged without --set threshold.
  ASSERT_EQ(run("falsify --system error-system --axis x --objective v1dot --class "
                "piecewise-constant --set bound=2 --set pieces=2 --set horizon_s=4 --method "
                "random --budget 5 --no-plots --out out"),
            1)
      << read("stderr.txt");
  auto j = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_EQ(j["verdict"]["threshold"], 0.0);
  EXPECT_EQ(j["verdict"]["word"], "counterexample");
  // m1: condition (23), alpha1·fal(zeta0) = 15·sqrt(0.05).
  ASSERT_EQ(run("falsify --system inner-loop --axis roll --objective m1 --class "
                "piecewise-constant --set pieces=2 --set horizon_s=0.5 --set settle_s=0.1 "
                "--method random --budget 3 --no-plots --out out"),
            0)
      << read("stderr.txt");
  j = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_NEAR(j["verdict"]["threshold"].get<double>(), 3.3541019662496843, 1e-12);
}

TEST_F(FalsifyCliTest, EveryPlotScriptIsAcceptedByGnuplot) {
  // Labels are single-quoted in the scripts; a bad one is reported as "not rendered: <gnuplot's
  // message>" on stderr. Without gnuplot nothing is rendered and there is nothing to check.
  for (const std::string& args :
       {std::string("falsify --system inner-loop --axis roll --objective m1 --class "
                    "piecewise-constant --set pieces=2 --set horizon_s=0.5 --set settle_s=0.1 "
                    "--method random --budget 3 --out out"),
        kSmall.substr(0, kSmall.find(" --no-plots")) + " --method random --out out",
        std::string(
            "falsify --system closed-loop --objective spec --class piecewise-constant "
            "--set bound=0.2 --set pieces=2 --set horizon_s=1 --set 'spec=max_tilt_deg<=1' --set "
            "channels=force.y,torque.roll --method random --budget 2 --out out")}) {
    const int status = run(args);
    EXPECT_TRUE(status == 0 || status == 1) << args << "\n" << read("stderr.txt");
    const std::string err = read("stderr.txt");
    if (err.find("gnuplot cannot be run") != std::string::npos) continue;
    EXPECT_EQ(err.find("not rendered"), std::string::npos) << args << "\n" << err;
    EXPECT_TRUE(fs::exists(dir_ / "out" / "disturbance.png")) << args;
  }
}

/// A fast closed-loop problem: paper-sim for 1 s, force x and roll torque, an initial offset.
const std::string kClosed =
    "falsify --system closed-loop --objective spec --class piecewise-constant --set bound=0.2 "
    "--set pieces=2 --set horizon_s=1 --set channels=force.x,torque.roll "
    "--set search.initial.x=-0.1,0.1 --set 'spec=max_tilt_deg<=1' --budget 4 --method random "
    "--no-plots --out out";

TEST_F(FalsifyCliTest, DisturbanceAndResponseCsvsHaveOneNamedColumnPerChannel) {
  // The closed loop: disturbance.csv has every channel (the replay input), response.csv one
  // column per searched channel, named with its unit, and both agree sample by sample.
  ASSERT_EQ(run(kClosed), 1) << read("stderr.txt");
  std::istringstream dist(read("out/disturbance.csv")), resp(read("out/response.csv"));
  std::string dline, rline;
  std::getline(dist, dline);
  std::getline(resp, rline);
  EXPECT_EQ(dline,
            "t_s,force_x_N,force_y_N,force_z_N,torque_roll_Nm,torque_pitch_Nm,torque_yaw_Nm");
  EXPECT_EQ(rline, "t_s,force_x_N,torque_roll_Nm,position_error_m,tilt_deg");
  ASSERT_TRUE(std::getline(dist, dline));
  ASSERT_TRUE(std::getline(resp, rline));
  const auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
    return out;
  };
  const auto d = fields(dline), r = fields(rline);
  ASSERT_EQ(d.size(), 7u);
  ASSERT_EQ(r.size(), 5u);
  // response.csv writes 10 significant digits, disturbance.csv the shortest exact form.
  EXPECT_EQ(std::stod(r[0]), std::stod(d[0]));                                      // t = 0
  EXPECT_NEAR(std::stod(r[1]), std::stod(d[1]), 1e-9 * std::abs(std::stod(d[1])));  // force x
  EXPECT_NEAR(std::stod(r[2]), std::stod(d[4]), 1e-9 * std::abs(std::stod(d[4])));  // roll
  EXPECT_NE(std::stod(r[2]), 0.0);  // the searched torque is there, not only force x
  // The error system's one signal is named with its unit too.
  ASSERT_EQ(run(kSmall), 0) << read("stderr.txt");
  EXPECT_EQ(read("out/disturbance.csv").substr(0, 11), "t_s,d_m_s2\n");
  EXPECT_EQ(read("out/response.csv").substr(0, read("out/response.csv").find('\n')),
            "t_s,d_m_s2,e1_m,e2_m_s");
}

TEST_F(FalsifyCliTest, ClosedLoopReplayCommandReproducesTheSpecMetricBitForBit) {
  // paper-sim starts 5 m from the circle: the tilt exceeds 1 deg, so the spec is violated.
  ASSERT_EQ(run(kClosed), 1) << read("stderr.txt");
  const auto j = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_EQ(j["verdict"]["word"], "counterexample");
  const auto& spec = j["closed_loop"]["spec"];
  EXPECT_EQ(spec["metric"], "max_tilt_deg");
  const double metric = spec["metric_value"].get<double>();
  EXPECT_EQ(spec["robustness"].get<double>(), 1.0 - metric);
  EXPECT_EQ(j["best_value"].get<double>(), metric - 1.0);  // best_value = -robustness
  EXPECT_EQ(j["best_parameters"].size(), 5u);
  EXPECT_FALSE(j.contains("axis"));  // closed-loop has no axis
  const std::string replay = j["replay"];
  ASSERT_EQ(replay.rfind("quadcert simulate ", 0), 0u) << replay;
  ASSERT_NE(replay.find("--disturbance-file out/disturbance.csv"), std::string::npos) << replay;
  ASSERT_EQ(run(replay.substr(std::string("quadcert ").size())), 0) << read("stderr.txt");
  const auto summary = nlohmann::json::parse(read("out/replay/summary.json"));
  EXPECT_EQ(summary["max_tilt_deg"].get<double>(), metric);  // exact, not near
}

TEST_F(FalsifyCliTest, ClosedLoopBadInputExitsTwoAndWritesNothing) {
  const std::string base =
      "falsify --out out --budget 2 --system closed-loop --objective spec --class "
      "piecewise-constant --set horizon_s=1 ";
  for (const std::string& args : {
           base + "--set channels=force.w",                          // unknown channel
           base + "--set 'spec=tilt<=30'",                           // unknown metric
           base + "--set spec=max_tilt_deg",                         // no relation
           base + "--set search.initial.x=0.5,-0.5",                 // inverted
           base + "--set search.initial.x=0.5,0.5",                  // empty
           base + "--set search.mass=0,1",                           // unknown variable
           base + "--set channels=none",                             // nothing to search
           base + "--axis roll",                                     // no axis
           base + "--set bound=-1",                                  // inverted class bound
           base + "--method ipopt",                                  // method does not fit
           base + "--set 'spec=G[0,1 (tilt_deg <= 30)'",             // STL: a missing ']'
           base + "--set 'spec=G[0,5] (tilt_deg <= 30)'",            // STL: horizon beyond 1 s
           base + "--set 'spec=G[0,1] (tilt <= 30)'",                // STL: unknown signal
           base + "--set 'spec=G[0.0001,0.0002] (tilt_deg <= 30)'",  // no sample instant
           base + "--threads x",                                     // not a thread count
           base + "--threads 100000",                                // too many
           std::string("falsify --out out --system closed-loop --objective m1 --class "
                       "sinusoids"),  // objective does not fit
           std::string("falsify --out out --system error-system --objective spec --class "
                       "sinusoids"),  // spec needs closed-loop
           std::string("falsify --out out --system error-system --objective v1dot --class "
                       "sinusoids --set channels=force.x"),  // a closed-loop key elsewhere
       }) {
    EXPECT_EQ(run(args), 2) << args << "\n" << read("stderr.txt");
    EXPECT_FALSE(fs::exists(dir_ / "out")) << args;
  }
}

TEST_F(FalsifyCliTest, SimulateRejectsADisturbanceFileForAnotherSamplePeriod) {
  // paper-experiment runs at T = 2 ms; a file written on the 1 ms grid does not fit it.
  ASSERT_EQ(run(kClosed), 1) << read("stderr.txt");
  EXPECT_EQ(run("simulate --scenario paper-experiment --disturbance-file out/disturbance.csv "
                "--out sim --no-plots"),
            2);
  EXPECT_NE(read("stderr.txt").find("sample period"), std::string::npos) << read("stderr.txt");
  EXPECT_FALSE(fs::exists(dir_ / "sim"));
  EXPECT_EQ(run("simulate --disturbance-file missing.csv --out sim --no-plots"), 2);
  EXPECT_FALSE(fs::exists(dir_ / "sim"));
}

TEST_F(FalsifyCliTest, NoMethodWithAValueExitsThreeAndReportsTheOptimiserStatus) {
  // f0 = 1e308 makes the inner loop overflow (tests/falsify/search_test.cc): Ipopt stops on
  // the invalid numbers and its re-simulation is not finite, so no method has a value.
  const std::string args =
      "falsify --system inner-loop --axis roll --objective m1 --class piecewise-constant "
      "--set bound=300 --set pieces=10 --set horizon_s=2 --set f0=1e308 --method ipopt "
      "--no-plots --out out";
  ASSERT_EQ(run(args), 3) << read("stderr.txt");
  const auto j = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_NE(j["optimizer_status"].get<std::string>().find("Invalid_Number_Detected"),
            std::string::npos);
  EXPECT_TRUE(j["error"].is_string());
  EXPECT_TRUE(j["best_value"].is_null());
  EXPECT_EQ(j["verdict"]["verdict"], "not-judged");
  EXPECT_EQ(read("stdout.txt").find("Verdict:"), std::string::npos) << read("stdout.txt");
  EXPECT_NE(read("stdout.txt").find("No verdict"), std::string::npos) << read("stdout.txt");
}

TEST_F(FalsifyCliTest, MultistartSearchesTheVariablesOfAClosedLoopProblemWithoutChannels) {
  // paper-sim starts 5 m from the circle: the tilt exceeds 1 deg within 1 s.
  ASSERT_EQ(run("falsify --system closed-loop --objective spec --class piecewise-constant --set "
                "channels=none --set search.initial.roll=-0.2,0.2 --set "
                "search.gust.start_s=0.1,0.5 --set 'spec=max_tilt_deg<=1' --set horizon_s=1 "
                "--method multistart --budget 4 --no-plots --out out"),
            1)
      << read("stderr.txt");
  const auto j = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_TRUE(j["error"].is_null()) << j["error"];
  EXPECT_EQ(j["best_parameters"].size(), 2u);
  EXPECT_NE(read("stdout.txt").find("Verdict: counterexample"), std::string::npos);
}

}  // namespace

namespace {

TEST_F(FalsifyCliTest, StlRequirementIsTheObjectiveAndTheJsonStatesFormulaAndRobustness) {
  // A constant force.x of at most 1 N on the paper's loop for 2.01 s; the requirement bounds
  // the disturbance itself: G[0,2] (ext_fx_N <= 0.5) is violated by any piece above 0.5 N, so
  // the best run's robustness is 0.5 - (the largest force the search tried) < 0.
  const std::string args =
      "falsify --out out --budget 6 --system closed-loop --objective spec --class "
      "piecewise-constant --set pieces=1 --set bound=1 --set horizon_s=2.01 --method random "
      "--set 'spec=G[0,2] (ext_fx_N <= 0.5)' --no-plots";
  ASSERT_EQ(run(args + " --threads 1"), 1) << read("stderr.txt");
  const auto j = nlohmann::json::parse(read("out/falsify.json"));
  const auto& sp = j["closed_loop"]["spec"];
  EXPECT_EQ(sp["kind"], "stl");
  EXPECT_EQ(sp["text"], "G[0,2] (ext_fx_N <= 0.5)");
  EXPECT_EQ(sp["formula"], "G[0, 2] (ext_fx_N <= 0.5)");
  EXPECT_EQ(sp["horizon_s"], 2.0);
  const double best = j["best_value"].get<double>();
  EXPECT_EQ(sp["robustness"].get<double>(), -best);
  // The single piece is the force: -ρ = d - 0.5, so d = best + 0.5 is the best parameter.
  ASSERT_EQ(j["best_parameters"].size(), 1u);
  EXPECT_NEAR(j["best_parameters"].begin().value().get<double>(), best + 0.5, 1e-12);
  // The thread count changes nothing.
  ASSERT_EQ(run(args + " --threads 2"), 1) << read("stderr.txt");
  const auto j2 = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_EQ(j2["best_value"], j["best_value"]);
}

}  // namespace

namespace {

TEST_F(FalsifyCliTest, StopAtCounterexampleEndsTheSearchAtTheFirstValueAboveTheThreshold) {
  // kSmall with a threshold far below the reachable peak (0.18 m, the constant d = D): the
  // first samples already exceed 0.001 m, so the search stops long before its 30 evaluations,
  // and the replay command (the falsify command itself off closed-loop) keeps the option (it
  // changes the result).
  ASSERT_EQ(run(kSmall + " --method random --set threshold=0.001 --stop-at-counterexample"), 1)
      << read("stderr.txt");
  const auto j = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_LT(j["evaluations"].get<long>(), 30);
  EXPECT_GT(j["best_value"].get<double>(), 0.001);
  EXPECT_NE(j["replay"].get<std::string>().find("--stop-at-counterexample"), std::string::npos)
      << j["replay"];
}

}  // namespace

namespace {

TEST_F(FalsifyCliTest, ProblemFileRequirementNameAndFormulaReachTheJson) {
  std::ofstream(dir_ / "req.toml")
      << "system = \"closed-loop\"\nobjective = \"spec\"\nclass = \"piecewise-constant\"\n"
         "[requirement]\nname = \"level\"\nformula = \"G[0,0.5] (tilt_deg <= 45)\"\n"
         "[set]\nhorizon_s = 0.51\n";
  // The take-off transient's tilt stays far below 45 deg within 0.5 s (paper-sim's peak is
  // 17 deg): no counterexample, exit 0.
  ASSERT_EQ(run("falsify --problem req.toml --method random --budget 2 --no-plots --out out"), 0)
      << read("stderr.txt");
  const auto j = nlohmann::json::parse(read("out/falsify.json"));
  EXPECT_EQ(j["closed_loop"]["spec"]["name"], "level");
  EXPECT_EQ(j["closed_loop"]["spec"]["formula"], "G[0, 0.5] (tilt_deg <= 45)");
}

}  // namespace
