// SPDX-License-Identifier: MIT
#include "quadcert/falsify/worst_case_omega.h"

#include "quadcert/core/error.h"

namespace qc {

FalsifyProblem worst_case_omega_problem(const ClosedLoopSetup& s, const LyapunovCheckOptions& o,
                                        int axis, FalsifyObjective objective) {
  require(objective == FalsifyObjective::kM1 || objective == FalsifyObjective::kZetaPeak,
          "worst-case objective", to_string(objective), "m1 or zeta-peak");
  FalsifyProblem p;
  p.system = FalsifySystem::kInnerLoop;
  p.axis = axis;
  p.objective = objective;
  p.inner.params = s.adrc[std::size_t(axis)];
  p.inner.b_true = p.inner.params.eso.b0;
  p.inner.sample_period_s = s.sample_period_s;
  p.inner.horizon_s = o.inner_horizon_s;
  p.inner.settle_s = o.inner_settle_s;
  p.inner.v_amplitude = o.boxes.inner_v_amplitude.hi;
  p.inner.v_frequency_hz = o.boxes.inner_v_frequency.hi;
  p.inner.zeta0 = o.zeta0;
  p.disturbance.kind = DisturbanceClassKind::kSinusoids;
  p.disturbance.sinusoids = o.omega_components;
  p.disturbance.bound = o.boxes.inner_omega_amplitude.hi;
  p.disturbance.frequency_lo_hz = o.boxes.inner_omega_frequency.lo;
  p.disturbance.frequency_hi_hz = o.boxes.inner_omega_frequency.hi;
  p.validate();
  return p;
}

InnerLoopRun worst_case_inner_run(const FalsifyProblem& pr, const std::vector<double>& p,
                                  long trajectory) {
  require(pr.disturbance.kind == DisturbanceClassKind::kSinusoids, "class",
          to_string(pr.disturbance.kind), "sinusoids");
  const Disturbance d(pr.disturbance, p);  // validates p against the box
  const std::vector<double>& q = d.parameters();
  InnerLoopRun r;
  r.axis = pr.axis;
  r.params = pr.inner.params;
  r.b_true = pr.inner.b_true;
  r.sample_period_s = pr.inner.sample_period_s;
  r.horizon_s = pr.inner.horizon_s;
  r.settle_s = pr.inner.settle_s;
  r.x1_0 = 0.0;
  r.disturbance.f0 = pr.inner.f0;
  for (std::size_t j = 0; j + 2 < q.size(); j += 3) {  // (A_j, F_j, φ_j)
    r.disturbance.amplitude.push_back(q[j]);
    r.disturbance.frequency_hz.push_back(q[j + 1]);
    r.disturbance.phase_rad.push_back(q[j + 2]);
  }
  r.v_amplitude = pr.inner.v_amplitude;
  r.v_frequency_hz = pr.inner.v_frequency_hz;
  r.v_phase_rad = 0.0;
  r.zeta0_target = pr.inner.zeta0;
  r.trajectory = trajectory;
  return r;
}

std::vector<MethodResult> find_worst_case_omegas(const ClosedLoopSetup& s,
                                                 LyapunovCheckOptions& o) {
  o.worst_case_runs.clear();
  std::vector<MethodResult> results;
  if (!o.worst_case.enabled) return results;
  const FalsifyMethod m = parse_falsify_method(o.worst_case.method);
  SearchOptions so;
  so.budget = o.worst_case.budget;
  so.seed = o.seed;
  so.threads = o.threads;
  so.validate();
  long next = 6 * o.samples + o.closed_loop_samples;
  for (int axis = 0; axis < 3; ++axis) {
    for (FalsifyObjective obj : {FalsifyObjective::kM1, FalsifyObjective::kZetaPeak}) {
      const FalsifyProblem pr = worst_case_omega_problem(s, o, axis, obj);
      if (!method_applies(m, pr)) throw InvalidInput(method_unsupported_reason(m, pr));
      MethodResult r = run_method(pr, m, so);
      if (r.produced_value) {
        o.worst_case_runs.push_back({to_string(obj), r.best_value, r.optimizer_status,
                                     r.evaluations,
                                     worst_case_inner_run(pr, r.best_parameters, next++)});
      }
      results.push_back(std::move(r));
    }
  }
  return results;
}

}  // namespace qc
