// SPDX-License-Identifier: MIT
#include "quadcert/reach/arch_quad.h"

#include <algorithm>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/parallel.h"

namespace qc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kOrder = 4;   // P of the Taylor method (reach/flowpipe.h)
constexpr std::size_t kHeight = 2;  // x3
/// Two times are the same instant when they differ by less than this share of a step.
constexpr double kSameInstant = 1e-9;
/// Simulations are reduced into this many partial bands in parallel (then merged).
constexpr long kSimulationChunks = 16;
/// Bounds of the options that multiply work or memory (validate).
constexpr double kMinStepS = 1e-3, kMaxStepS = 0.1, kMinSimulationStepS = 1e-6;
constexpr int kMaxPieces = 65536;
/// Pieces whose flowpipes are held in memory at once.
constexpr std::size_t kPiecesPerBatch = 64;

using State = std::array<double, 12>;

bool overlaps(const ReachRequirement& q, double t0, double t1) {
  return t1 > q.from_s && t0 < q.to_s;
}

/// Slack of an enclosure against a requirement's bounds (> 0: inside, strictly).
double slack(const ReachRequirement& q, const Interval& x) {
  return std::min(q.below - x.hi(), x.lo() - q.above);
}
double slack(const ReachRequirement& q, double x) { return std::min(q.below - x, x - q.above); }

/// Slack of each requirement over a flowpipe (min over its steps); -inf when the flowpipe is
/// incomplete (nothing is known past its stop).
std::vector<double> flowpipe_margins(const Flowpipe<12>& fp,
                                     const std::vector<ReachRequirement>& reqs, double step) {
  std::vector<double> m(reqs.size(), kInf);
  if (!fp.complete) {
    std::fill(m.begin(), m.end(), -kInf);
    return m;
  }
  for (std::size_t r = 0; r < reqs.size(); ++r) {
    const ReachRequirement& q = reqs[r];
    for (const auto& s : fp.steps) {
      if (q.at_s) {
        if (std::fabs(s.t1 - *q.at_s) <= kSameInstant * step) {
          m[r] = std::min(m[r], slack(q, s.at_end[q.output]));
        }
      } else if (overlaps(q, s.t0, s.t1)) {
        m[r] = std::min(m[r], slack(q, s.over_step[q.output]));
      }
    }
  }
  return m;
}

/// A simulation's slack per requirement (and when it is worst).
struct Simulated {
  std::vector<double> margins, when;
};

/// The simulations' range per step and state, for one chunk of them.
struct SimulatedBand {
  std::vector<State> lo, hi;
  State final_lo{}, final_hi{};
};

/// One RK4 simulation from x0, judged against every requirement at every sub-step, and its
/// range merged into `band`.
Simulated simulate(const ArchQuadField& f, const State& x0, const ArchQuadReachOptions& o,
                   long steps, SimulatedBand& band) {
  namespace odeint = boost::numeric::odeint;
  odeint::runge_kutta4<State> rk4;
  const auto rhs = [&f](const State& x, State& dx, double) { dx = f(x); };
  const double step_s = o.flowpipe.step_s;
  const int sub = std::max(1, static_cast<int>(std::lround(step_s / o.simulation_step_s)));
  const double dt = step_s / sub;
  const auto& reqs = o.requirements;
  Simulated s;
  s.margins.assign(reqs.size(), kInf);
  s.when.assign(reqs.size(), 0.0);
  State x = x0;
  const auto judge = [&](double time, const State& y, bool step_end) {
    for (std::size_t r = 0; r < reqs.size(); ++r) {
      const ReachRequirement& q = reqs[r];
      const bool applies = q.at_s ? step_end && std::fabs(time - *q.at_s) <= kSameInstant * step_s
                                  : time >= q.from_s && time <= q.to_s;
      if (!applies) continue;
      const double v = slack(q, y[q.output]);
      if (v < s.margins[r]) {
        s.margins[r] = v;
        s.when[r] = time;
      }
    }
  };
  judge(0.0, x, false);
  for (long k = 0; k < steps; ++k) {
    State lo = x, hi = x;
    for (int q = 0; q < sub; ++q) {
      const double t = (static_cast<double>(k) * sub + q) * dt;
      rk4.do_step(rhs, x, t, dt);
      const double t_next = static_cast<double>(k * sub + q + 1) * dt;
      judge(t_next, x, q + 1 == sub);
      for (int i = 0; i < 12; ++i) {
        lo[i] = std::min(lo[i], x[i]);
        hi[i] = std::max(hi[i], x[i]);
      }
    }
    for (int i = 0; i < 12; ++i) {
      band.lo[k][i] = std::min(band.lo[k][i], lo[i]);
      band.hi[k][i] = std::max(band.hi[k][i], hi[i]);
    }
  }
  for (int i = 0; i < 12; ++i) {
    band.final_lo[i] = std::min(band.final_lo[i], x[i]);
    band.final_hi[i] = std::max(band.final_hi[i], x[i]);
  }
  return s;
}

