// SPDX-License-Identifier: MIT
#include "reach/arch_quad.h"

#include <algorithm>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/error.h"
#include "core/format.h"
#include "core/interrupt.h"
#include "core/parallel.h"

namespace qc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kOrder = 4;  // P of the Taylor method (reach/flowpipe.h)
constexpr double kHeightCeilingM = 1.4;
constexpr double kHeightFloorM = 0.9;
constexpr double kFloorFromS = 1.0;
constexpr double kGoalLoM = 0.98, kGoalHiM = 1.02;
constexpr std::size_t kHeight = 2;  // x3

using State = std::array<double, 12>;

/// The three requirements' names and texts, in the order of margins_m.
const std::array<std::pair<const char*, const char*>, 3> kRequirements{{
    {"height-below-1.4", "x3 < 1.4 m on [0, 5] s"},
    {"height-above-0.9-after-1s", "x3 > 0.9 m on [1, 5] s"},
    {"height-at-5s", "x3(5 s) in [0.98, 1.02] m"},
}};

/// Slack of each requirement over a flowpipe (min over its steps; -inf where it has no
/// step to judge, e.g. an incomplete flowpipe's final set).
std::array<double, 3> flowpipe_margins(const Flowpipe<12>& fp, double horizon) {
  std::array<double, 3> m{kInf, kInf, kInf};
  for (const auto& s : fp.steps) {
    const Interval& h = s.over_step[kHeight];
    m[0] = std::min(m[0], kHeightCeilingM - h.hi());
    if (s.t1 > kFloorFromS) m[1] = std::min(m[1], h.lo() - kHeightFloorM);
  }
  if (fp.complete) {
    const Interval h = fp.steps.back().at_end[kHeight];
    m[2] = std::min(kGoalHiM - h.hi(), h.lo() - kGoalLoM);
  } else {
    m[0] = m[1] = m[2] = -kInf;  // nothing is known past the stop
  }
  (void)horizon;
  return m;
}

/// A simulation's slack per requirement and its height range per flowpipe step.
struct Simulated {
  std::array<double, 3> margins{kInf, kInf, kInf};
  std::array<double, 3> when{};
  std::vector<double> lo, hi;
  double final_height = 0.0;
};

Simulated simulate(const ArchQuadField& f, const State& x0, double step_s, long steps,
                   double sim_step_s) {
  namespace odeint = boost::numeric::odeint;
  odeint::runge_kutta4<State> rk4;
  const auto rhs = [&f](const State& x, State& dx, double) { dx = f(x); };
  const int sub = std::max(1, static_cast<int>(std::lround(step_s / sim_step_s)));
  const double dt = step_s / sub;
  Simulated s;
  State x = x0;
  double t = 0.0;
  const auto judge = [&](double time, double h) {
    if (kHeightCeilingM - h < s.margins[0]) {
      s.margins[0] = kHeightCeilingM - h;
      s.when[0] = time;
    }
    if (time >= kFloorFromS && h - kHeightFloorM < s.margins[1]) {
      s.margins[1] = h - kHeightFloorM;
      s.when[1] = time;
    }
  };
  judge(0.0, x[kHeight]);
  for (long k = 0; k < steps; ++k) {
    double lo = x[kHeight], hi = x[kHeight];
    for (int q = 0; q < sub; ++q) {
      rk4.do_step(rhs, x, t, dt);
      t = static_cast<double>(k * sub + q + 1) * dt;
      judge(t, x[kHeight]);
      lo = std::min(lo, x[kHeight]);
      hi = std::max(hi, x[kHeight]);
    }
    s.lo.push_back(lo);
    s.hi.push_back(hi);
  }
  s.final_height = x[kHeight];
  s.margins[2] = std::min(kGoalHiM - x[kHeight], x[kHeight] - kGoalLoM);
  s.when[2] = t;
  return s;
}

/// The initial box of the 12 states for a piece of x1..x6.
std::array<Interval, 12> full_box(const std::array<Interval, 6>& piece) {
  std::array<Interval, 12> b;
  for (int i = 0; i < 12; ++i) b[i] = i < 6 ? piece[i] : Interval(0.0);
  return b;
}

}  // namespace

void ArchQuadReachOptions::validate() const {
  require(delta > 0.0 && delta <= 2.0, "reach.delta", delta, "in (0, 2]");
  flowpipe.validate();
  require(max_pieces >= 1 && max_pieces <= 1000000, "reach.max_pieces", max_pieces,
          "in [1, 1000000]");
  require(max_depth >= 0 && max_depth <= 60, "reach.max_depth", max_depth, "in [0, 60]");
  require(simulations >= 0 && simulations <= 1000000, "reach.simulations", simulations,
          "in [0, 1000000]");
  require(simulation_step_s > 0.0 && simulation_step_s <= flowpipe.step_s,
          "reach.simulation_step_s", simulation_step_s, "in (0, flowpipe step]");
  require(threads >= 0 && threads <= 1024, "reach.threads", threads, "in [0, 1024]");
}

