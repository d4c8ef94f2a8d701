// SPDX-License-Identifier: MIT
#include "quadcert/report/simulation_report.h"

#include <cmath>
#include <sstream>

#include "quadcert/core/format.h"
#include "quadcert/report/atomic_file.h"
#include "quadcert/report/simulation_figures.h"
#include "quadcert/report/trajectory_csv.h"

namespace qc {

namespace {

constexpr const char* kTrajectoryFile = "trajectory.csv";
constexpr const char* kSummaryFile = "summary.json";

/// Significant digits of the metrics in the text summary.
constexpr int kTextDigits = 6;

/// A duration within this fraction of a sample of a whole number of samples is a multiple of T
/// (40 / 0.001 is 40000 up to rounding of the division, far below 1e-6).
constexpr double kWholeSampleTolerance = 1e-6;

/// "0.118022 m"; an undefined metric (NaN) is "n/a", without a unit.
std::string fmt(double v, const char* unit) {
  if (std::isnan(v)) return "n/a";
  const std::string number = format_significant(v, kTextDigits);
  return *unit == '\0' ? number : number + " " + unit;
}

}  // namespace

RunReport write_run_report(const Scenario& scenario, const SimulationResult& result,
                           const RunReportOptions& options) {
  RunReport report;
  report.out_dir = options.out_dir;
  report.claims = single_run_claims(result);
  std::function<void(double)> csv_progress, plot_progress;
  if (options.progress) {
    csv_progress = [&options](double f) { options.progress("writing trajectory.csv", f); };
    plot_progress = [&options](double f) { options.progress("plotting", f); };
  }
  write_trajectory_csv(options.out_dir / kTrajectoryFile, result.log, csv_progress);
  if (options.render_plots) {
    FigureOptions fig;
    fig.csv_file = kTrajectoryFile;
    fig.has_eso = scenario.controller == AttitudeControllerKind::kAdrc;
    fig.run_label = options.run_label.empty()
                        ? scenario.name + ", " + to_string(scenario.controller)
                        : options.run_label;
    report.plots = render_simulation_figures(options.out_dir, fig, plot_progress);
  } else {
    for (const auto& name : simulation_figure_names()) report.plots[name] = "skipped: --no-plots";
  }
  SummaryContext context;
  context.command_line = options.command_line;
  context.plots = report.plots;
  report.summary = summary_json(scenario, result, report.claims, context);
  write_file_atomic(options.out_dir / kSummaryFile, summary_json_text(report.summary));
  return report;
}

std::string run_report_text(const Scenario& scenario, const SimulationResult& result,
                            const RunReport& report) {
  const SimulationMetrics& m = result.metrics;
  std::ostringstream s;
  s << "scenario " << scenario.name << ", controller " << to_string(scenario.controller)
    << ", T = " << format_number(scenario.sample_period_s) << " s, simulated "
    << format_number(result.simulated_s) << " of " << format_number(result.planned_duration_s)
    << " s in " << fmt(result.wall_time_s, "s") << "\n";
  const double samples_requested = scenario.duration_s / scenario.sample_period_s;
  if (std::abs(samples_requested - double(result.planned_samples)) > kWholeSampleTolerance) {
    s << "  duration " << format_number(scenario.duration_s) << " s rounded to "
      << result.planned_samples << " samples of T (" << format_number(result.planned_duration_s)
      << " s; summary.json duration_s_rounded)\n";
  }
  if (result.diverged) {
    s << "  DIVERGED at t = " << format_number(result.diverged_at_s)
      << " s: " << result.diverged_reason << "\n";
  } else {
    s << "  diverged: no\n";
  }
  s << "  position error at 3 s:           " << fmt(m.position_error_at_3s_m, "m") << "\n"
    << "  max position error after 3 s:    " << fmt(m.max_position_error_after_3s_m, "m") << "\n"
    << "  max |x~|, |y~| after 3 s:        " << fmt(m.max_xy_axis_error_after_3s_m, "m") << "\n"
    << "  rms position error after 10 s:   " << fmt(m.rms_position_error_after_10s_m, "m") << "\n"
    << "  max tilt:                        " << fmt(m.max_tilt_deg, "deg") << "\n"
    << "  rotor saturation fraction:       " << fmt(m.rotor_saturation_fraction, "") << "\n";
  for (const auto& c : report.claims) {
    s << "  claim " << c.id << ": " << to_string(c.verdict) << " (" << c.detail << ")\n";
  }
  int not_rendered = 0;
  for (const auto& [name, status] : report.plots) {
    if (status != "rendered") ++not_rendered;
  }
  s << "  results in " << report.out_dir.string() << "/ (trajectory.csv, summary.json";
  if (not_rendered == 0) {
    s << ", " << report.plots.size() << " figures";
  } else {
    s << ", " << report.plots.size() - static_cast<std::size_t>(not_rendered) << " of "
      << report.plots.size() << " figures; see summary.json \"plots\"";
  }
  s << ")\n";
  return s.str();
}

}  // namespace qc
