// SPDX-License-Identifier: MIT
#include "quadcert/report/falsify_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "quadcert/report/atomic_file.h"
#include "quadcert/report/gnuplot.h"
#include "quadcert/report/trajectory_csv.h"
#include "quadcert/scenario/disturbance_csv.h"
#include "quadcert/scenario/scenario_toml.h"

namespace qc {

namespace {

nlohmann::json class_json(const DisturbanceClass& c) {
  nlohmann::json j;
  j["name"] = to_string(c.kind);
  j["horizon_s"] = c.horizon_s;
  switch (c.kind) {
    case DisturbanceClassKind::kPiecewiseConstant:
      j["bound"] = c.bound;
      j["pieces"] = c.pieces;
      break;
    case DisturbanceClassKind::kPiecewiseLinear:
      j["bound"] = c.bound;
      j["rate_bound"] = c.rate_bound;
      j["pieces"] = c.pieces;
      break;
    case DisturbanceClassKind::kSinusoids:
      j["bound"] = c.bound;
      j["sinusoids"] = c.sinusoids;
      j["frequency_lo_hz"] = c.frequency_lo_hz;
      j["frequency_hi_hz"] = c.frequency_hi_hz;
      break;
  }
  return j;
}

/// The closed-loop part of falsify.json: scenario, channels, search variables and the spec
/// with the best run's metric and robustness.
nlohmann::json closed_loop_json(const FalsifyProblem& p, const MethodResult* best) {
  nlohmann::json j;
  j["scenario"] = p.closed.scenario_name;
  nlohmann::json ch = nlohmann::json::array();
  for (int c : p.closed.channels) ch.push_back(closed_loop_channel_name(c));
  j["channels"] = ch;
  nlohmann::json vars = nlohmann::json::object();
  for (const auto& v : p.closed.variables) vars[v.name] = {v.lo, v.hi};
  j["search_variables"] = vars;
  nlohmann::json sp;
  sp["text"] = p.closed.spec.text();
  sp["metric"] = p.closed.spec.metric;
  sp["relation"] = p.closed.spec.at_most ? "<=" : ">=";
  sp["bound"] = p.closed.spec.bound;
  sp["sign"] = std::string("robustness = ") +
               (p.closed.spec.at_most ? "bound - metric" : "metric - bound") +
               "; negative: the run violates the spec. The search maximises -robustness, so "
               "best_value = -robustness (> 0: counterexample). A diverged run violates every "
               "spec (robustness null, diverged true).";
  if (best != nullptr && best->produced_value) {
    double metric = std::numeric_limits<double>::quiet_NaN(), diverged = 0.0;
    for (const auto& [k, v] : best->best.extras) {
      if (k == "metric_value") metric = v;
      if (k == "diverged") diverged = v;
    }
    sp["metric_value"] = std::isfinite(metric) ? nlohmann::json(metric) : nlohmann::json(nullptr);
    sp["diverged"] = diverged != 0.0;
    sp["robustness"] =
        diverged != 0.0 ? nlohmann::json(nullptr) : nlohmann::json(-best->best_value);
  }
  j["spec"] = sp;
  return j;
}

/// JSON has no infinity: an absent threshold is null.
nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string history_csv(const FalsifyResult& r) {
  std::ostringstream s;
  s << "method,evaluations,best_value\n";
  for (const auto& m : r.methods) {
    for (const auto& h : m.history)
      s << to_string(m.method) << "," << h.evaluations << "," << csv_number(h.best_value) << "\n";
  }
  return s.str();
}

/// A time-series plot (every text in it is single-quoted: no apostrophe in titles or labels).
/// The terminal is noenhanced (as every quadcert plot): names such as
/// position_error_m keep their underscores instead of becoming subscripts.
std::string series_script(const std::string& title, const std::string& ylabel,
                          const std::string& yrange, const std::string& columns) {
  std::ostringstream s;
  s << "set terminal pngcairo size 1000,500 noenhanced\nset output @OUTPUT@\n"
    << "set datafile separator ','\nset grid\nset key outside right\nset xlabel 't [s]'\n"
    << "set ylabel '" << ylabel << "'\nset format y '%.4g'\n"
    << yrange << "set title '" << title << "'\nplot " << columns << "\n";
  return s.str();
}

/// Share of the data's span (or of its magnitude, for a constant series) added above and below
/// it: gnuplot's own range for a constant series is so narrow that every tick reads the same.
constexpr double kPlotPadShare = 0.1;

/// "set yrange [lo:hi]" around the values with kPlotPadShare of margin, never empty.
std::string padded_yrange(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) return "";  // no finite value: gnuplot's autoscale
  double pad = kPlotPadShare * (hi - lo);
  if (!(pad > 0.0)) pad = kPlotPadShare * std::max(std::abs(lo), std::abs(hi));
  if (!(pad > 0.0)) pad = 1.0;  // a series of zeros: [-1, 1]
  std::ostringstream s;
  s.precision(17);
  s << "set yrange [" << lo - pad << ":" << hi + pad << "]\n";
  return s.str();
}

/// The unit of a channel of the closed loop ("N" for the forces, "N m" for the torques).
const char* channel_unit(int channel) { return channel < 3 ? "N" : "N m"; }

/// The disturbance columns of disturbance.csv and response.csv after t_s: `d_m_s2` (error
/// system), `omega_rad_s3` (inner loop), or per searched closed-loop channel its column of
/// kDisturbanceCsvHeader (force_x_N, ..., torque_yaw_Nm).
std::vector<std::string> disturbance_column_names(const FalsifyProblem& p) {
  if (p.system == FalsifySystem::kErrorSystem) return {"d_m_s2"};
  if (p.system == FalsifySystem::kInnerLoop) return {"omega_rad_s3"};
  std::vector<std::string> header;
  std::stringstream ss(kDisturbanceCsvHeader);
  for (std::string col; std::getline(ss, col, ',');) header.push_back(col);
  std::vector<std::string> out;
  for (int ch : p.closed.channels) out.push_back(header.at(std::size_t(1 + ch)));
  return out;
}

}  // namespace

