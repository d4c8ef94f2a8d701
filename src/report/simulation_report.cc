// SPDX-License-Identifier: MIT
#include "report/simulation_report.h"

#include <cstdio>
#include <sstream>

#include "report/atomic_file.h"
#include "report/simulation_figures.h"
#include "report/trajectory_csv.h"

namespace qc {

namespace {

constexpr const char* kTrajectoryFile = "trajectory.csv";
constexpr const char* kSummaryFile = "summary.json";

std::string fmt(double v, const char* unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g %s", v, unit);
  return buf;
}

}  // namespace

RunReport write_run_report(const Scenario& scenario, const SimulationResult& result,
                           const RunReportOptions& options) {
  RunReport report;
  report.out_dir = options.out_dir;
  report.claims = single_run_claims(result);
  write_file_atomic(options.out_dir / kTrajectoryFile, trajectory_csv(result.log));
  if (options.render_plots) {
    FigureOptions fig;
    fig.csv_file = kTrajectoryFile;
    fig.has_eso = scenario.controller == AttitudeControllerKind::kAdrc;
    fig.run_label = options.run_label.empty()
                        ? scenario.name + ", " + to_string(scenario.controller)
                        : options.run_label;
    report.plots = render_simulation_figures(options.out_dir, fig);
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
    << ", T = " << scenario.sample_period_s << " s, simulated " << result.simulated_s << " of "
    << scenario.duration_s << " s in " << fmt(result.wall_time_s, "s") << "\n";
  if (result.diverged) {
    s << "  DIVERGED at t = " << result.diverged_at_s << " s: " << result.diverged_reason << "\n";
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