ArchQuadReachResult reach_arch_quad(const ArchQuadReachOptions& o) {
  o.validate();
  const auto start = std::chrono::steady_clock::now();
  const ArchQuadField field{o.params};
  ArchQuadReachResult r;
  const long steps = static_cast<long>(std::ceil(o.flowpipe.horizon_s / o.flowpipe.step_s - 1e-9));
  r.flowpipe_steps = steps;
  ParallelOptions par;
  par.threads = o.threads;
  par.stop_requested = [] { return interrupt_requested(); };

  // Simulations: the 64 corners, the centre and `simulations` uniform points of the box.
  std::vector<State> starts;
  for (int c = 0; c < 64; ++c) {
    State x{};
    for (int i = 0; i < 6; ++i) x[i] = ((c >> i) & 1) ? o.delta : -o.delta;
    starts.push_back(x);
  }
  starts.push_back(State{});
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-o.delta, o.delta);
  for (int q = 0; q < o.simulations; ++q) {
    State x{};
    for (int i = 0; i < 6; ++i) x[i] = u(rng);
    starts.push_back(x);
  }
  r.simulations_run = static_cast<long>(starts.size());
  std::vector<Simulated> sims(starts.size());
  parallel_for(
      static_cast<long>(starts.size()),
      [&](long i) {
        sims[i] = simulate(field, starts[i], o.flowpipe.step_s, steps, o.simulation_step_s);
      },
      par);
  if (interrupt_requested()) {
    r.undecided_because = "interrupted";
    return r;
  }
  r.requirements.resize(3);
  for (int q = 0; q < 3; ++q) {
    auto& req = r.requirements[q];
    req.name = kRequirements[q].first;
    req.text = kRequirements[q].second;
    req.simulated_margin_m = kInf;
    for (std::size_t i = 0; i < sims.size(); ++i) {
      if (sims[i].margins[q] < req.simulated_margin_m) {
        req.simulated_margin_m = sims[i].margins[q];
        req.witness_x0 = starts[i];
        req.witness_time_s = sims[i].when[q];
      }
    }
  }
  r.sim_height_lo_m.assign(steps, kInf);
  r.sim_height_hi_m.assign(steps, -kInf);
  r.sim_final_height_lo_m = kInf;
  r.sim_final_height_hi_m = -kInf;
  for (const auto& s : sims) {
    for (long k = 0; k < steps; ++k) {
      r.sim_height_lo_m[k] = std::min(r.sim_height_lo_m[k], s.lo[k]);
      r.sim_height_hi_m[k] = std::max(r.sim_height_hi_m[k], s.hi[k]);
    }
    r.sim_final_height_lo_m = std::min(r.sim_final_height_lo_m, s.final_height);
    r.sim_final_height_hi_m = std::max(r.sim_final_height_hi_m, s.final_height);
  }
  // A requirement a simulation violates needs no enclosure; its witness is then validated by
  // the flowpipe from that one initial state.
  std::array<bool, 3> falsified{};
  for (int q = 0; q < 3; ++q) {
    falsified[q] = r.requirements[q].simulated_margin_m < 0.0;
    if (!falsified[q]) continue;
    auto& req = r.requirements[q];
    std::array<Interval, 12> point;
    for (int i = 0; i < 12; ++i) point[i] = Interval(req.witness_x0[i]);
    const Flowpipe<12> fp =
        compute_flowpipe<12, kOrder>(field, Zonotope<12>::of_box(point), o.flowpipe);
    for (const auto& s : fp.steps) {
      const Interval& h = s.at_end[kHeight];
      const bool beyond = (q == 0 && h.lo() > kHeightCeilingM) ||
                          (q == 1 && s.t1 >= kFloorFromS && h.hi() < kHeightFloorM);
      if (beyond) {
        req.witness_validated = true;
        req.witness_validated_time_s = s.t1;
        break;
      }
    }
    if (q == 2 && fp.complete) {
      const Interval& h = fp.steps.back().at_end[kHeight];
      if (h.lo() > kGoalHiM || h.hi() < kGoalLoM) {
        req.witness_validated = true;
        req.witness_validated_time_s = fp.steps.back().t1;
      }
    }
  }

  // Flowpipes of pieces, bisected where a requirement not yet falsified is undecided.
  std::array<Interval, 6> whole;
  for (auto& b : whole) b = Interval(-o.delta, o.delta);
  std::vector<ArchQuadPiece> todo{ArchQuadPiece{whole, 0, false, "", {}}};
  r.t0_s.resize(steps);
  r.t1_s.resize(steps);
  for (long k = 0; k < steps; ++k) {
    r.t0_s[k] = static_cast<double>(k) * o.flowpipe.step_s;
    r.t1_s[k] = static_cast<double>(k + 1) * o.flowpipe.step_s;
  }
  r.height_lo_m.assign(steps, kInf);
  r.height_hi_m.assign(steps, -kInf);
  std::vector<bool> band_started(static_cast<std::size_t>(steps), false);
  r.states_over_step.assign(static_cast<std::size_t>(steps), std::array<Interval, 12>{});
  r.final_height_lo_m = kInf;
  r.final_height_hi_m = -kInf;
  long total = 1;
  bool stopped = false;
  while (!todo.empty() && !stopped) {
    std::vector<Flowpipe<12>> fps(todo.size());
    const long done = parallel_for(
        static_cast<long>(todo.size()),
        [&](long i) {
          fps[i] = compute_flowpipe<12, kOrder>(field, Zonotope<12>::of_box(full_box(todo[i].box)),
                                                o.flowpipe);
        },
        par);
    if (done < static_cast<long>(todo.size()) || interrupt_requested()) {
      stopped = true;
      r.undecided_because = "interrupted";
      break;
    }
    std::vector<ArchQuadPiece> next;
    for (std::size_t i = 0; i < todo.size(); ++i) {
      ArchQuadPiece piece = todo[i];
      const Flowpipe<12>& fp = fps[i];
      piece.complete = fp.complete;
      piece.stopped_because = fp.stopped_because;
      piece.margins_m = flowpipe_margins(fp, o.flowpipe.horizon_s);
      bool needs_more = false;
      for (int q = 0; q < 3; ++q)
        needs_more = needs_more || (!falsified[q] && !(piece.margins_m[q] > 0.0));
      if (needs_more && piece.depth < o.max_depth && total + 1 <= o.max_pieces) {
        // Bisect the initial coordinate the height is most sensitive to.
        std::size_t dim = 0;
        double best = -1.0;
        for (std::size_t j = 0; j < fp.initial_generator_reach.size() && j < 6; ++j) {
          if (fp.initial_generator_reach[j][kHeight] > best) {
            best = fp.initial_generator_reach[j][kHeight];
            dim = j;
          }
        }
        if (best <= 0.0) dim = static_cast<std::size_t>(piece.depth % 6);
        ArchQuadPiece a = piece, b = piece;
        const double mid = piece.box[dim].mid();
        a.box[dim] = Interval(piece.box[dim].lo(), mid);
        b.box[dim] = Interval(mid, piece.box[dim].hi());
        a.depth = b.depth = piece.depth + 1;
        next.push_back(a);
        next.push_back(b);
        ++total;
        ++r.pieces_split;
        continue;
      }
      for (long k = 0; k < steps; ++k) {
        std::array<Interval, 12> b;
        if (k < static_cast<long>(fp.steps.size())) {
          b = fp.steps[k].over_step;
        } else {
          b.fill(Interval(-kInf, kInf));  // unknown past the stop
        }
        for (int q = 0; q < 12; ++q) {
          r.states_over_step[k][q] = band_started[k] ? hull(r.states_over_step[k][q], b[q]) : b[q];
        }
        band_started[k] = true;
        r.height_lo_m[k] = r.states_over_step[k][kHeight].lo();
        r.height_hi_m[k] = r.states_over_step[k][kHeight].hi();
      }
      if (fp.complete) {
        r.final_height_lo_m = std::min(r.final_height_lo_m, fp.steps.back().at_end[kHeight].lo());
        r.final_height_hi_m = std::max(r.final_height_hi_m, fp.steps.back().at_end[kHeight].hi());
      } else {
        r.final_height_lo_m = -kInf;
        r.final_height_hi_m = kInf;
      }
      r.pieces.push_back(piece);
    }
    todo = std::move(next);
  }

  // Verdicts per requirement.
  bool all_certified = !stopped;
  bool any_falsified = false;
  for (int q = 0; q < 3; ++q) {
    auto& req = r.requirements[q];
    if (falsified[q]) {
      req.verdict = Verdict::kFalsified;
      req.margin_m = req.simulated_margin_m;
      any_falsified = true;
      all_certified = false;
      continue;
    }
    double m = kInf;
    for (const auto& p : r.pieces) m = std::min(m, p.margins_m[q]);
    req.margin_m = m;
    req.verdict = (!stopped && m > 0.0) ? Verdict::kCertified : Verdict::kUndecided;
    all_certified = all_certified && req.verdict == Verdict::kCertified;
    if (req.verdict == Verdict::kUndecided && r.undecided_because.empty()) {
      std::string why;
      for (const auto& p : r.pieces) {
        if (!p.complete && !p.stopped_because.empty()) {
          why = "a flowpipe stopped: " + p.stopped_because;
          break;
        }
      }
      if (why.empty()) {
        why = "the enclosures do not separate the height from the limit (slack " +
              format_number(m) + " m) with " + std::to_string(r.pieces.size()) +
              " pieces (max_pieces " + std::to_string(o.max_pieces) + ", max_depth " +
              std::to_string(o.max_depth) + ")";
      }
      r.undecided_because = why;
    }
  }
  r.verdict = any_falsified ? Verdict::kFalsified
                            : (all_certified ? Verdict::kCertified : Verdict::kUndecided);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace qc