nlohmann::json method_json(const FalsifyProblem& problem, const MethodResult& r, long budget,
                           double threshold) {
  nlohmann::json j;
  j["method"] = to_string(r.method);
  j["budget"] = budget;
  j["evaluations"] = r.evaluations;
  j["nonfinite_evaluations"] = r.nonfinite_evaluations;
  j["produced_value"] = r.produced_value;
  // No value, or no sample in the claim's domain (the lowest double is not a value): null.
  j["best_value"] =
      r.produced_value && r.best.in_domain ? nlohmann::json(r.best_value) : nlohmann::json(nullptr);
  nlohmann::json params = nlohmann::json::object();
  const auto names = problem.parameter_names();
  for (std::size_t i = 0; i < r.best_parameters.size() && i < names.size(); ++i)
    params[names[i]] = r.best_parameters[i];
  j["best_parameters"] = params;
  j["peak_time_s"] = r.best.peak_time_s;
  nlohmann::json extras = nlohmann::json::object();
  for (const auto& [k, v] : r.best.extras) extras[k] = v;
  j["details"] = extras;
  j["wall_time_s"] = r.wall_time_s;
  j["evaluations_per_s"] = r.wall_time_s > 0.0 ? double(r.evaluations) / r.wall_time_s : 0.0;
  j["optimizer_status"] = r.optimizer_status;
  j["error"] = r.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.error);
  if (r.method == FalsifyMethod::kIpopt) j["iterations"] = r.iterations;
  j["evaluations_to_99_percent_of_best"] =
      r.evaluations_to_99 >= 0 ? nlohmann::json(r.evaluations_to_99) : nlohmann::json(nullptr);
  j["verdict"] = search_verdict_word(method_verdict(r, threshold));
  nlohmann::json hist = nlohmann::json::array();
  for (const auto& h : r.history) hist.push_back({h.evaluations, h.best_value});
  j["history"] = hist;
  return j;
}

