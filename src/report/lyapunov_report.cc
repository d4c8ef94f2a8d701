// SPDX-License-Identifier: MIT
#include "quadcert/report/lyapunov_report.h"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "quadcert/core/format.h"
#include "quadcert/report/atomic_file.h"
#include "quadcert/report/gnuplot.h"
#include "quadcert/report/trajectory_csv.h"

namespace qc {

namespace {

namespace fs = std::filesystem;

/// At most this many distinct trajectories are replayed for plots (each plot is one gnuplot
/// run; the defaults need about 20).
constexpr std::size_t kMaxPlots = 40;

Json values_to_json(const nlohmann::json& values) {
  Json out = Json::object();
  for (auto it = values.begin(); it != values.end(); ++it) {
    if (it->is_number_float())
      out[it.key()] = json_number(it->get<double>());
    else
      out[it.key()] = Json::parse(it->dump());
  }
  return out;
}

/// Column numbers (1-based) of V and V' in the replay CSV of a claim's trajectory.
struct PlotColumns {
  int v, vdot, vdot2;
  std::string v_name, vdot_name, vdot2_name;
  int vdot_closed = 0;  ///< the closed-form V1' when it is a separate column (0: none)
};

PlotColumns plot_columns(const TrajectoryRef& ref, const ClaimEntry& c) {
  if (ref.kind == TrajectoryRef::kErrorSystem)
    return {4, 5, 7, "V1", "V1' (along)", "V1' (differenced)", 6};
  if (ref.kind == TrajectoryRef::kInnerLoop || ref.kind == TrajectoryRef::kWorstCase)
    return {11, 12, 13, "V3", "V3' (closed form)", "V3' (differenced)"};
  const char* pos[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (c.axis == pos[a])
      return {4 + 6 * a,           5 + 6 * a, 7 + 6 * a, "V1", "V1' (actual accel)",
              "V1' (differenced)", 6 + 6 * a};
    if (c.axis == axis_name(a))
      return {23 + 6 * a, 24 + 6 * a, 25 + 6 * a, "V3", "V3' (closed form)", "V3' (differenced)"};
  }
  return {4, 5, 7, "V1", "V1' (actual accel)", "V1' (differenced)", 6};
}

/// `s` as a double-quoted gnuplot string (escapes interpreted: a newline becomes \n).
std::string gp_double_quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '\n') {
      out += "\\n";
      continue;
    }
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

/// A number with its unit ("-" and "" print the number alone).
std::string with_unit(double v, const std::string& unit) {
  const std::string n = format_significant(v, 6);
  return unit.empty() || unit == "-" ? n : n + " " + unit;
}

/// ", dimensionless" after the numbers of an entry whose unit is "-".
std::string dimensionless(const std::string& unit) { return unit == "-" ? ", dimensionless" : ""; }

/// Whether the judged value of `c` is the plotted V' (so its threshold is a line on that panel).
bool judges_the_plotted_vdot(const ClaimEntry& c) {
  return (c.id == "thm1.V1dot-negative" && c.unit == "m/s^3") ||
         c.id == "thm2.V3dot-negative-outside-zeta0";
}

}  // namespace

std::string lyapunov_trajectory_script(const ClaimEntry& c, const TrajectoryRef& ref,
                                       const fs::path& csv) {
  const PlotColumns pc = plot_columns(ref, c);
  // The title: the entry, its verdict, value and threshold with their unit and the threshold's
  // name; the counterexample (or worst sample) is a vertical line at its time on both panels.
  std::string title = c.id + " / " + c.system + " / " + c.axis + " (trajectory " +
                      std::to_string(c.plot_trajectory) + ")\n" + to_string(c.verdict);
  if (std::isfinite(c.value)) title += ": value " + with_unit(c.value, c.unit);
  if (std::isfinite(c.threshold)) {
    title += ", threshold " + with_unit(c.threshold, c.unit) + dimensionless(c.unit);
    if (!c.threshold_name.empty()) title += " (" + c.threshold_name + ")";
  }
  const bool at_time = c.counterexample && std::isfinite(c.counterexample->t_s);
  const std::string what = c.verdict == Verdict::kViolated ? "counterexample" : "worst sample";
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1000,720\nset output @OUTPUT@\n"
     << "set datafile separator ','\n"
     << "set multiplot layout 2,1 title " << gp_double_quoted(title) << "\nset grid\n"
     << "set xlabel 't [s]'\n";
  if (at_time) {
    const std::string t = format_significant(c.counterexample->t_s, 6);
    gp << "set arrow 1 from " << t << ", graph 0 to " << t
       << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#c00000' front\n"
       << "set label 1 " << gnuplot_quote(what + " t = " + t + " s") << " at " << t
       << ", graph 0.92 offset 0.5,0 tc rgb '#c00000' front\n";
  }
  // V1 = m Phi(s) + n Phi(w) + k x~2^2 / 2 [m/s^2]; V3 = zeta^2 / 2 [rad^2/s^2].
  const bool v1 = pc.v_name == "V1";
  gp << "set ylabel " << gnuplot_quote(pc.v_name + (v1 ? " [m/s^2]" : " [rad^2/s^2]")) << "\n"
     << "plot " << gnuplot_quote(csv) << " every 5 using 1:" << pc.v << " with lines title "
     << gnuplot_quote(pc.v_name) << "\n"
     << "set ylabel " << gnuplot_quote("d" + pc.v_name + "/dt" + (v1 ? " [m/s^3]" : " [rad^2/s^3]"))
     << "\n"
     << "plot " << gnuplot_quote(csv) << " every 5 using 1:" << pc.vdot << " with lines title "
     << gnuplot_quote(pc.vdot_name) << ", '' every 5 using 1:" << pc.vdot2 << " with lines title "
     << gnuplot_quote(pc.vdot2_name);
  if (pc.vdot_closed > 0 && pc.vdot_closed != pc.vdot) {
    // The closed form of V1' (ideal attitude, Theorem 1's system), beside the realised one.
    gp << ", '' every 5 using 1:" << pc.vdot_closed << " with lines dt 2 title "
       << gnuplot_quote("V1' (closed form)");
  }
  if (judges_the_plotted_vdot(c) && std::isfinite(c.threshold)) {
    gp << ", " << format_significant(c.threshold, 17) << " with lines dt 3 lw 2 lc rgb '#c00000' "
       << "title " << gnuplot_quote("threshold " + with_unit(c.threshold, c.unit));
  } else {
    gp << ", 0 with lines lc 'black' notitle";
  }
  gp << "\nunset multiplot\n";
  return gp.str();
}

