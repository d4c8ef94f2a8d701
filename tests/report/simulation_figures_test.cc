// SPDX-License-Identifier: MIT
#include "quadcert/report/simulation_figures.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "quadcert/core/error.h"
#include "quadcert/model/plant.h"
#include "quadcert/report/atomic_file.h"
#include "quadcert/report/gnuplot.h"
#include "quadcert/report/trajectory_csv.h"

namespace qc {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SimulationFiguresTest, FiveFiguresNamedAfterThePaperThenAltitudeAndRotors) {
  const auto& names = simulation_figure_names();
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(names[0], "fig2_xy_path.png");
  EXPECT_EQ(names[4], "fig6_yaw.png");
  EXPECT_EQ(names[5], "altitude_rotors.png");
  for (const auto& n : names) {
    const std::string script = simulation_figure_script(n, {});
    EXPECT_TRUE(contains(script, "@OUTPUT@")) << n;
    EXPECT_TRUE(contains(script, "pngcairo size 1200,800")) << n;
    if (n.rfind("fig", 0) == 0) {
      EXPECT_TRUE(contains(script, "Figure " + std::string(1, n[3]))) << n;  // fig<N>_ -> N
    }
  }
  EXPECT_THROW(simulation_figure_script("fig7.png", {}), InvalidInput);
}

TEST(SimulationFiguresTest, PositionFigureDrawsTheClaimBandAndTheThreeSecondLine) {
  const std::string s = simulation_figure_script("fig3_position.png", {});
  EXPECT_TRUE(contains(s, "first -0.02 to graph 1, first 0.02"));
  EXPECT_TRUE(contains(s, "set arrow 1 from 3, graph 0 to 3, graph 1"));
  // x error is column x_err_m of trajectory.csv.
  EXPECT_TRUE(contains(s, std::to_string(trajectory_csv_column("t_s")) + ":" +
                              std::to_string(trajectory_csv_column("x_err_m"))));
}

// The altitude figure plots z and z^d, the z error and the four rotor columns of trajectory.csv.
TEST(SimulationFiguresTest, AltitudeFigurePlotsTheReferenceAndEveryRotor) {
  const std::string s = simulation_figure_script("altitude_rotors.png", {});
  const auto col = [](const char* c) { return std::to_string(trajectory_csv_column(c)); };
  EXPECT_TRUE(contains(s, col("t_s") + ":" + col("z_ref_m")));
  EXPECT_TRUE(contains(s, col("t_s") + ":" + col("z_m")));
  EXPECT_TRUE(contains(s, col("t_s") + ":" + col("z_err_m")));
  for (const char* r : {"rotor1_rad_s", "rotor2_rad_s", "rotor3_rad_s", "rotor4_rad_s"}) {
    EXPECT_TRUE(contains(s, col("t_s") + ":" + col(r))) << r;
  }
}

TEST(SimulationFiguresTest, PidFiguresHaveNoEsoCurves) {
  FigureOptions pid;
  pid.has_eso = false;
  const std::string z1 = ":" + std::to_string(trajectory_csv_column("roll_z1")) + " ";
  EXPECT_TRUE(contains(simulation_figure_script("fig4_roll.png", {}), z1));
  EXPECT_FALSE(contains(simulation_figure_script("fig4_roll.png", pid), z1));
}

TEST(SimulationFiguresTest, RendersEveryFigureFromATrajectory) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = fs::temp_directory_path() / ("qc_figs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::vector<SampleRecord> log;
  for (int k = 0; k < 50; ++k) {
    SampleRecord r;
    r.t_s = 0.1 * k;
    r.state[kX] = std::sin(r.t_s);
    r.state[kY] = -std::cos(r.t_s);
    r.ref_position_m = {std::sin(r.t_s), -std::cos(r.t_s), 5.0};
    r.z1[0] = r.z2[0] = 0.1 * k;
    log.push_back(r);
  }
  write_file_atomic(dir / "trajectory.csv", trajectory_csv(log));
  const auto status = render_simulation_figures(dir, {});
  ASSERT_EQ(status.size(), simulation_figure_names().size());
  for (const auto& [name, st] : status) {
    EXPECT_EQ(st, "rendered") << name;
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  fs::remove_all(dir);
}

TEST(SimulationFiguresTest, MissingDataIsReportedNotThrown) {
  const fs::path dir = fs::temp_directory_path() / ("qc_figs_none_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto status = render_simulation_figures(dir, {});  // no trajectory.csv
  ASSERT_EQ(status.size(), simulation_figure_names().size());
  for (const auto& [name, st] : status) {
    EXPECT_NE(st, "rendered") << name;
    EXPECT_FALSE(fs::exists(dir / name)) << name;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace qc
