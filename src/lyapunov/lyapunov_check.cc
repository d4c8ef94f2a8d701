// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/lyapunov_check.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/parallel.h"
#include "quadcert/invariant/inner_loop_invariant.h"
#include "quadcert/loops/inner_loop_lyapunov.h"
#include "quadcert/lyapunov/closed_loop_run.h"
#include "quadcert/lyapunov/error_system_block.h"
#include "quadcert/model/plant.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

namespace {
constexpr const char* kPositionAxis[3] = {"x", "y", "z"};
}  // namespace

VerdictCounts LyapunovCheckResult::counts() const {
  VerdictCounts c;
  for (const auto& e : claims) c.add(e.verdict);
  return c;
}

void attach_replay_commands(LyapunovCheckResult& result, const LyapunovInvocation& invocation,
                            const LyapunovCheckOptions& options) {
  for (auto& c : result.claims) {
    if (c.counterexample && c.counterexample->trajectory) {
      c.counterexample->replay =
          lyapunov_replay_command(invocation, options, *c.counterexample->trajectory);
    }
  }
}

LyapunovCheckResult run_lyapunov_check(const ClosedLoopSetup& scenario,
                                       const LyapunovCheckOptions& o) {
  o.validate();
  scenario.validate();
  const auto start = std::chrono::steady_clock::now();
  const bool ideal = o.selection != TrajectorySelection::kClosedLoop;
  const bool closed = o.selection != TrajectorySelection::kIdeal;
  const long n = o.samples;

  // Error-system jobs are blocks of kErrorSystemLanes trajectories of one axis, integrated in
  // lockstep (the block layout depends only on the index, never on the thread count).
  std::vector<long> jobs;
  if (ideal) {
    for (int a = 0; a < 3; ++a) {
      for (long j = 0; j < n; j += kErrorSystemLanes) jobs.push_back(a * n + j);
    }
    for (long i = 3 * n; i < 6 * n; ++i) jobs.push_back(i);
  }
  if (closed)
    for (long i = 0; i < o.closed_loop_samples; ++i) jobs.push_back(6 * n + i);

  std::vector<ErrorSystemStats> err(std::size_t(ideal ? 3 * n : 0));
  std::vector<InnerLoopStats> inner(std::size_t(ideal ? 3 * n : 0));
  std::vector<ClosedLoopRun> cl(std::size_t(closed ? o.closed_loop_samples : 0));
  std::vector<std::vector<std::array<double, 3>>> heat(std::size_t(ideal ? n : 0));

  ParallelOptions po;
  po.threads = o.threads;
  po.stop_requested = [] { return interrupt_requested(); };
  if (o.progress) po.progress = o.progress;
  const int threads = parallel_thread_count(long(jobs.size()), po);
  // Closed-loop runs are the longest jobs: start them first so that they do not end last.
  std::vector<long> order;
  for (long idx : jobs)
    if (idx >= 6 * n) order.push_back(idx);
  for (long idx : jobs)
    if (idx < 6 * n) order.push_back(idx);
  const auto job = [&](long q) {
    const long idx = order[std::size_t(q)];
    const TrajectoryRef ref = locate_trajectory(o, idx);
    if (ref.kind == TrajectoryRef::kErrorSystem) {
      const V1Candidate cand{scenario.position.axis[ref.axis]};
      auto* pts = ref.axis == 0 ? &heat[std::size_t(ref.j)] : nullptr;
      if (ref.j + kErrorSystemLanes <= n) {
        ErrorSystemRun runs[kErrorSystemLanes];
        for (int i = 0; i < kErrorSystemLanes; ++i)
          runs[i] = error_system_run(scenario, o, ref.axis, ref.j + i);
        run_error_system_block(runs, cand, &err[std::size_t(idx)], pts, o.heat_map_stride);
      } else {
        for (long j = ref.j; j < n; ++j) {
          err[std::size_t(idx + j - ref.j)] =
              run_error_system(error_system_run(scenario, o, ref.axis, j), cand, nullptr,
                               pts != nullptr ? pts + (j - ref.j) : nullptr, o.heat_map_stride);
        }
      }
    } else if (ref.kind == TrajectoryRef::kInnerLoop) {
      inner[std::size_t(idx - 3 * n)] =
          run_inner_loop(inner_loop_run(scenario, o, ref.axis, ref.j));
    } else {
      cl[std::size_t(ref.j)] = run_closed_loop(scenario, o, ref.j);
    }
  };
  parallel_for(long(order.size()), job, po);
  throw_if_interrupted();  // the pool stopped handing out jobs: the result would be partial

  LyapunovCheckResult res;
  res.threads = threads;
  res.trajectories =
      (ideal ? 6 * n + long(o.worst_case_runs.size()) : 0) + (closed ? o.closed_loop_samples : 0);
  const double h = o.error_step_s > 0.0 ? o.error_step_s : scenario.sample_period_s;

  // Theorem 2 for the loop as it runs: one certificate per attitude axis under the boxes'
  // bounds (thm2.sampled-loop-bound), computed on the pool.
  std::array<InnerLoopInvariantOptions, 3> cert_options{};
  std::array<InnerLoopInvariantResult, 3> certs{};
  const bool exact_b0 = o.boxes.inner_b_scale.lo == 1.0 && o.boxes.inner_b_scale.hi == 1.0;
  if (ideal && o.certify_invariant) {
    const auto mag = [](const SampleRange& r) {
      return std::fmax(std::fabs(r.lo), std::fabs(r.hi));
    };
    for (int a = 0; a < 3; ++a) {
      InnerLoopInvariantOptions& co = cert_options[std::size_t(a)];
      co.params = scenario.adrc[a];
      co.b_true = co.params.eso.b0;
      co.sample_period_s = scenario.sample_period_s;
      co.omega_bound = double(o.omega_components) * mag(o.boxes.inner_omega_amplitude);
      co.v_dot_bound = mag(o.boxes.inner_v_amplitude) * 2.0 * kPi * mag(o.boxes.inner_v_frequency);
    }
    if (exact_b0) {
      ParallelOptions cpo;
      cpo.threads = threads;
      cpo.stop_requested = [] { return interrupt_requested(); };
      parallel_for(
          3,
          [&](long a) {
            certs[std::size_t(a)] = certify_inner_loop_invariant(cert_options[std::size_t(a)]);
          },
          cpo);
      throw_if_interrupted();
    }
  }

  if (ideal) {
    for (int a = 0; a < 3; ++a) {
      ErrorSystemStats st;
      for (long j = 0; j < n; ++j) st.merge(err[std::size_t(a * n + j)]);
      thm1_claims(res.claims, st, "ideal-error-system", kPositionAxis[a], n,
                  scenario.position.axis[a], h, o, false);
    }
    for (auto& hp : heat) res.heat_points.insert(res.heat_points.end(), hp.begin(), hp.end());
    for (int a = 0; a < 3; ++a) {
      InnerReduce r;
      double bmis = 0.0;
      for (long j = 0; j < n; ++j) {
        const InnerLoopStats& s = inner[std::size_t(a * n + j)];
        r.add(s);
        const InnerLoopRun run = inner_loop_run(scenario, o, a, j);
        r.add_omega_bound(s.omega_max,
                          run.disturbance.bound() +
                              omega_difference_allowance(run.disturbance, run.sample_period_s),
                          run.trajectory);
        bmis = std::fmax(bmis, std::abs(run.b_true / run.params.eso.b0 - 1.0));
      }
      // The worst-case search's trajectories of this axis join the sampled ones; M1 of each
      // kind is reported beside the other.
      const double m1_sampled = r.m1;
      InnerReduce search;
      for (const WorstCaseOmegaRun& w : o.worst_case_runs) {
        if (w.run.axis != a) continue;
        const InnerLoopStats s = run_inner_loop(w.run);
        const double bound = w.run.disturbance.bound() +
                             omega_difference_allowance(w.run.disturbance, w.run.sample_period_s);
        for (InnerReduce* into : {&r, &search}) {
          into->add(s);
          into->add_omega_bound(s.omega_max, bound, w.run.trajectory);
        }
        bmis = std::fmax(bmis, std::abs(w.run.b_true / w.run.params.eso.b0 - 1.0));
      }
      const WorstCaseSummary wcs{m1_sampled, &search};
      thm2_claims(res.claims, r, "ideal-inner-loop", axis_name(a), scenario.adrc[a], o,
                  o.inner_settle_s, search.trajectories > 0 ? &wcs : nullptr);
      if (o.certify_invariant) {
        ClaimEntry c =
            sampled_loop_bound_claim(certs[std::size_t(a)], cert_options[std::size_t(a)], r,
                                     axis_name(a), search.trajectories > 0 ? &wcs : nullptr);
        if (!exact_b0) {
          c.verdict = Verdict::kNotJudged;
          c.reason = "the inner_b_scale box is not {1}: the certificate is for b = b0 only";
        }
        res.claims.push_back(std::move(c));
      }
      res.claims.push_back(bounded_omega_claim(r, "ideal-inner-loop", axis_name(a), true));
      res.claims.push_back(exact_b0_ideal_claim(axis_name(a), n, bmis));
    }
  }
  if (closed) {
    const long C = o.closed_loop_samples;
    // Divergence first: a run that diverged invalidates its claims.
    res.claims.push_back(no_divergence_claim(cl, 6 * n, o.closed_horizon_s));
    const std::string controller = to_string(scenario.controller);
    for (int a = 0; a < 3; ++a) {
      ErrorSystemStats st;
      for (long j = 0; j < C; ++j) st.merge(cl[std::size_t(j)].v1[a]);
      thm1_claims(res.claims, st, "closed-loop", kPositionAxis[a], C, scenario.position.axis[a],
                  scenario.sample_period_s, o, true);
      res.claims.push_back(ideal_attitude_claim(cl, a, scenario.position.axis[a], o, controller));
    }
    if (scenario.controller == AttitudeControllerKind::kAdrc) {
      const VehicleParams plant = true_vehicle(scenario);
      for (int a = 0; a < 3; ++a) {
        InnerReduce r;
        for (long j = 0; j < C; ++j) r.add(cl[std::size_t(j)].inner[a]);
        thm2_claims(res.claims, r, "closed-loop", axis_name(a), scenario.adrc[a], o,
                    o.closed_settle_s);
        res.claims.push_back(bounded_omega_claim(r, "closed-loop", axis_name(a), false));
        res.claims.push_back(exact_b0_closed_claim(axis_name(a), C, scenario.adrc[a].eso.b0,
                                                   plant.inertia_kg_m2[a]));
      }
    }
  }
  // The ESO condition is a statement about the gains (one entry per axis).
  for (int a = 0; a < 3; ++a)
    res.claims.push_back(eso_condition_claim(axis_name(a), scenario.adrc[a].eso));
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

// ---------------------------------------------------------------------------------------------
// Replay

/// Significant digits of the replay CSV: two more than trajectory.csv's 10, because a reader
/// differences neighbouring samples of V (one step apart) to check the V' columns.
constexpr int kReplayCsvSignificantDigits = 12;

std::string replay_trajectory_csv(const ClosedLoopSetup& scenario, const LyapunovCheckOptions& o,
                                  long index) {
  o.validate();
  const TrajectoryRef ref = locate_trajectory(o, index);
  std::ostringstream os;
  // Every number through the one formatter (core/format.h), as "%.12g" (what this file wrote
  // with a stream's precision(12) before), NaN as "nan".
  const auto n = [](double v) { return format_significant(v, kReplayCsvSignificantDigits, "nan"); };
  if (ref.kind == TrajectoryRef::kErrorSystem) {
    const ErrorSystemRun run = error_system_run(scenario, o, ref.axis, ref.j);
    std::vector<ErrorSeriesRow> rows;
    run_error_system(run, V1Candidate{run.gains}, &rows);
    os << "t_s,x_tilde1_m,x_tilde2_m_s,V1,V1dot_along,V1dot_closed_form,V1dot_differenced\n";
    for (const auto& r : rows) {
      os << n(r.t_s) << ',' << n(r.e1) << ',' << n(r.e2) << ',' << n(r.v) << ',' << n(r.dot_along)
         << ',' << n(r.closed) << ',' << n(r.differenced) << '\n';
    }
  } else if (ref.kind == TrajectoryRef::kInnerLoop || ref.kind == TrajectoryRef::kWorstCase) {
    std::vector<InnerSeriesRow> rows;
    run_inner_loop(ref.kind == TrajectoryRef::kInnerLoop
                       ? inner_loop_run(scenario, o, ref.axis, ref.j)
                       : o.worst_case_runs[std::size_t(ref.j)].run,
                   &rows);
    os << "t_s,v_rad_s,v_dot_rad_s2,x1_rad_s,z1,z2,f_rad_s2,zeta_rad_s,e1,e2,V3,V3dot_closed_form,"
          "V3dot_differenced\n";
    for (const auto& r : rows) {
      os << n(r.t_s) << ',' << n(r.v) << ',' << n(r.v_dot) << ',' << n(r.x1) << ',' << n(r.z1)
         << ',' << n(r.z2) << ',' << n(r.f) << ',' << n(r.zeta) << ',' << n(r.e1) << ',' << n(r.e2)
         << ',' << n(r.v3) << ',' << n(r.v3_dot_closed) << ',' << n(r.v3_dot_differenced) << '\n';
    }
  } else {
    ClosedLoopSeries ser;
    run_closed_loop(scenario, o, ref.j, &ser);
    os << "t_s";
    for (int a = 0; a < 3; ++a) {
      const std::string p = kPositionAxis[a];
      os << ',' << p << "_tilde1," << p << "_tilde2," << p << "_V1," << p << "_V1dot_actual," << p
         << "_V1dot_closed_form," << p << "_V1dot_differenced";
    }
    for (int a = 0; a < 3; ++a) {
      const std::string p = axis_name(a);
      os << ',' << p << "_zeta," << p << "_e1," << p << "_e2," << p << "_V3," << p
         << "_V3dot_closed_form," << p << "_V3dot_differenced";
    }
    os << '\n';
    for (std::size_t k = 0; k < ser.pos[0].size(); ++k) {
      os << n(ser.pos[0][k].t);
      for (int a = 0; a < 3; ++a) {
        os << ',' << n(ser.pos[a][k].e1) << ',' << n(ser.pos[a][k].e2) << ',' << n(ser.v1[a][k][0])
           << ',' << n(ser.v1[a][k][1]) << ',' << n(ser.v1[a][k][2]) << ',' << n(ser.v1_diff[a][k]);
      }
      for (int a = 0; a < 3; ++a) {
        const auto& r = ser.att[a][k];
        os << ',' << n(r.zeta) << ',' << n(r.e1) << ',' << n(r.e2) << ',' << n(r.v3) << ','
           << n(r.v3_dot_closed) << ',' << n(r.v3_dot_differenced);
      }
      os << '\n';
    }
  }
  return os.str();
}

}  // namespace qc