namespace {}  // namespace

std::vector<std::string> write_lyapunov_plots(const Scenario& sc, const LyapunovCheckOptions& o,
                                              const LyapunovCheckResult& res, const fs::path& dir) {
  std::vector<std::string> problems;
  std::set<std::pair<long, std::string>> done;
  std::map<long, fs::path> csv_of;
  const std::set<std::string> plotted{"thm1.V1dot-negative",
                                      "thm1.V1dot-closed-form-matches-differenced",
                                      "thm2.V3dot-negative-outside-zeta0", "thm2.condition-23"};
  for (const auto& c : res.claims) {
    if (c.plot_trajectory < 0) continue;
    if (plotted.count(c.id) == 0 && c.verdict != Verdict::kViolated) continue;
    if (done.size() >= kMaxPlots) break;
    if (!done.insert({c.plot_trajectory, c.axis}).second) continue;
    const TrajectoryRef ref = locate_trajectory(o, c.plot_trajectory);
    if (csv_of.count(c.plot_trajectory) == 0) {
      const fs::path p =
          dir / "series" / ("trajectory-" + std::to_string(c.plot_trajectory) + ".csv");
      write_file_atomic(p, replay_trajectory_csv(sc, o, c.plot_trajectory));
      csv_of[c.plot_trajectory] = p;
    }
    const std::string name =
        "trajectory-" + std::to_string(c.plot_trajectory) + "-" + c.axis + ".png";
    const std::string script =
        lyapunov_trajectory_script(c, ref, fs::absolute(csv_of[c.plot_trajectory]));
    const PlotResult pr = render_png(script, dir / name, dir);
    if (!pr.rendered) problems.push_back("plot " + name + " not rendered: " + pr.message);
  }
  if (!res.heat_points.empty()) {
    std::ostringstream data;
    for (const auto& p : res.heat_points) {
      // Colour: sign(V1')·log10(1 + |V1'|) keeps the orders of magnitude visible.
      const double c =
          (p[2] > 0 ? 1.0 : (p[2] < 0 ? -1.0 : 0.0)) * std::log10(1.0 + std::abs(p[2]));
      data << csv_number(p[0]) << ',' << csv_number(p[1]) << ',' << csv_number(p[2]) << ','
           << csv_number(c) << '\n';
    }
    const fs::path dat = dir / "series" / "error-system-x-V1dot-samples.csv";
    write_file_atomic(dat, data.str());
    std::ostringstream gp;
    gp << "set terminal pngcairo size 900,750\nset output @OUTPUT@\nset datafile separator ','\n"
       << "set title \"sampled V1' of the x error system (7)-(9): colour "
          "sign(V1')*log10(1+|V1'|)\"\n"
       << "set xlabel 'x-tilde1 (position error) [m]' noenhanced\nset ylabel 'x-tilde2 (velocity "
          "error) [m/s]' noenhanced\nset palette defined (-3 'blue', 0 'white', 3 'red')\n"
       << "set cbrange [-3:3]\nplot " << gnuplot_quote(fs::absolute(dat))
       << " using 1:2:4 with points pt 7 ps 0.4 palette notitle\n";
    const PlotResult pr = render_png(gp.str(), dir / "error-system-x-V1dot-map.png", dir);
    if (!pr.rendered) problems.push_back("heat map not rendered: " + pr.message);
  }
  return problems;
}

