// SPDX-License-Identifier: MIT
#include "report/reach_report.h"

#include <cstdio>
#include <sstream>

#include "core/format.h"
#include "report/atomic_file.h"
#include "report/gnuplot.h"
#include "report/verdict_json.h"

namespace qc {

namespace {

namespace fs = std::filesystem;

/// "0.4" for Δ = 0.4: the suffix of the per-Δ files.
std::string delta_tag(double delta) { return format_significant(delta, 6); }

Json interval_json(const Interval& x) {
  return Json::array({json_number(x.lo()), json_number(x.hi())});
}

Json run_json(const ArchQuadRun& run) {
  const ArchQuadReachOptions& o = run.options;
  const ArchQuadReachResult& r = run.result;
  Json j;
  j["delta"] = o.delta;
  j["verdict"] = to_string(r.verdict);
  if (!r.undecided_because.empty()) j["undecided_because"] = r.undecided_because;
  Json reqs = Json::array();
  for (const auto& q : r.requirements) {
    Json e;
    e["name"] = q.name;
    e["requirement"] = q.text;
    e["verdict"] = to_string(q.verdict);
    e["margin_m"] = json_number(q.margin_m);
    e["simulated_margin_m"] = json_number(q.simulated_margin_m);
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
    for (double v : p.margins_m) m.push_back(json_number(v));
    e["margins_m"] = m;
    pieces.push_back(e);
    deepest = std::max(deepest, p.depth);
  }
  j["pieces"] = {{"leaves", r.pieces.size()},
                 {"split", r.pieces_split},
                 {"deepest", deepest},
                 {"list", pieces}};
  j["final_height_m"] = {
      {"enclosure", {json_number(r.final_height_lo_m), json_number(r.final_height_hi_m)}},
      {"simulated", {json_number(r.sim_final_height_lo_m), json_number(r.sim_final_height_hi_m)}}};
  Json band;
  band["t0_s"] = r.t0_s;
  band["t1_s"] = r.t1_s;
  Json lo = Json::array(), hi = Json::array(), slo = Json::array(), shi = Json::array();
  for (std::size_t k = 0; k < r.t0_s.size(); ++k) {
    lo.push_back(json_number(r.height_lo_m[k]));
    hi.push_back(json_number(r.height_hi_m[k]));
    slo.push_back(json_number(r.sim_height_lo_m[k]));
    shi.push_back(json_number(r.sim_height_hi_m[k]));
  }
  band["height_lo_m"] = lo;
  band["height_hi_m"] = hi;
  band["simulated_height_lo_m"] = slo;
  band["simulated_height_hi_m"] = shi;
  j["height_per_step"] = band;
  j["simulations"] = r.simulations_run;
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

Json settings_json(const ArchQuadReachOptions& o) {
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
          {"seed", o.seed}};
}

std::string band_csv(const ArchQuadReachResult& r) {
  std::ostringstream s;
  s.precision(17);
  s << "t0_s,t1_s,height_lo_m,height_hi_m,sim_height_lo_m,sim_height_hi_m";
  for (int i = 1; i <= 12; ++i) s << ",x" << i << "_lo,x" << i << "_hi";
  s << '\n';
  for (std::size_t k = 0; k < r.t0_s.size(); ++k) {
    s << r.t0_s[k] << ',' << r.t1_s[k] << ',' << r.height_lo_m[k] << ',' << r.height_hi_m[k] << ','
      << r.sim_height_lo_m[k] << ',' << r.sim_height_hi_m[k];
    for (const Interval& x : r.states_over_step[k]) s << ',' << x.lo() << ',' << x.hi();
    s << '\n';
  }
  return s.str();
}

std::string band_plot(const ArchQuadRun& run, const std::string& csv) {
  const ArchQuadReachResult& r = run.result;
  std::ostringstream s;
  s << "set terminal pngcairo size 1000,600\nset output @OUTPUT@\n"
    << "set datafile separator ','\n"
    << "set title 'ARCH QUAD, Delta = " << delta_tag(run.options.delta) << ": height enclosure ("
    << to_string(r.verdict) << ", " << r.pieces.size() << " piece(s))' noenhanced\n"
    << "set xlabel 'time [s]'\nset ylabel 'height x3 [m]'\nset key bottom right\n"
    << "set arrow from 0,1.4 to 5,1.4 nohead lc rgb 'red' dt 2\n"
    << "set arrow from 1,0.9 to 5,0.9 nohead lc rgb 'red' dt 2\n"
    << "set object rectangle from 4.9,0.98 to 5,1.02 fs empty border lc rgb 'red'\n"
    << "plot " << gnuplot_quote(csv)
    << " using 1:3:4 with filledcurves lc rgb '#9ecae1' title 'validated enclosure', "
    << gnuplot_quote(csv) << " using 1:5 with lines lc rgb 'black' title 'simulations (min)', "
    << gnuplot_quote(csv)
    << " using 1:6 with lines lc rgb 'black' dt 3 title 'simulations (max)'\n";
  return s.str();
}

}  // namespace

std::string reach_json_text(const std::vector<ArchQuadRun>& runs, const std::string& command) {
  Json j;
  j["system"] = "arch-quad";
  j["specification"] = {"x3 < 1.4 m on [0, 5] s", "x3 > 0.9 m on [1, 5] s",
                        "x3(5 s) in [0.98, 1.02] m"};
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
    const std::string png = "height-delta-" + tag + ".png";
    const PlotResult res = render_png(band_plot(run, csv), dir / png, dir);
    if (res.rendered) {
      out.files.push_back(png);
    } else {
      out.plot_errors.push_back(png + ": " + res.message);
    }
  }
  return out;
}

}  // namespace qc