/// The initial box of the 12 states for a piece of x1..x6.
std::array<Interval, 12> full_box(const std::array<Interval, 6>& piece) {
  std::array<Interval, 12> b;
  for (int i = 0; i < 12; ++i) b[i] = i < 6 ? piece[i] : Interval(0.0);
  return b;
}

/// A number for a requirement's text: "1.4", "-0.5".
std::string num(double v) { return format_significant(v, 6); }

}  // namespace

std::optional<std::size_t> arch_quad_state_index(const std::string& name) {
  for (std::size_t i = 0; i < 12; ++i) {
    if (name == kArchQuadStateNames[i] || name == kArchQuadStateAliases[i]) return i;
  }
  return std::nullopt;
}

std::string ReachRequirement::text() const {
  const std::string x = kArchQuadStateNames[output];
  const std::string unit = std::string(" ") + kArchQuadStateUnits[output];
  std::string bounds;
  if (std::isfinite(above) && std::isfinite(below)) {
    bounds = x + " in (" + num(above) + ", " + num(below) + ")" + unit;
  } else if (std::isfinite(below)) {
    bounds = x + " < " + num(below) + unit;
  } else {
    bounds = x + " > " + num(above) + unit;
  }
  if (at_s) return bounds + " at " + num(*at_s) + " s";
  return bounds + " on [" + num(from_s) + ", " + (std::isfinite(to_s) ? num(to_s) : "end") + "] s";
}

std::vector<ReachRequirement> arch_quad_specification() {
  ReachRequirement ceiling, floor, goal;
  ceiling.name = "height-below-1.4";
  ceiling.below = 1.4;
  ceiling.to_s = 5.0;
  floor.name = "height-above-0.9-after-1s";
  floor.above = 0.9;
  floor.from_s = 1.0;
  floor.to_s = 5.0;
  goal.name = "height-at-5s";
  goal.above = 0.98;
  goal.below = 1.02;
  goal.at_s = 5.0;
  for (ReachRequirement* q : {&ceiling, &floor, &goal}) q->output = kHeight;
  return {ceiling, floor, goal};
}

void ArchQuadReachOptions::validate() const {
  require(delta > 0.0 && delta <= 2.0, "reach.delta", delta, "in (0, 2]");
  flowpipe.validate();
  // Memory: every flowpipe step and the simulations' band per step are kept (about 1 kB per
  // step), so the step is bounded below; the pieces are bounded so that the leaves' list
  // stays small.
  require(flowpipe.step_s >= kMinStepS && flowpipe.step_s <= kMaxStepS, "flowpipe.step_s",
          flowpipe.step_s, "in [0.001, 0.1]");
  require(max_pieces >= 1 && max_pieces <= kMaxPieces, "reach.max_pieces", max_pieces,
          "in [1, 65536]");
  require(max_depth >= 0 && max_depth <= 60, "reach.max_depth", max_depth, "in [0, 60]");
  require(simulations >= 0 && simulations <= 1000000, "reach.simulations", simulations,
          "in [0, 1000000]");
  require(simulation_step_s >= kMinSimulationStepS && simulation_step_s <= flowpipe.step_s,
          "reach.simulation_step_s", simulation_step_s, "in [1e-6, flowpipe step]");
  require(threads >= 0 && threads <= 1024, "reach.threads", threads, "in [0, 1024]");
  require(!requirements.empty() && requirements.size() <= 1000, "reach.requirements",
          requirements.size(), "between 1 and 1000 requirements");
  const double horizon = flowpipe.horizon_s;
  for (std::size_t r = 0; r < requirements.size(); ++r) {
    const ReachRequirement& q = requirements[r];
    const std::string key = "requirement[" + std::to_string(r) + "]";
    require(q.output < 12, key + ".output", q.output, "a state x1..x12");
    require(std::isfinite(q.above) || std::isfinite(q.below), key + ".above", q.above,
            "finite, or `below` finite (a requirement needs a bound)");
    require(!(std::isnan(q.above) || std::isnan(q.below)) && q.above < q.below, key + ".above",
            q.above, "below `below` (" + format_number(q.below) + ")");
    if (q.at_s) {
      const double at = *q.at_s;
      const double steps_to = at / flowpipe.step_s;
      require(at > 0.0 && at <= horizon * (1.0 + kSameInstant) &&
                  std::fabs(steps_to - std::round(steps_to)) <= kSameInstant * steps_to + 1e-9,
              key + ".at_s", at,
              "in (0, " + format_number(horizon) + "] and a multiple of the step " +
                  format_number(flowpipe.step_s) + " s (the end of a flowpipe step)");
    } else {
      require(q.from_s >= 0.0 && q.from_s < horizon, key + ".from_s", q.from_s,
              "in [0, " + format_number(horizon) + ")");
      require(q.to_s > q.from_s, key + ".to_s", q.to_s,
              "above from_s (" + format_number(q.from_s) + ")");
    }
  }
}

