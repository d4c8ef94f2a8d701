// SPDX-License-Identifier: MIT
#include "quadcert/report/gain_region_report.h"

#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadcert/core/bytes.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/report/atomic_file.h"
#include "quadcert/report/gnuplot.h"
#include "quadcert/report/html.h"

namespace qc {

GainRegionReportContext gain_region_report_context(const std::string& config,
                                                   const std::string& preset,
                                                   const std::vector<std::string>& sets,
                                                   bool recheck, bool no_maps,
                                                   const std::string& out) {
  GainRegionReportContext ctx;
  ctx.replay_base = "quadcert gain-region " + (config.empty() ? "--preset " + shell_quote(preset)
                                                              : "--config " + shell_quote(config));
  ctx.replay_sets = sets;
  ctx.command_line = ctx.replay_base;
  for (const auto& s : sets) ctx.command_line += " --set " + shell_quote(s);
  // The flags that change what the report holds (the recheck's counts, the maps).
  if (recheck) ctx.command_line += " --recheck";
  if (no_maps) ctx.command_line += " --no-maps";
  ctx.command_line += " --out " + shell_quote(out);
  ctx.render_maps = !no_maps;
  return ctx;
}

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

/// Colours of the verdicts (see the file comment for their greyscale luminances).
constexpr const char* kCertifiedColour = "#1b3a6b";
constexpr const char* kUndecidedColour = "#e08214";
constexpr const char* kFalsifiedColour = "#fff3b0";
/// holds-on-samples (a simulated condition, never certified): a light blue, between the
/// certified and the falsified luminance.
constexpr const char* kHoldsOnSamplesColour = "#8fb8e8";
/// How many counterexamples region.json and index.html list per condition.
constexpr std::size_t kListedCounterexamples = 5;
/// Leaves listed per condition in region.json's leaf_list (in the branch and bound's order);
/// a larger run lists the first ones and says so (leaf_list_complete), because the file would
/// reach tens of MB (v1-ultimate-bound has 162,566 leaves). The maps, fractions, summaries and
/// counterexamples always use every leaf.
constexpr std::size_t kListedLeaves = 20000;
/// Stands for a condition's leaf_list while the document is indented (region_json_text).
const char* const kLeafListPlaceholder = "@@quadcert-leaf-list@@";

Json interval_json(const Interval& x) { return Json::array({x.lo(), x.hi()}); }

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string replay_command(const GainRegionReportContext& ctx, const RegionResult& r,
                           const std::vector<double>& point) {
  std::string cmd = ctx.replay_base;
  for (const std::string& s : ctx.replay_sets) {
    const std::string key = s.substr(0, s.find('='));
    bool restated = false;
    for (const auto& p : r.parameters) restated = restated || key == "reference." + p.key;
    if (!restated) cmd += " --set " + shell_quote(s);
  }
  for (std::size_t j = 0; j < r.parameters.size(); ++j) {
    cmd +=
        " --set " + shell_quote("reference." + r.parameters[j].key + "=" + format_number(point[j]));
  }
  return cmd;
}

/// Leaves of the 2-D (or 1-D) slice through the reference point.
bool in_slice(const RegionLeaf& leaf, const std::vector<double>& reference) {
  for (std::size_t j = 2; j < leaf.box.size(); ++j) {
    if (j >= reference.size() || !leaf.box[j].contains(reference[j])) return false;
  }
  return true;
}

std::vector<double> slice_point(const RegionResult& r) {
  if (r.reference) return r.reference->point;
  std::vector<double> p;
  for (const auto& q : r.parameters) p.push_back(0.5 * (q.lo + q.hi));
  return p;
}

std::string axis_label(const ParameterRange& p) {
  return p.key + " [" + (p.unit.empty() ? "-" : p.unit) + "]";
}

/// `s` as a double-quoted gnuplot string; a newline becomes gnuplot's \n (a line break).
std::string gp_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// The colour of a leaf's verdict on the map.
const char* verdict_colour(Verdict v) {
  switch (v) {
    case Verdict::kCertified:
      return kCertifiedColour;
    case Verdict::kHoldsOnSamples:
      return kHoldsOnSamplesColour;
    case Verdict::kFalsified:
      return kFalsifiedColour;
    default:
      return kUndecidedColour;
  }
}

/// `items` joined by ", " into lines of at most kTitleLineChars characters (an item longer
/// than that gets a line of its own).
constexpr std::size_t kTitleLineChars = 100;
std::string wrapped(const std::string& head, const std::vector<std::string>& items) {
  std::string out = head, line = head;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string piece = items[i] + (i + 1 < items.size() ? "," : "");
    if (line.size() + 1 + piece.size() > kTitleLineChars && line.size() > head.size()) {
      out += "\n" + piece;
      line = piece;
    } else {
      out += " " + piece;
      line += " " + piece;
    }
  }
  return out;
}