Json claim_entry_to_json(const ClaimEntry& c) {
  Json e;
  e["id"] = c.id;
  e["kind"] = c.kind;
  e["system"] = c.system;
  e["axis"] = c.axis;
  e["statement"] = c.statement;
  if (!c.unit.empty()) e["unit"] = c.unit;
  add_judgement(e, c, c.verdict == Verdict::kViolated ? "counterexample" : "worst");
  e["trajectories_checked"] = c.trajectories;
  e["samples_checked"] = c.samples;
  e["values"] = values_to_json(c.values);
  if (!c.note.empty()) e["note"] = c.note;
  // The counterexample / worst sample last, as before.
  for (const char* key : {"counterexample", "worst"}) {
    if (e.contains(key)) {
      Json x = e[key];
      e.erase(key);
      e[key] = x;
    }
  }
  return e;
}

Json lyapunov_json(const Scenario& scenario, const LyapunovCheckOptions& options,
                   const LyapunovInvocation& invocation, const LyapunovCheckResult& result) {
  Json j;
  j["scenario"] = scenario.name;
  j["controller"] = to_string(scenario.controller);
  Json o;
  o["samples"] = options.samples;
  o["closed_loop_samples"] = options.closed_loop_samples;
  o["seed"] = options.seed;
  o["sampler"] = to_string(options.sampler);
  o["trajectory"] = to_string(options.selection);
  o["error_horizon_s"] = options.error_horizon_s;
  o["inner_horizon_s"] = options.inner_horizon_s;
  o["closed_horizon_s"] = options.closed_horizon_s;
  o["error_step_s"] = options.error_step_s > 0 ? options.error_step_s : scenario.sample_period_s;
  o["origin_radius"] = options.origin_radius;
  o["closed_loop_radius"] = options.closed_loop_radius;
  o["zeta0_rad_s"] = options.zeta0;
  o["accel_perturbation_m_s2"] = options.accel_perturbation;
  o["ideal_attitude_tolerance"] = options.ideal_attitude_tolerance;
  o["inner_settle_s"] = options.inner_settle_s;
  o["closed_settle_s"] = options.closed_settle_s;
  o["sets"] = invocation.sets;
  o["boxes"] = options.boxes.non_default_specs();
  Json wc;
  wc["enabled"] = options.worst_case.enabled;
  if (options.worst_case.enabled) {
    wc["method"] = options.worst_case.method;
    wc["budget_per_search"] = options.worst_case.budget;
    Json runs = Json::array();
    for (std::size_t i = 0; i < options.worst_case_runs.size(); ++i) {
      const WorstCaseOmegaRun& w = options.worst_case_runs[i];
      Json r;
      r["axis"] = axis_name(w.run.axis);
      r["objective"] = w.objective;
      r["trajectory"] = w.run.trajectory;
      r["search_value"] = w.search_value;
      r["optimizer_status"] = w.optimizer_status;
      r["evaluations"] = w.evaluations;
      r["omega_amplitude_rad_s3"] = w.run.disturbance.amplitude;
      r["omega_frequency_hz"] = w.run.disturbance.frequency_hz;
      r["omega_phase_rad"] = w.run.disturbance.phase_rad;
      r["v_amplitude_rad_s"] = w.run.v_amplitude;
      r["v_frequency_hz"] = w.run.v_frequency_hz;
      runs.push_back(r);
    }
    wc["runs"] = runs;
  }
  o["worst_case"] = wc;
  j["options"] = o;
  j["trajectories"] = result.trajectories;
  j["threads"] = result.threads;
  j["wall_time_s"] = result.wall_time_s;
  Json arr = Json::array();
  for (const auto& c : result.claims) arr.push_back(claim_entry_to_json(c));
  j["claims"] = arr;
  Json summary = verdict_counts_to_json(result.counts());
  summary["exit_status_rule"] = kLyapunovExitRule;
  j["summary"] = summary;
  return j;
}

std::string lyapunov_text(const LyapunovCheckResult& result) {
  std::ostringstream os;
  for (const auto& c : result.claims) {
    os << to_string(c.verdict) << "  " << c.id << " [" << c.system << ", " << c.axis << "]";
    if (c.verdict == Verdict::kHoldsApproximately) {
      os << " margin " << with_unit(c.margin, c.unit) << " (value " << with_unit(c.value, c.unit)
         << " <= threshold " << with_unit(c.threshold, c.unit) << dimensionless(c.unit) << ")";
    } else if (c.verdict == Verdict::kViolated && !std::isnan(c.threshold)) {
      os << " (value " << with_unit(c.value, c.unit) << ", threshold "
         << with_unit(c.threshold, c.unit) << dimensionless(c.unit) << ")";
    }
    if (!c.reason.empty()) os << "  (" << c.reason << ")";
    if (!c.note.empty()) os << "  (" << c.note << ")";
    os << "\n";
  }
  const VerdictCounts n = result.counts();
  os << "summary: " << n.text() << " of " << n.total() << " entries";
  if (n.not_shown() > 0) os << "; " << n.not_shown() << " not shown (vacuous or not-judged)";
  os << "\n";
  return os.str();
}

}  // namespace qc