nlohmann::json falsify_json(const FalsifyReportInput& in, const FalsifyResult& result) {
  const FalsifyProblem& p = *in.problem;
  nlohmann::json j;
  j["system"] = to_string(p.system);
  // closed-loop has no axis (its channels are in closed_loop.channels): no key.
  if (p.system != FalsifySystem::kClosedLoop) j["axis"] = falsify_axis_name(p.system, p.axis);
  j["objective"] = to_string(p.objective);
  j["class"] = class_json(p.disturbance);
  j["method"] = in.method_word;
  j["budget"] = in.options->budget;
  j["seed"] = in.options->seed;
  long evaluations = 0;
  for (const auto& m : result.methods) evaluations += m.evaluations;
  j["evaluations"] = evaluations;
  const MethodResult* best =
      result.best_method >= 0 ? &result.methods[std::size_t(result.best_method)] : nullptr;
  if (best != nullptr) {
    const nlohmann::json b = method_json(p, *best, in.options->budget, result.threshold);
    j["best_method"] = to_string(best->method);
    j["best_value"] = b["best_value"];
    j["best_parameters"] = b["best_parameters"];
    j["peak_time_s"] = b["peak_time_s"];
    j["details"] = b["details"];
  } else {
    j["best_method"] = nullptr;
    j["best_value"] = nullptr;
    j["best_parameters"] = nlohmann::json::object();
  }
  j["wall_time_s"] = result.wall_time_s;
  if (result.methods.size() == 1) {
    j["optimizer_status"] = result.methods[0].optimizer_status;
    j["error"] = result.methods[0].error.empty() ? nlohmann::json(nullptr)
                                                 : nlohmann::json(result.methods[0].error);
    j["history"] =
        method_json(p, result.methods[0], in.options->budget, result.threshold)["history"];
  } else {
    nlohmann::json st = nlohmann::json::object();
    for (const auto& m : result.methods) st[to_string(m.method)] = m.optimizer_status;
    j["optimizer_status"] = st;
    j["history"] = best != nullptr
                       ? method_json(p, *best, in.options->budget, result.threshold)["history"]
                       : nlohmann::json::array();
    nlohmann::json methods = nlohmann::json::array(), cmp = nlohmann::json::array();
    for (const auto& m : result.methods) {
      const nlohmann::json e = method_json(p, m, in.options->budget, result.threshold);
      methods.push_back(e);
      cmp.push_back({{"method", e["method"]},
                     {"best_value", e["best_value"]},
                     {"evaluations", e["evaluations"]},
                     {"evaluations_to_99_percent_of_best", e["evaluations_to_99_percent_of_best"]},
                     {"wall_time_s", e["wall_time_s"]},
                     {"evaluations_per_s", e["evaluations_per_s"]},
                     {"optimizer_status", e["optimizer_status"]}});
    }
    j["methods"] = methods;
    j["comparison"] = cmp;
  }
  nlohmann::json v;
  v["word"] = search_verdict_word(result.verdict);
  v["verdict"] = to_string(result.verdict);
  v["claim"] = result.claim;
  v["threshold"] = number_or_null(result.threshold);
  v["reason"] = result.reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(result.reason);
  switch (result.verdict) {
    case Verdict::kFalsified:
      v["note"] =
          "the best disturbance found defeats the claim (re-simulated value above the threshold)";
      break;
    case Verdict::kUndecided:
      v["note"] =
          "no member of the class found within the budget defeats the claim; a search proves "
          "nothing";
      break;
    default:
      v["note"] = "nothing was shown: " + result.reason;
      break;
  }
  j["verdict"] = v;
  if (p.system == FalsifySystem::kClosedLoop) {
    j["closed_loop"] = closed_loop_json(p, best);
    j["rerun"] = in.rerun;
  }
  j["replay"] = in.replay;
  return j;
}