/// Renders the map of one condition to `png`; returns the gnuplot message when it fails. The
/// leaves of the slice are written to a temporary data file beside it (removed on every path
/// out, an interrupt included, and counted with the other temporary files).
PlotResult render_map(const GainRegionResult& result, std::size_t ci, const fs::path& png,
                      const fs::path& dir) {
  const RegionResult& r = result.regions[ci];
  const std::vector<double> ref = slice_point(r);
  const bool two_d = r.parameters.size() >= 2;
  TemporaryFile data(dir / (png.stem().string() + ".dat"));
  {
    std::ofstream out(data.path());
    for (const auto& leaf : r.leaves) {
      if (!in_slice(leaf, ref)) continue;
      const char* colour = verdict_colour(leaf.decision.verdict);
      const double ylo = two_d ? leaf.box[1].lo() : 0.0;
      const double yhi = two_d ? leaf.box[1].hi() : 1.0;
      out << format_number(leaf.box[0].lo()) << ' ' << format_number(leaf.box[0].hi()) << ' '
          << format_number(ylo) << ' ' << format_number(yhi) << ' '
          << std::stoul(colour + 1, nullptr, 16) << '\n';
    }
  }
  return render_png(gain_region_map_script(result, ci, data.path().filename().string()), png, dir);
}

/// Whether condition `ci`'s reference point is the paper's (GainRegionResult).
bool is_papers(const GainRegionResult& result, std::size_t ci) {
  return ci < result.reference_is_papers.size() && result.reference_is_papers[ci];
}

/// What the report calls condition `ci`'s reference point.
std::string reference_name(const GainRegionResult& result, std::size_t ci) {
  return is_papers(result, ci) ? "paper's point" : "reference point";
}

}  // namespace

