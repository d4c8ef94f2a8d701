// SPDX-License-Identifier: MIT
#include "quadcert/report/simulation_figures.h"

#include <exception>
#include <sstream>

#include "quadcert/control/attitude.h"
#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/report/gnuplot.h"
#include "quadcert/report/trajectory_csv.h"
#include "quadcert/sim/claims.h"

namespace qc {

namespace {

/// Canvas size [px] and font: four panels stay readable at 1200x800 with an 11 pt font.
constexpr int kWidthPx = 1200;
constexpr int kHeightPx = 800;
constexpr int kFontPt = 11;
/// The error panels show at least this multiple of the ±0.02 m band (its lines stay inside).
constexpr double kBandMarginFactor = 1.5;

/// "using" clause of columns by name (1-based indices of trajectory.csv).
std::string cols(const std::string& x, const std::string& y) {
  return std::to_string(trajectory_csv_column(x)) + ":" + std::to_string(trajectory_csv_column(y));
}

std::string title_suffix(const FigureOptions& o) {
  return o.run_label.empty() ? std::string() : " (" + o.run_label + ")";
}

std::string preamble(const FigureOptions& o) {
  std::ostringstream s;
  s << "set terminal pngcairo size " << kWidthPx << "," << kHeightPx << " enhanced font 'Sans,"
    << kFontPt << "' linewidth 1.5\n"
    << "set output @OUTPUT@\n"
    << "set datafile separator ','\n"
    << "set grid\n"
    << "set key top right box opaque\n"
    << "data = " << gnuplot_quote(o.csv_file) << "\n";
  return s.str();
}

std::string xy_path(const FigureOptions& o) {
  std::ostringstream s;
  s << preamble(o) << "set title 'Figure 2: two-dimensional position, xy path against the reference"
    << title_suffix(o) << "' noenhanced\n"
    << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\n"
    << "plot data skip 1 using " << cols("x_ref_m", "y_ref_m")
    << " with lines lw 3 lc rgb '#999999' title 'reference (x^d, y^d)', \\\n"
    << "     data skip 1 using " << cols("x_m", "y_m")
    << " with lines lc rgb '#0060c0' title 'quadrotor (x, y)', \\\n"
    << "     data skip 1 every ::0::0 using " << cols("x_m", "y_m")
    << " with points pt 7 ps 1.5 lc rgb '#c00000' title 'start'\n";
  return s.str();
}

/// An error panel with the ±0.02 m band and the 3 s line of the §5.1 claim.
std::string error_panel(const std::string& title, const std::string& column,
                        const std::string& ylabel) {
  std::ostringstream s;
  s << "set title '" << title << "'\n"
    << "set ylabel '" << ylabel << "'\n"
    << "set key bottom right\n"
    // At least 1.5x the band on each side, so that the ±0.02 m lines never lie on the frame.
    << "set yrange [*<" << -kBandMarginFactor * kPaperPositionErrorBoundM << ":"
    << kBandMarginFactor * kPaperPositionErrorBoundM << "<*]\n"
    << "set object 1 rect from graph 0, first " << -kPaperPositionErrorBoundM
    << " to graph 1, first " << kPaperPositionErrorBoundM
    << " fc rgb '#c8f0c8' fs solid 0.6 noborder behind\n"
    << "set arrow 1 from " << kPaperPositionClaimStartS << ", graph 0 to "
    << kPaperPositionClaimStartS << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#c00000'\n"
    << "plot data skip 1 using " << cols("t_s", column)
    << " with lines lc rgb '#0060c0' title 'error', \\\n"
    << "     " << kPaperPositionErrorBoundM << " with lines dt 2 lc rgb '#008000' title '±"
    << kPaperPositionErrorBoundM << " m (paper 5.1, after 3 s)', \\\n"
    << "     " << -kPaperPositionErrorBoundM << " with lines dt 2 lc rgb '#008000' notitle\n"
    << "unset object 1\nunset arrow 1\nset key top right\nset autoscale y\n";
  return s.str();
}

std::string position(const FigureOptions& o) {
  std::ostringstream s;
  s << preamble(o) << "set multiplot layout 2,2 title 'Figure 3: position tracking"
    << title_suffix(o) << "' noenhanced\n"
    << "set xlabel 't [s]'\n"
    << "set title '(a) x position'\nset ylabel 'x [m]'\n"
    << "plot data skip 1 using " << cols("t_s", "x_ref_m")
    << " with lines lw 3 lc rgb '#999999' title 'x^d', \\\n"
    << "     data skip 1 using " << cols("t_s", "x_m") << " with lines lc rgb '#0060c0' title 'x'\n"
    << error_panel("(b) x position error", "x_err_m", "x - x^d [m]")
    << "set title '(c) y position'\nset ylabel 'y [m]'\n"
    << "plot data skip 1 using " << cols("t_s", "y_ref_m")
    << " with lines lw 3 lc rgb '#999999' title 'y^d', \\\n"
    << "     data skip 1 using " << cols("t_s", "y_m") << " with lines lc rgb '#0060c0' title 'y'\n"
    << error_panel("(d) y position error", "y_err_m", "y - y^d [m]") << "unset multiplot\n";
  return s.str();
}

std::string attitude(int axis, int figure_number, const FigureOptions& o) {
  const std::string a = axis_name(axis);
  const char* sym[3] = {"{/Symbol f}", "{/Symbol q}", "{/Symbol y}"};
  const std::string g = sym[axis];
  std::ostringstream s;
  s << preamble(o) << "set multiplot layout 2,2 title 'Figure " << figure_number << ": " << a
    << " attitude control" << title_suffix(o) << "' noenhanced\n"
    << "set xlabel 't [s]'\n"
    << "set title '(a) " << a << " angle against its target'\nset ylabel '" << g << " [rad]'\n"
    << "plot data skip 1 using " << cols("t_s", a + "_target_rad")
    << " with lines lw 3 lc rgb '#999999' title '" << g << "^d (target)', \\\n"
    << "     data skip 1 using " << cols("t_s", a + "_rad")
    << " with lines lc rgb '#0060c0' title '" << g << "'\n";
  s << "set title '(b) " << a << " rate"
    << (o.has_eso ? ", ESO z_1 and rate reference v of (24)'\n" : " and rate reference v'\n")
    << "set ylabel 'rate [rad/s]'\n"
    << "plot data skip 1 using " << cols("t_s", a + "_rate_ref_rad_s")
    << " with lines lw 3 lc rgb '#999999' title 'v (rate reference)', \\\n"
    << "     data skip 1 using " << cols("t_s", a + "_rate_rad_s")
    << " with lines lc rgb '#0060c0' title 'x_1 = d" << g << "/dt'";
  if (o.has_eso) {
    s << ", \\\n     data skip 1 using " << cols("t_s", a + "_z1")
      << " with lines dt 2 lc rgb '#e07000' title 'z_1 (ESO)'";
  }
  s << "\n";
  s << "set title '(c) "
    << (o.has_eso ? "ESO z_2 against the true total disturbance f'\n"
                  : "true total disturbance f (PID: no ESO)'\n")
    << "set ylabel 'f [rad/s^2]'\n"
    << "plot data skip 1 using " << cols("t_s", a + "_f_true")
    << " with lines lw 3 lc rgb '#999999' title 'f (true)'";
  if (o.has_eso) {
    s << ", \\\n     data skip 1 using " << cols("t_s", a + "_z2")
      << " with lines lc rgb '#e07000' title 'z_2 (ESO)'";
  }
  s << "\n";
  s << "set title '(d) control torque u'\nset ylabel 'torque [N m]'\n"
    << "plot data skip 1 using " << cols("t_s", a + "_torque_cmd_Nm")
    << " with lines lc rgb '#0060c0' title 'commanded', \\\n"
    << "     data skip 1 using " << cols("t_s", a + "_torque_applied_Nm")
    << " with lines dt 2 lc rgb '#c00000' title 'applied (after rotor clamping)'\n"
    << "unset multiplot\n";
  return s.str();
}

/// Not a figure of the paper: the altitude against its reference with its error (errata F7's
/// steady offset under a mass error shows here), and the four rotor speeds that realise it.
std::string altitude_rotors(const FigureOptions& o) {
  std::ostringstream s;
  s << preamble(o) << "set multiplot layout 3,1 title 'Altitude and rotor speeds" << title_suffix(o)
    << "' noenhanced\n"
    << "set xlabel 't [s]'\n"
    << "set title '(a) altitude z against its reference'\nset ylabel 'z [m]'\n"
    << "plot data skip 1 using " << cols("t_s", "z_ref_m")
    << " with lines lw 3 lc rgb '#999999' title 'z^d', \\\n"
    << "     data skip 1 using " << cols("t_s", "z_m") << " with lines lc rgb '#0060c0' title 'z'\n"
    << "set title '(b) altitude error'\nset ylabel 'z - z^d [m]'\n"
    << "plot data skip 1 using " << cols("t_s", "z_err_m")
    << " with lines lc rgb '#0060c0' title 'z - z^d', 0 with lines dt 2 lc rgb '#999999' notitle\n"
    << "set title '(c) rotor speeds'\nset ylabel '{/Symbol w} [rad/s]'\n"
    << "plot";
  const char* colours[4] = {"#0060c0", "#c00000", "#008000", "#e07000"};
  for (int i = 0; i < 4; ++i) {
    const std::string c = "rotor" + std::to_string(i + 1) + "_rad_s";
    s << (i == 0 ? " " : ", \\\n     ") << "data skip 1 using " << cols("t_s", c)
      << " with lines lc rgb '" << colours[i] << "' title 'rotor " << i + 1 << "'";
  }
  s << "\nunset multiplot\n";
  return s.str();
}

}  // namespace

const std::vector<std::string>& simulation_figure_names() {
  static const std::vector<std::string> kNames = {"fig2_xy_path.png", "fig3_position.png",
                                                  "fig4_roll.png",    "fig5_pitch.png",
                                                  "fig6_yaw.png",     "altitude_rotors.png"};
  return kNames;
}

std::string simulation_figure_script(const std::string& name, const FigureOptions& options) {
  if (name == "fig2_xy_path.png") return xy_path(options);
  if (name == "fig3_position.png") return position(options);
  if (name == "fig4_roll.png") return attitude(kRoll, 4, options);
  if (name == "fig5_pitch.png") return attitude(kPitch, 5, options);
  if (name == "fig6_yaw.png") return attitude(kYaw, 6, options);
  if (name == "altitude_rotors.png") return altitude_rotors(options);
  throw InvalidInput("unknown figure " + name);
}

std::map<std::string, std::string> render_simulation_figures(
    const std::filesystem::path& out_dir, const FigureOptions& options,
    const std::function<void(double)>& progress) {
  std::map<std::string, std::string> status;
  const bool available = gnuplot_available();
  const auto& names = simulation_figure_names();
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string& name = names[k];
    if (progress) progress(double(k) / double(names.size()));
    if (!available) {
      status[name] = std::string("not rendered: gnuplot (") + QUADCERT_GNUPLOT +
                     ") cannot be run; install the Debian package gnuplot-nox";
      continue;
    }
    try {
      const PlotResult r =
          render_png(simulation_figure_script(name, options), out_dir / name, out_dir);
      status[name] = r.rendered ? std::string("rendered") : "not rendered: " + r.message;
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      status[name] = std::string("not rendered: ") + e.what();
    }
  }
  if (progress) progress(1.0);
  return status;
}

}  // namespace qc