std::map<std::string, std::string> write_falsify_outputs(const FalsifyReportInput& in,
                                                         const FalsifyResult& result,
                                                         const std::filesystem::path& dir,
                                                         bool plots) {
  std::filesystem::create_directories(dir);
  const FalsifyProblem& p = *in.problem;
  write_file_atomic(dir / "falsify.json", falsify_json(in, result).dump(2) + "\n");
  write_file_atomic(dir / "history.csv", history_csv(result));
  std::map<std::string, std::string> status;
  if (result.best_method < 0) return status;
  const MethodResult& best = result.methods[std::size_t(result.best_method)];
  const auto rows = response(p, best.best_parameters);
  const auto cols = response_columns(p);
  std::optional<ClosedLoopFalsifyRun> run;
  if (p.system == FalsifySystem::kClosedLoop) {
    // The exact added series and the effective scenario of the best run: the replay inputs.
    run = run_closed_loop(p.closed, p.disturbance, best.best_parameters, false);
    Scenario sc;
    static_cast<ClosedLoopSetup&>(sc) = run->scenario;
    sc.name = p.closed.scenario_name;
    sc.description = "quadcert falsify best run on " + p.closed.scenario_name + " (" +
                     p.closed.spec.text() + "); replay with " + in.replay;
    write_file_atomic(dir / "disturbance.csv", disturbance_series_csv(run->series));
    write_file_atomic(dir / "scenario.toml", scenario_to_toml(sc));
  }
  // The disturbance columns of response.csv: the one signal of the error system or the inner
  // loop, or every searched channel of the closed loop, each named with its unit as in
  // disturbance.csv (force_y_N, torque_roll_Nm, ...).
  const std::vector<std::string> channels = disturbance_column_names(p);
  const auto channel_value = [&](const ResponseRow& row, std::size_t c) {
    if (p.system != FalsifySystem::kClosedLoop) return row.d;
    const int ch = p.closed.channels[c];
    const auto k = std::size_t(std::lround(row.t_s / run->scenario.sample_period_s));
    if (k >= run->series.force_N.size()) return 0.0;  // zero after the last row, as replayed
    return ch < 3 ? run->series.force_N[k][std::size_t(ch)]
                  : run->series.torque_Nm[k][std::size_t(ch - 3)];
  };
  std::ostringstream d, r;
  d << "t_s";
  r << "t_s";
  for (const auto& name : channels) {
    d << "," << name;
    r << "," << name;
  }
  d << "\n";
  r << "," << cols[0] << "," << cols[1] << "\n";
  for (const auto& row : rows) {
    d << csv_number(row.t_s);
    r << csv_number(row.t_s);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      d << "," << csv_number(channel_value(row, c));
      r << "," << csv_number(channel_value(row, c));
    }
    d << "\n";
    r << "," << csv_number(row.y1) << "," << csv_number(row.y2) << "\n";
  }
  if (p.system != FalsifySystem::kClosedLoop) write_file_atomic(dir / "disturbance.csv", d.str());
  write_file_atomic(dir / "response.csv", r.str());
  if (!plots) return status;
  const std::string title = std::string(to_string(p.system)) + " / " + to_string(p.objective) +
                            ": best disturbance (" + to_string(best.method) + ")";
  std::ostringstream hist;
  hist << "set terminal pngcairo size 900,550 noenhanced\nset output @OUTPUT@\nset datafile "
          "separator ','\n"
       << "set grid\nset logscale x\nset key bottom right\nset xlabel 'evaluations'\n"
       << "set ylabel 'best value'\nset title 'best value against evaluations' noenhanced\nplot ";
  bool first = true;
  for (const auto& m : result.methods) {
    if (m.history.empty()) continue;
    hist << (first ? "" : ", ") << "'history.csv' skip 1 using 2:(strcol(1) eq '"
         << to_string(m.method) << "' ? $3 : NaN) with steps title '" << to_string(m.method) << "'";
    first = false;
  }
  hist << "\n";
  std::map<std::string, std::string> scripts;
  if (p.system == FalsifySystem::kClosedLoop) {
    // Every searched channel of the added series (disturbance.csv: t_s then force x y z and
    // torque roll pitch yaw), with its name and unit; none searched: no plot.
    if (!p.closed.channels.empty()) {
      const DisturbanceSeries& series = run->series;
      std::vector<double> values;
      std::string columns;
      for (int ch : p.closed.channels) {
        for (std::size_t k = 0; k < series.force_N.size(); ++k)
          values.push_back(ch < 3 ? series.force_N[k][std::size_t(ch)]
                                  : series.torque_Nm[k][std::size_t(ch - 3)]);
        columns += std::string(columns.empty() ? "" : ", ") +
                   "'disturbance.csv' skip 1 using 1:" + std::to_string(2 + ch) +
                   " with steps title '" + closed_loop_channel_name(ch) + " [" + channel_unit(ch) +
                   "]'";
      }
      scripts["disturbance.png"] =
          series_script(title, "added disturbance [N, N m]", padded_yrange(values), columns);
    }
  } else {
    std::vector<double> values;
    for (const auto& row : rows) values.push_back(row.d);
    const std::string label = p.system == FalsifySystem::kErrorSystem
                                  ? "d: acceleration disturbance [m/s^2]"
                                  : "omega = df/dt: rate of the total disturbance [rad/s^3]";
    scripts["disturbance.png"] =
        series_script(title, label, padded_yrange(values),
                      "'disturbance.csv' skip 1 using 1:2 with lines title '" + label + "'");
  }
  // The two responses on their own axes (left and right): their units differ (m and deg,
  // m and m/s, rad/s and rad/s^2).
  const std::string y1 = std::to_string(2 + channels.size()),
                    y2 = std::to_string(3 + channels.size());
  scripts["response.png"] =
      series_script("response to the best disturbance: " + std::string(cols[0]) + " (left), " +
                        cols[1] + " (right)",
                    cols[0], "set y2label '" + std::string(cols[1]) + "'\nset y2tics\n",
                    "'response.csv' skip 1 using 1:" + y1 + " with lines axes x1y1 title '" +
                        std::string(cols[0]) + "', 'response.csv' skip 1 using 1:" + y2 +
                        " with lines axes x1y2 title '" + cols[1] + "'");
  scripts["history.png"] = hist.str();
  const bool available = gnuplot_available();
  for (const auto& [name, script] : scripts) {
    if (!available) {
      status[name] = "not rendered: gnuplot cannot be run";
      continue;
    }
    try {
      const PlotResult pr = render_png(script, dir / name, dir);
      status[name] = pr.rendered ? std::string("rendered") : "not rendered: " + pr.message;
    } catch (const std::exception& e) {
      status[name] = std::string("not rendered: ") + e.what();
    }
  }
  return status;
}

}  // namespace qc
