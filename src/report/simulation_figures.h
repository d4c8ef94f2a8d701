// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The paper's Figures 2-6 for one run, rendered by gnuplot (report/gnuplot.h) from
/// trajectory.csv (report/trajectory_csv.h):
///  - fig2_xy_path.png: the xy path against the reference circle (Figure 2);
///  - fig3_position.png: x against x^d, the x error, y against y^d, the y error, with the
///    ±0.02 m band of the §5.1 claim and a line at 3 s on the error panels (Figure 3);
///  - fig4_roll.png, fig5_pitch.png, fig6_yaw.png: per axis the angle against its target, the
///    rate with the ESO's z1 and the rate reference v of (24), z2 against the true total
///    disturbance f, and the control torque u of (20) (Figures 4-6);
///  - altitude_rotors.png (not a figure of the paper): z against z^d, the altitude error and the
///    four rotor speeds.
/// A figure that cannot be rendered is reported, never fatal.

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace qc {

struct FigureOptions {
  std::string csv_file = "trajectory.csv";  ///< the data, relative to the output folder
  bool has_eso = true;                      ///< false for the PID baseline: no z1, z2 curves
  std::string run_label;                    ///< added to every title, e.g. "paper-sim, adrc"
};

/// The file names of the figures, in order (fig2_xy_path.png ... fig6_yaw.png, then
/// altitude_rotors.png).
const std::vector<std::string>& simulation_figure_names();

/// The gnuplot script of figure `name` (output placeholder @OUTPUT@ as render_png expects).
/// Throws InvalidInput for an unknown name.
std::string simulation_figure_script(const std::string& name, const FigureOptions& options);

/// Renders every figure into `out_dir` (which holds options.csv_file). Returns, per figure
/// name, "rendered" or the reason it was not (gnuplot missing, gnuplot's error output).
/// Calls `progress` with the fraction of figures done. Throws qc::Interrupted after a signal.
std::map<std::string, std::string> render_simulation_figures(
    const std::filesystem::path& out_dir, const FigureOptions& options,
    const std::function<void(double)>& progress = {});

}  // namespace qc