std::string gain_region_config_hash(const GainRegionOptions& o) {
  Json c;
  c["conditions"] = o.conditions;
  Json params = Json::array();
  for (const auto& p : o.parameters) params.push_back({p.key, p.lo, p.hi});
  c["parameters"] = params;
  c["values"] = o.values;
  c["reference"] = o.reference;
  c["attitude_axes"] = o.settings.attitude_axes;
  c["position_axis"] = o.settings.position_axis;
  c["max_depth"] = o.max_depth;
  c["resolution"] = o.resolution;
  if (o.min_relative_width > 0.0) c["min_relative_width"] = o.min_relative_width;
  if (!o.settings.performance.metric.empty()) {
    c["performance"] = {{"metric", o.settings.performance.metric},
                        {"bound", o.settings.performance.bound},
                        {"at_most", o.settings.performance.at_most},
                        {"samples_per_axis", o.settings.performance.samples_per_axis},
                        {"max_simulations", o.settings.performance.max_simulations}};
  }
  const std::string text = c.dump();
  const std::uint64_t h = fnv1a_64(text);
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Json gain_region_json(const GainRegionResult& result, const GainRegionReportContext& ctx) {
  const GainRegionOptions& o = result.options;
  Json j;
  j["tool"] = "quadcert gain-region";
  j["version"] = QUADCERT_VERSION;
  j["command"] = ctx.command_line;
  j["config_hash"] = gain_region_config_hash(o);
  j["source"] = o.source;
  Json params = Json::array();
  for (const auto& p : o.parameters) {
    params.push_back({{"key", p.key}, {"unit", p.unit}, {"min", p.lo}, {"max", p.hi}});
  }
  j["parameters"] = params;
  j["max_depth"] = o.max_depth;
  j["resolution"] = o.resolution;
  j["min_relative_width"] =
      o.min_relative_width > 0.0 ? o.min_relative_width : 1.0 / double(o.resolution);
  j["attitude_axes"] = o.settings.attitude_axes;
  j["position_axis"] = o.settings.position_axis;
  Json findings = Json::array();
  Json conds = Json::array();
  for (std::size_t ci = 0; ci < result.regions.size(); ++ci) {
    const RegionResult& r = result.regions[ci];
    Json c;
    c["name"] = r.condition;
    c["claim"] = result.claims[ci];
    Json specs = Json::array();
    for (const auto& m : r.margin_specs) {
      specs.push_back({{"name", m.name}, {"meaning", m.meaning}, {"strict", m.strict}});
    }
    c["margins"] = specs;
    c["fractions"] = {{"certified", r.certified_fraction},
                      {"falsified", r.falsified_fraction},
                      {"undecided", r.undecided_fraction}};
    c["boxes_evaluated"] = r.boxes_evaluated;
    c["leaves"] = r.leaves.size();
    c["seconds"] = r.seconds;
    c["counterexamples_in_undecided"] = r.counterexamples_in_undecided;
    Json summary = Json::object();
    for (const auto& [k, v] : r.summary) summary[k] = number_or_null(v);
    c["summary"] = summary;
    Json fixed = Json::object();  // with the box, every value the condition was evaluated at
    if (ci < result.fixed_inputs.size()) {
      for (const auto& [k, v] : result.fixed_inputs[ci]) fixed[k] = v;
    }
    c["fixed_inputs"] = fixed;
    if (ci < result.rechecks.size()) {
      const RecheckResult& rc = result.rechecks[ci];
      c["recheck"] = {{"precision_bits", rc.precision_bits},
                      {"certified_boxes", rc.certified_boxes},
                      {"agreed", rc.agreed},
                      {"disagreements", rc.disagreements.size()}};
    }
    Json finding = {{"condition", r.condition}, {"claim", result.claims[ci]}};
    if (r.reference) {
      Json ref;
      ref["point"] = r.reference->point;
      ref["verdict"] = to_string(r.reference->verdict);
      Json ms = Json::array();
      for (double m : r.reference->margins) ms.push_back(number_or_null(m));
      ref["margins"] = ms;
      Json me = Json::array();
      for (const auto& m : r.reference->margin_enclosures) me.push_back(interval_json(m));
      ref["margin_enclosures"] = me;
      ref["replay"] = replay_command(ctx, r, r.reference->point);
      ref["is_papers"] = is_papers(result, ci);
      c["reference"] = ref;
      finding["papers_point_verdict"] = to_string(r.reference->verdict);
      finding["papers_point_margins"] = ms;
      finding["reference_is_papers"] = is_papers(result, ci);
    }
    finding["certified_fraction"] = r.certified_fraction;
    finding["falsified_fraction"] = r.falsified_fraction;
    findings.push_back(finding);
    if (r.tightest_certified) {
      const RegionLeaf& t = r.leaves[*r.tightest_certified];
      Json box = Json::array();
      for (const auto& x : t.box) box.push_back(interval_json(x));
      c["tightest_certified"] = {{"box", box}, {"worst_margin_lo", t.decision.worst_margin_lo}};
    }
    Json cex = Json::array();
    Json leaves = Json::array();
    for (const auto& leaf : r.leaves) {
      Json l;
      Json box = Json::array();
      for (const auto& x : leaf.box) box.push_back(interval_json(x));
      l["box"] = box;
      l["verdict"] = to_string(leaf.decision.verdict);
      Json me = Json::array();
      for (const auto& m : leaf.decision.margins) me.push_back(interval_json(m));
      l["margins"] = me;
      if (leaf.witness) {
        l["witness"] = *leaf.witness;
        if (cex.size() < kListedCounterexamples) {
          cex.push_back({{"point", *leaf.witness},
                         {"in", to_string(leaf.decision.verdict)},
                         {"replay", replay_command(ctx, r, *leaf.witness)}});
        }
      }
      if (leaves.size() < kListedLeaves) leaves.push_back(l);
    }
    c["counterexamples"] = cex;
    c["leaf_list"] = leaves;
    c["leaf_list_complete"] = r.leaves.size() <= kListedLeaves;
    conds.push_back(c);
  }
  j["findings"] = findings;
  j["conditions"] = conds;
  return j;
}

namespace {

/// region.json's text: indented by 2, except that each leaf of a leaf_list takes one compact
/// line (the same JSON value; a third of the size).
std::string region_json_text(Json j) {  // a copy: its leaf lists are moved out
  std::vector<Json> lists;
  for (auto& c : j["conditions"]) {
    lists.push_back(std::move(c["leaf_list"]));
    c["leaf_list"] = kLeafListPlaceholder;
  }
  std::string text = j.dump(2);
  // The key and the quoted placeholder: inside a JSON string a quote is escaped, so this text
  // can only be the placeholder's own entry.
  const std::string token = std::string("\"leaf_list\": \"") + kLeafListPlaceholder + "\"";
  std::size_t from = 0;
  for (const Json& list : lists) {
    const std::size_t at = text.find(token, from);
    if (at == std::string::npos) throw std::logic_error("region.json: leaf_list placeholder lost");
    std::string compact = "[";
    for (std::size_t i = 0; i < list.size(); ++i) {
      compact += (i == 0 ? "\n        " : ",\n        ") + list[i].dump();
    }
    compact += list.empty() ? "]" : "\n      ]";
    compact = "\"leaf_list\": " + compact;
    text.replace(at, token.size(), compact);
    from = at + compact.size();
  }
  return text + "\n";
}

}  // namespace

std::string gain_region_map_script(const GainRegionResult& result, std::size_t ci,
                                   const std::string& data_file) {
  const RegionResult& r = result.regions.at(ci);
  const std::vector<double> ref = slice_point(r);
  const bool two_d = r.parameters.size() >= 2;
  const bool sampled = r.kind != ConditionKind::kRigorous;
  // The title: the condition, how it is judged, the slice of a box of more than two
  // dimensions, and every fixed value the condition read (T, delta1, ...).
  std::string title = r.condition;
  if (sampled) title += " (judged by simulation at the cells' centres; never certified)";
  std::vector<std::string> slice;
  for (std::size_t j = 2; j < r.parameters.size() && j < ref.size(); ++j) {
    slice.push_back(r.parameters[j].key + " = " + format_number(ref[j]) + " [" +
                    (r.parameters[j].unit.empty() ? "-" : r.parameters[j].unit) + "]");
  }
  if (!slice.empty()) title += "\n" + wrapped("slice at", slice);
  std::vector<std::string> fixed;
  if (ci < result.fixed_inputs.size()) {
    for (const auto& [k, v] : result.fixed_inputs[ci])
      fixed.push_back(k + " = " + format_number(v));
  }
  if (!fixed.empty()) {
    title += "\n" + wrapped("fixed values:", fixed);
  } else if (sampled) {
    // A simulated condition reads the whole scenario: every key but the box's is fixed there.
    title += "\nfixed values: every other key of the scenario of " + result.options.source;
  } else {
    title += "\nfixed values: none (every input is a box dimension)";
  }
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 900,760 font 'DejaVu Sans,11'\nset output "
        "@OUTPUT@\n";
  gp << "set title " << gp_string(title) << "\n";
  gp << "set xlabel " << gp_string(axis_label(r.parameters[0])) << "\n";
  if (two_d) {
    gp << "set ylabel " << gp_string(axis_label(r.parameters[1])) << "\n";
  } else {
    gp << "unset ytics\n";
  }
  gp << "set xrange [" << format_number(r.parameters[0].lo) << ":"
     << format_number(r.parameters[0].hi) << "]\n";
  if (two_d) {
    gp << "set yrange [" << format_number(r.parameters[1].lo) << ":"
       << format_number(r.parameters[1].hi) << "]\n";
  } else {
    gp << "set yrange [0:1]\n";
  }
  gp << "set key outside below horizontal\n";
  gp << "plot " << gnuplot_quote(data_file)
     << " using (($1+$2)/2):(($3+$4)/2):1:2:3:4:5 with boxxyerror fs solid 1.0 "
        "noborder lc rgb variable notitle";
  // The key: a simulated condition's cells hold on samples (never certified).
  const std::vector<std::pair<const char*, const char*>> entries =
      sampled ? std::vector<std::pair<const char*, const char*>>{{kHoldsOnSamplesColour,
                                                                  "holds on samples"},
                                                                 {kUndecidedColour, "undecided"},
                                                                 {kFalsifiedColour, "falsified"}}
              : std::vector<std::pair<const char*, const char*>>{{kCertifiedColour, "certified"},
                                                                 {kUndecidedColour, "undecided"},
                                                                 {kFalsifiedColour, "falsified"}};
  for (const auto& [colour, name] : entries) {
    gp << ", \\\n  keyentry with boxes fs solid 1.0 "
       << (colour == kFalsifiedColour ? "border lc rgb '#000000' " : "") << "lc rgb '" << colour
       << "' title '" << name << "'";
  }
  if (r.reference) {
    const double y = two_d ? ref[1] : 0.5;
    std::string coords = format_number(ref[0]);
    if (two_d) coords += ", " + format_number(ref[1]);
    gp << ", \\\n  '+' using (" << format_number(ref[0]) << "):(" << format_number(y)
       << ") every ::0::0 with points pt 7 ps 2.2 lc rgb '#ffffff' notitle, \\\n";
    gp << "  '+' using (" << format_number(ref[0]) << "):(" << format_number(y)
       << ") every ::0::0 with points pt 7 ps 1.4 lc rgb '#000000' title "
       << gp_string(reference_name(result, ci) + " (" + coords + ")");
  }
  gp << "\n";
  return gp.str();
}

void write_gain_region_report(const GainRegionResult& result, const GainRegionReportContext& ctx,
                              const fs::path& dir) {
  fs::create_directories(dir);
  const Json j = gain_region_json(result, ctx);
  write_file_atomic(dir / "region.json", region_json_text(j));

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       "<title>quadcert gain-region</title>\n<style>body{font-family:sans-serif;max-width:"
       "1000px;margin:2em auto;padding:0 1em}table{border-collapse:collapse}td,th{border:1px "
       "solid #999;padding:3px 8px;text-align:left}code{background:#f2f2f2}"
       "img{max-width:100%}</style></head><body>\n";
  h << "<h1>quadcert gain-region</h1>\n<p>Command: <code>" << html_escape(ctx.command_line)
    << "</code><br>Configuration hash: <code>" << j["config_hash"].get<std::string>()
    << "</code> &middot; source: " << html_escape(result.options.source) << "</p>\n";
  h << "<p>Certified boxes are proved by interval arithmetic with outward rounding for every "
       "point of the box; falsified boxes violate the condition at every point (their midpoint "
       "is re-checked with a point enclosure); undecided boxes are neither at the configured "
       "depth and resolution (a counterexample inside one is listed when its midpoint "
       "fails).</p>\n";
  h << "<h2>Findings</h2>\n<table><tr><th>condition</th><th>claim</th><th>reference point "
       "(the paper's where marked)</th><th>margins "
       "there</th><th>certified</th><th>falsified</th><th>undecided</th></tr>\n";
  for (std::size_t ci = 0; ci < result.regions.size(); ++ci) {
    const RegionResult& r = result.regions[ci];
    h << "<tr><td>" << html_escape(r.condition) << "</td><td>" << html_escape(result.claims[ci])
      << "</td><td>"
      << (r.reference ? std::string(to_string(r.reference->verdict)) +
                            (is_papers(result, ci) ? " (paper's point)" : " (reference point)")
                      : std::string("n/a"))
      << "</td><td>";
    if (r.reference) {
      for (std::size_t m = 0; m < r.reference->margins.size(); ++m) {
        h << html_escape(r.margin_specs[m].name) << " = "
          << format_significant(r.reference->margins[m], 6) << "<br>";
      }
    }
    h << "</td><td>" << format_significant(100.0 * r.certified_fraction, 4) << " %</td><td>"
      << format_significant(100.0 * r.falsified_fraction, 4) << " %</td><td>"
      << format_significant(100.0 * r.undecided_fraction, 4) << " %</td></tr>\n";
  }
  h << "</table>\n";
  for (std::size_t ci = 0; ci < result.regions.size(); ++ci) {
    const RegionResult& r = result.regions[ci];
    h << "<h2>" << html_escape(r.condition) << "</h2>\n<p>" << html_escape(result.claims[ci])
      << "</p>\n";
    const fs::path png = dir / ("map-" + r.condition + ".png");
    if (ctx.render_maps) {
      const PlotResult p = render_map(result, ci, png, dir);
      if (p.rendered) {
        h << html_png(png, "region map of " + r.condition);
      } else {
        h << "<p>map not rendered: " << html_escape(p.message) << "</p>\n";
      }
    }
    h << "<p>Boxes decided: " << r.boxes_evaluated << " (" << r.leaves.size() << " leaves) in "
      << format_significant(r.seconds, 3) << " s. Margins: ";
    for (const auto& m : r.margin_specs) {
      h << "<code>" << html_escape(m.name) << "</code> = " << html_escape(m.meaning)
        << (m.strict ? " &gt; 0" : " &ge; 0") << "; ";
    }
    h << "</p>\n";
    if (ci < result.fixed_inputs.size() && !result.fixed_inputs[ci].empty()) {
      h << "<p>Fixed inputs (every value the condition read that is not a box dimension): ";
      for (const auto& [k, v] : result.fixed_inputs[ci]) {
        h << "<code>" << html_escape(k) << "</code> = " << format_number(v) << "; ";
      }
      h << "</p>\n";
    }
    if (r.reference) {
      h << "<p>" << (is_papers(result, ci) ? "Paper's point" : "Reference point") << ": ";
      for (std::size_t d = 0; d < r.parameters.size() && d < r.reference->point.size(); ++d) {
        h << "<code>" << html_escape(r.parameters[d].key)
          << "</code> = " << format_number(r.reference->point[d]) << "; ";
      }
      h << to_string(r.reference->verdict) << ".</p>\n";
    }
    if (ci < result.rechecks.size() && r.kind == ConditionKind::kRigorous) {
      const RecheckResult& rc = result.rechecks[ci];
      h << "<p>MPFI recheck at " << rc.precision_bits << " bits: " << rc.agreed << " of "
        << rc.certified_boxes << " certified boxes agree";
      if (!rc.disagreements.empty()) {
        h << ", <strong>" << rc.disagreements.size()
          << " disagree (an internal failure: the certificate is not trusted)</strong>";
      }
      h << ".</p>\n";
    }
    if (!r.summary.empty()) {
      h << "<p>Summary: ";
      for (const auto& [k, v] : r.summary) {
        h << "<code>" << html_escape(k) << "</code> = " << format_significant(v, 6) << "; ";
      }
      h << "</p>\n";
    }
    if (r.tightest_certified) {
      const RegionLeaf& t = r.leaves[*r.tightest_certified];
      h << "<p>Tightest certified box: ";
      for (std::size_t d = 0; d < t.box.size(); ++d) {
        h << html_escape(r.parameters[d].key) << " in [" << format_significant(t.box[d].lo(), 6)
          << ", " << format_significant(t.box[d].hi(), 6) << "] ";
      }
      h << "with smallest margin lower bound " << format_significant(t.decision.worst_margin_lo, 4)
        << ".</p>\n";
    }
    const auto& cex = j["conditions"][ci]["counterexamples"];
    if (!cex.empty()) {
      h << "<p>Counterexamples (replay):</p><ul>\n";
      for (const auto& c : cex) {
        h << "<li><code>" << html_escape(c["replay"].get<std::string>()) << "</code></li>\n";
      }
      h << "</ul>\n";
    }
  }
  h << "</body></html>\n";
  write_file_atomic(dir / "index.html", h.str());
}

}  // namespace qc
