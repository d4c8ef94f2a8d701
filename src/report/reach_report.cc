// SPDX-License-Identifier: MIT
#include "quadcert/report/reach_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "quadcert/core/format.h"
#include "quadcert/report/atomic_file.h"
#include "quadcert/report/gnuplot.h"
#include "quadcert/report/html.h"
#include "quadcert/report/verdict_json.h"

namespace qc {

namespace {

namespace fs = std::filesystem;

/// "0.4" for Δ = 0.4: the suffix of the per-Δ files.
std::string delta_tag(double delta) { return format_significant(delta, 6); }

std::string num(double v) { return format_significant(v, 9); }

Json interval_json(const Interval& x) {
  return Json::array({json_number(x.lo()), json_number(x.hi())});
}

/// The states a specification bounds, in index order.
std::vector<std::size_t> bounded_outputs(const ArchQuadReachOptions& o) {
  std::vector<std::size_t> out;
  for (const auto& q : o.requirements) {
    if (std::find(out.begin(), out.end(), q.output) == out.end()) out.push_back(q.output);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// "x3-height": the file-name stem of a state's plot.
std::string output_stem(std::size_t i) {
  return std::string(kArchQuadStateNames[i]) + "-" + kArchQuadStateAliases[i];
}

Json run_json(const ArchQuadRun& run) {
  const ArchQuadReachOptions& o = run.options;
  const ArchQuadReachResult& r = run.result;
  Json j;
  j["delta"] = o.delta;
  j["verdict"] = to_string(r.verdict);
  if (!r.undecided_because.empty()) j["undecided_because"] = r.undecided_because;
  Json reqs = Json::array();
  for (std::size_t k = 0; k < r.requirements.size(); ++k) {
    const auto& q = r.requirements[k];
    Json e;
    e["name"] = q.name;
    e["requirement"] = q.text;
    e["output"] = kArchQuadStateNames[o.requirements[k].output];
    e["verdict"] = to_string(q.verdict);
    e["margin"] = json_number(q.margin);
    e["simulated_margin"] = json_number(q.simulated_margin);
    if (q.verdict == Verdict::kFalsified) {
      Json w;
      w["x0"] = q.witness_x0;
      w["time_s"] = q.witness_time_s;
      w["validated_by_flowpipe"] = q.witness_validated;
      if (q.witness_validated) w["validated_at_s"] = q.witness_validated_time_s;
      e["witness"] = w;
    }
    reqs.push_back(e);
  }
  j["requirements"] = reqs;
  Json pieces = Json::array();
  int deepest = 0;
  for (const auto& p : r.pieces) {
    Json e;
    Json box = Json::array();
    for (const auto& b : p.box) box.push_back(interval_json(b));
    e["x1_x6"] = box;
    e["depth"] = p.depth;
    e["complete"] = p.complete;
    if (!p.stopped_because.empty()) e["stopped_because"] = p.stopped_because;
    Json m = Json::array();
    for (double v : p.margins) m.push_back(json_number(v));
    e["margins"] = m;
    pieces.push_back(e);
    deepest = std::max(deepest, p.depth);
  }
  j["pieces"] = {{"leaves", r.pieces.size()},
                 {"split", r.pieces_split},
                 {"deepest", deepest},
                 {"list", pieces}};
  Json fin = Json::object();
  for (std::size_t i = 0; i < 12; ++i) {
    fin[kArchQuadStateNames[i]] = {{"enclosure", interval_json(r.final_states[i])},
                                   {"simulated", Json::array({json_number(r.sim_final_lo[i]),
                                                              json_number(r.sim_final_hi[i])})}};
  }
  j["final_states"] = fin;
  Json band;
  band["t0_s"] = r.t0_s;
  band["t1_s"] = r.t1_s;
  Json outputs = Json::object();
  for (std::size_t i : bounded_outputs(o)) {
    Json lo = Json::array(), hi = Json::array(), slo = Json::array(), shi = Json::array();
    for (std::size_t k = 0; k < r.t0_s.size(); ++k) {
      lo.push_back(json_number(r.states_over_step[k][i].lo()));
      hi.push_back(json_number(r.states_over_step[k][i].hi()));
      slo.push_back(json_number(r.sim_lo[k][i]));
      shi.push_back(json_number(r.sim_hi[k][i]));
    }
    outputs[kArchQuadStateNames[i]] = {
        {"lo", lo}, {"hi", hi}, {"simulated_lo", slo}, {"simulated_hi", shi}};
  }
  band["outputs"] = outputs;
  j["per_step"] = band;
  j["simulations"] = r.simulations_run;
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

Json settings_json(const ArchQuadReachOptions& o) {
  Json spec = Json::array();
  for (const auto& q : o.requirements) {
    Json e;
    e["name"] = q.name;
    e["requirement"] = q.text();
    spec.push_back(e);
  }
  return {{"method",
           "Taylor method in mean-value (Lohner) form on zonotopes (Kuehn 1998; CAPD's C1 Lohner), "
           "interval arithmetic with outward rounding, a priori enclosures by Picard iteration"},
          {"taylor_order", 4},
          {"step_s", o.flowpipe.step_s},
          {"horizon_s", o.flowpipe.horizon_s},
          {"max_generators", o.flowpipe.max_generators},
          {"max_pieces", o.max_pieces},
          {"max_depth", o.max_depth},
          {"simulation_step_s", o.simulation_step_s},
          {"seed", o.seed},
          {"specification", spec}};
}

std::string band_csv(const ArchQuadReachResult& r) {
  std::ostringstream s;
  s.precision(17);
  s << "t0_s,t1_s";
  for (const char* x : kArchQuadStateNames) {
    s << ',' << x << "_lo," << x << "_hi," << x << "_sim_lo," << x << "_sim_hi";
  }
  s << '\n';
  for (std::size_t k = 0; k < r.t0_s.size(); ++k) {
    s << r.t0_s[k] << ',' << r.t1_s[k];
    for (std::size_t i = 0; i < 12; ++i) {
      s << ',' << r.states_over_step[k][i].lo() << ',' << r.states_over_step[k][i].hi() << ','
        << r.sim_lo[k][i] << ',' << r.sim_hi[k][i];
    }
    s << '\n';
  }
  return s.str();
}

/// The band of state `i` (columns 3 + 4i .. 6 + 4i of the CSV) with the bounds on it.
std::string band_plot(const ArchQuadRun& run, const std::string& csv, std::size_t i) {
  const ArchQuadReachResult& r = run.result;
  const double horizon = run.options.flowpipe.horizon_s;
  const std::size_t c = 3 + 4 * i;
  std::ostringstream s;
  s << "set terminal pngcairo size 1000,600\nset output @OUTPUT@\n"
    << "set datafile separator ','\n"
    << "set title 'ARCH QUAD, Delta = " << delta_tag(run.options.delta) << ": "
    << kArchQuadStateNames[i] << " (" << kArchQuadStateAliases[i] << ") enclosure, "
    << to_string(r.verdict) << ", " << r.pieces.size() << " piece(s)' noenhanced\n"
    << "set xlabel 'time [s]'\nset ylabel '" << kArchQuadStateNames[i] << " ("
    << kArchQuadStateAliases[i] << ")' noenhanced\nset key bottom right\n";
  int object = 1;
  for (const auto& q : run.options.requirements) {
    if (q.output != i) continue;
    for (double bound : {q.above, q.below}) {
      if (!std::isfinite(bound)) continue;
      if (q.at_s) {
        s << "set object " << object++ << " circle at " << num(*q.at_s) << "," << num(bound)
          << " size " << num(horizon / 200.0) << " fc rgb 'red'\n";
      } else {
        s << "set arrow from " << num(q.from_s) << "," << num(bound) << " to "
          << num(std::min(q.to_s, horizon)) << "," << num(bound) << " nohead lc rgb 'red' dt 2\n";
      }
    }
  }
  s << "plot " << gnuplot_quote(csv) << " using 1:" << c << ":" << c + 1
    << " with filledcurves lc rgb '#9ecae1' title 'validated enclosure', " << gnuplot_quote(csv)
    << " using 1:" << c + 2 << " with lines lc rgb 'black' title 'simulations (min)', "
    << gnuplot_quote(csv) << " using 1:" << c + 3
    << " with lines lc rgb 'black' dt 3 title 'simulations (max)'\n";
  return s.str();
}

/// index.html: the verdicts of every Δ with their slacks and witnesses, and the plots (embedded).
std::string index_html(const std::vector<ArchQuadRun>& runs, const std::string& command,
                       const fs::path& dir, bool plots) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       "<title>quadcert reach</title>\n<style>body{font-family:sans-serif;max-width:"
       "1000px;margin:2em auto;padding:0 1em}table{border-collapse:collapse}td,th{border:1px "
       "solid #999;padding:3px 8px;text-align:left}code{background:#f2f2f2}"
       "img{max-width:100%}.certified{color:#1a7f37}.falsified{color:#b42318}"
       ".undecided{color:#9a6700}</style></head><body>\n";
  h << "<h1>quadcert reach: the ARCH-COMP QUAD benchmark</h1>\n<p>Command: <code>"
    << html_escape(command) << "</code></p>\n";
  if (!runs.empty()) {
    const ArchQuadReachOptions& o = runs.front().options;
    h << "<p>Validated flowpipes: a Taylor method of order 4 in mean-value (Lohner) form on "
         "zonotopes, interval arithmetic with outward rounding, step "
      << num(o.flowpipe.step_s) << " s, horizon " << num(o.flowpipe.horizon_s)
      << " s. A requirement is <em>certified</em> when the enclosures prove it (the slack is "
         "their distance to the bound), <em>falsified</em> when a simulation from the box "
         "violates it (validated when the flowpipe of that one trajectory proves the "
         "violation), <em>undecided</em> otherwise.</p>\n";
  }
  for (const auto& run : runs) {
    const ArchQuadReachResult& r = run.result;
    const std::string v = to_string(r.verdict);
    h << "<h2>&Delta; = " << html_escape(delta_tag(run.options.delta)) << ": <span class=\"" << v
      << "\">" << v << "</span></h2>\n<p>" << r.pieces.size() << " piece(s), " << r.simulations_run
      << " simulations, " << format_significant(r.wall_time_s, 3) << " s.";
    if (!r.undecided_because.empty()) h << " Undecided: " << html_escape(r.undecided_because);
    h << "</p>\n<table><tr><th>requirement</th><th>verdict</th><th>enclosure slack</th>"
         "<th>simulated slack</th><th>witness</th></tr>\n";
    for (std::size_t k = 0; k < r.requirements.size(); ++k) {
      const auto& q = r.requirements[k];
      const std::string unit = kArchQuadStateUnits[run.options.requirements[k].output];
      const std::string qv = to_string(q.verdict);
      h << "<tr><td>" << html_escape(q.name) << ": " << html_escape(q.text) << "</td><td class=\""
        << qv << "\">" << qv << "</td><td>"
        << (q.verdict == Verdict::kFalsified
                ? std::string("&ndash;")
                : html_escape(format_significant(q.margin, 4) + " " + unit))
        << "</td><td>" << html_escape(format_significant(q.simulated_margin, 4) + " " + unit)
        << "</td><td>";
      if (q.verdict == Verdict::kFalsified) {
        h << "violated by " << html_escape(format_significant(-q.margin, 4) + " " + unit)
          << " at t = " << html_escape(format_significant(q.witness_time_s, 4)) << " s from x0 = (";
        for (int i = 0; i < 6; ++i) h << (i ? ", " : "") << html_escape(num(q.witness_x0[i]));
        h << ", 0, ...)" << (q.witness_validated ? ", validated" : ", simulated only");
      } else {
        h << "&ndash;";
      }
      h << "</td></tr>\n";
    }
    h << "</table>\n";
    if (plots) {
      for (std::size_t i : bounded_outputs(run.options)) {
        const std::string png = output_stem(i) + "-delta-" + delta_tag(run.options.delta) + ".png";
        h << html_png(dir / png, std::string(kArchQuadStateNames[i]) + " enclosure");
      }
    }
  }
  h << "</body></html>\n";
  return h.str();
}

}  // namespace

std::string reach_json_text(const std::vector<ArchQuadRun>& runs, const std::string& command) {
  Json j;
  j["system"] = "arch-quad";
  bool all = !runs.empty();
  for (const auto& run : runs) all = all && run.result.verdict == Verdict::kCertified;
  j["verdict"] = all ? "certified" : "not-all-certified";
  j["settings"] = runs.empty() ? Json() : settings_json(runs.front().options);
  Json rs = Json::array();
  for (const auto& run : runs) rs.push_back(run_json(run));
  j["runs"] = rs;
  j["command"] = command;
  return j.dump(1) + "\n";
}

ReachOutputs write_reach_outputs(const std::vector<ArchQuadRun>& runs, const std::string& command,
                                 const fs::path& dir, bool plots) {
  ReachOutputs out;
  fs::create_directories(dir);
  write_file_atomic(dir / "reach.json", reach_json_text(runs, command));
  out.files.push_back("reach.json");
  for (const auto& run : runs) {
    const std::string tag = delta_tag(run.options.delta);
    const std::string csv = "flowpipe-delta-" + tag + ".csv";
    write_file_atomic(dir / csv, band_csv(run.result));
    out.files.push_back(csv);
    if (!plots) continue;
    for (std::size_t i : bounded_outputs(run.options)) {
      const std::string png = output_stem(i) + "-delta-" + tag + ".png";
      const PlotResult res = render_png(band_plot(run, csv, i), dir / png, dir);
      if (res.rendered) {
        out.files.push_back(png);
      } else {
        out.plot_errors.push_back(png + ": " + res.message);
      }
    }
  }
  write_file_atomic(dir / "index.html", index_html(runs, command, dir, plots));
  out.files.push_back("index.html");
  return out;
}

}  // namespace qc