ArchQuadReachResult reach_arch_quad(const ArchQuadReachOptions& o) {
  o.validate();
  const auto start = std::chrono::steady_clock::now();
  const ArchQuadField field{o.params};
  const auto& reqs = o.requirements;
  const std::size_t nreq = reqs.size();
  ArchQuadReachResult r;
  const long steps = static_cast<long>(std::ceil(o.flowpipe.horizon_s / o.flowpipe.step_s - 1e-9));
  const std::size_t nsteps = static_cast<std::size_t>(steps);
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
  // Each chunk reduces its simulations' range into its own band (results do not depend on the
  // thread count).
  State inf_state, minus_inf_state;
  inf_state.fill(kInf);
  minus_inf_state.fill(-kInf);
  std::vector<SimulatedBand> bands(kSimulationChunks);
  for (auto& b : bands) {
    b.lo.assign(nsteps, inf_state);
    b.hi.assign(nsteps, minus_inf_state);
    b.final_lo = inf_state;
    b.final_hi = minus_inf_state;
  }
  parallel_for(
      kSimulationChunks,
      [&](long c) {
        for (std::size_t i = static_cast<std::size_t>(c); i < starts.size();
             i += kSimulationChunks) {
          if (interrupt_requested()) return;
          sims[i] = simulate(field, starts[i], o, steps, bands[static_cast<std::size_t>(c)]);
        }
      },
      par);
  if (interrupt_requested()) {
    r.undecided_because = "interrupted";
    return r;
  }
  r.sim_lo.assign(nsteps, inf_state);
  r.sim_hi.assign(nsteps, minus_inf_state);
  r.sim_final_lo = inf_state;
  r.sim_final_hi = minus_inf_state;
  for (const auto& b : bands) {
    for (std::size_t k = 0; k < nsteps; ++k) {
      for (int i = 0; i < 12; ++i) {
        r.sim_lo[k][i] = std::min(r.sim_lo[k][i], b.lo[k][i]);
        r.sim_hi[k][i] = std::max(r.sim_hi[k][i], b.hi[k][i]);
      }
    }
    for (int i = 0; i < 12; ++i) {
      r.sim_final_lo[i] = std::min(r.sim_final_lo[i], b.final_lo[i]);
      r.sim_final_hi[i] = std::max(r.sim_final_hi[i], b.final_hi[i]);
    }
  }
  r.requirements.resize(nreq);
  for (std::size_t q = 0; q < nreq; ++q) {
    auto& req = r.requirements[q];
    req.name = reqs[q].name;
    req.text = reqs[q].text();
    req.simulated_margin = kInf;
    for (std::size_t i = 0; i < sims.size(); ++i) {
      if (sims[i].margins[q] < req.simulated_margin) {
        req.simulated_margin = sims[i].margins[q];
        req.witness_x0 = starts[i];
        req.witness_time_s = sims[i].when[q];
      }
    }
  }
  // A requirement a simulation violates needs no enclosure; its witness is then validated by
  // the flowpipe from that one initial state.
  std::vector<bool> falsified(nreq, false);
  for (std::size_t q = 0; q < nreq; ++q) {
    auto& req = r.requirements[q];
    falsified[q] = req.simulated_margin < 0.0;
    if (!falsified[q]) continue;
    std::array<Interval, 12> point;
    for (int i = 0; i < 12; ++i) point[i] = Interval(req.witness_x0[i]);
    const Flowpipe<12> fp =
        compute_flowpipe<12, kOrder>(field, Zonotope<12>::of_box(point), o.flowpipe);
    const ReachRequirement& spec = reqs[q];
    for (const auto& s : fp.steps) {
      const bool judged = spec.at_s
                              ? std::fabs(s.t1 - *spec.at_s) <= kSameInstant * o.flowpipe.step_s
                              : s.t1 >= spec.from_s && s.t1 <= spec.to_s;
      if (!judged) continue;
      const Interval& x = s.at_end[spec.output];
      if (x.lo() >= spec.below || x.hi() <= spec.above) {
        req.witness_validated = true;
        req.witness_validated_time_s = s.t1;
        break;
      }
    }
  }

  // Flowpipes of pieces, bisected where a requirement not yet falsified is undecided.
  std::array<Interval, 6> whole;
  for (auto& b : whole) b = Interval(-o.delta, o.delta);
  std::vector<ArchQuadPiece> todo{ArchQuadPiece{whole, 0, false, "", {}}};
  r.t0_s.resize(nsteps);
  r.t1_s.resize(nsteps);
  for (std::size_t k = 0; k < nsteps; ++k) {
    r.t0_s[k] = static_cast<double>(k) * o.flowpipe.step_s;
    r.t1_s[k] = static_cast<double>(k + 1) * o.flowpipe.step_s;
  }
  std::vector<bool> band_started(nsteps, false);
  bool final_started = false;
  r.states_over_step.assign(nsteps, std::array<Interval, 12>{});
  long total = 1;
  bool stopped = false;
  while (!todo.empty() && !stopped) {
    // A round's pieces are computed kPiecesPerBatch at a time: memory grows with the batch
    // (a flowpipe keeps every step), not with the number of pieces.
    std::vector<ArchQuadPiece> next;
    for (std::size_t first = 0; first < todo.size() && !stopped; first += kPiecesPerBatch) {
      const std::size_t count = std::min(kPiecesPerBatch, todo.size() - first);
      std::vector<Flowpipe<12>> fps(count);
      const long done = parallel_for(
          static_cast<long>(count),
          [&](long i) {
            fps[i] = compute_flowpipe<12, kOrder>(
                field, Zonotope<12>::of_box(full_box(todo[first + i].box)), o.flowpipe);
          },
          par);
      if (done < static_cast<long>(count) || interrupt_requested()) {
        stopped = true;
        r.undecided_because = "interrupted";
        break;
      }
      for (std::size_t in_batch = 0; in_batch < count; ++in_batch) {
        const std::size_t i = first + in_batch;
        ArchQuadPiece piece = todo[i];
        const Flowpipe<12>& fp = fps[in_batch];
        piece.complete = fp.complete;
        piece.stopped_because = fp.stopped_because;
        piece.margins = flowpipe_margins(fp, reqs, o.flowpipe.step_s);
        // The output of the first requirement this piece leaves undecided, if any.
        std::optional<std::size_t> open_output;
        for (std::size_t q = 0; q < nreq && !open_output; ++q) {
          if (!falsified[q] && !(piece.margins[q] > 0.0)) open_output = reqs[q].output;
        }
        if (open_output && piece.depth < o.max_depth && total + 1 <= o.max_pieces) {
          // Bisect the initial coordinate that output is most sensitive to.
          std::size_t dim = 0;
          double best = -1.0;
          for (std::size_t j = 0; j < fp.initial_generator_reach.size() && j < 6; ++j) {
            if (fp.initial_generator_reach[j][*open_output] > best) {
              best = fp.initial_generator_reach[j][*open_output];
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
        for (std::size_t k = 0; k < nsteps; ++k) {
          std::array<Interval, 12> b;
          if (k < fp.steps.size()) {
            b = fp.steps[k].over_step;
          } else {
            b.fill(Interval(-kInf, kInf));  // unknown past the stop
          }
          for (int q = 0; q < 12; ++q) {
            r.states_over_step[k][q] =
                band_started[k] ? hull(r.states_over_step[k][q], b[q]) : b[q];
          }
          band_started[k] = true;
        }
        std::array<Interval, 12> fin;
        if (fp.complete) {
          fin = fp.steps.back().at_end;
        } else {
          fin.fill(Interval(-kInf, kInf));
        }
        for (int q = 0; q < 12; ++q) {
          r.final_states[q] = final_started ? hull(r.final_states[q], fin[q]) : fin[q];
        }
        final_started = true;
        r.pieces.push_back(piece);
      }
    }
    todo = std::move(next);
  }

  // Verdicts per requirement.
  bool all_certified = !stopped;
  bool any_falsified = false;
  for (std::size_t q = 0; q < nreq; ++q) {
    auto& req = r.requirements[q];
    if (falsified[q]) {
      req.verdict = Verdict::kFalsified;
      req.margin = req.simulated_margin;
      any_falsified = true;
      all_certified = false;
      continue;
    }
    double m = kInf;
    for (const auto& p : r.pieces) m = std::min(m, p.margins[q]);
    req.margin = m;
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
        why = "the enclosures do not separate " + std::string(kArchQuadStateNames[reqs[q].output]) +
              " from its bound (slack " + format_number(m) + ") with " +
              std::to_string(r.pieces.size()) + " pieces (max_pieces " +
              std::to_string(o.max_pieces) + ", max_depth " + std::to_string(o.max_depth) + ")";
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
