// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The sampled inner loop of one attitude axis (loops/inner_loop.h) as a discrete map of its
/// errors, x[k+1] = F(x[k], p[k]), with x = (ζ, e1, e2) = (v - z1, z1 - x1, z2 - f) and the
/// sample's inputs p = (f[k], Δv, Δf, ΔI):
///   f[k]  the total disturbance at t_k [rad/s²] (enters only when b ≠ b0);
///   Δv    v[k+1] - v[k], the change of the rate reference over the sample [rad/s];
///   Δf    f[k+1] - f[k] = ∫_0^T ω(s) ds [rad/s²];
///   ΔI    ∫_{t_k}^{t_k+T} f - T·f[k] = ∫_0^T (T - s)·ω(s) ds [rad/s].
/// F is evaluated by running the one stepper (qc::InnerLoopStepperOf::advance: the NLSEF (20),
/// the forward-Euler ESO (16)-(17) and the exact plant step (14)) from the physical state
/// that has these errors, and reading the errors back: no equation of the loop is retyped here.
///
/// The loop sees (v, z1, x1) only through their differences v - z1 and z1 - x1, so F is the
/// same from every physical state with the given errors (tests/loops/inner_loop_error_map_test.cc
/// checks it on doubles). The state is built with z1 = 0, v[k] = ζ and x1 = -e1: then the
/// NLSEF's v - z1 and the ESO's z1 - x1 are ζ and e1 themselves, not differences of two
/// intervals that share a variable, and the branches of fal are decided on the tightest
/// enclosures. With b = b0 F does not depend on f[k] either (the torque cancels z2 in the
/// plant exactly as in the ESO); with b ≠ b0 it does, through (b/b0 - 1)·T·f[k] in e1.

#include <array>

#include "quadcert/control/attitude.h"
#include "quadcert/loops/inner_loop.h"

namespace qc {

/// The errors (ζ, e1, e2) of a sample: ζ = v - z1 [rad/s], e1 = z1 - x1 [rad/s],
/// e2 = z2 - f [rad/s²].
template <class S>
using InnerLoopErrorsOf = std::array<S, 3>;

/// The inputs (f[k], Δv, Δf, ΔI) of one sample of the error map (see the file comment).
template <class S>
using InnerLoopErrorInputsOf = std::array<S, 4>;

/// Index names of the error map's state and inputs.
enum InnerLoopErrorIndex { kZeta = 0, kE1 = 1, kE2 = 2 };
enum InnerLoopInputIndex { kInputF = 0, kInputDeltaV = 1, kInputDeltaF = 2, kInputDeltaI = 3 };

/// One sample of the error map on scalar `S`, in the loop's two halves: torque() is the
/// command (20) from the state with errors x, finish(u) the observer and plant update with
/// torque u and the errors that result. inner_loop_error_map applies the loop's own command;
/// the invariant-set certifier re-seeds the torque as a variable of its interval jet, so that
/// the torque's derivative, which enters both the observer and the plant, cancels exactly
/// in e1 = z1 - x1 (the chain rule is then applied once, outside).
template <class S>
class InnerLoopErrorStepOf {
 public:
  InnerLoopErrorStepOf(const AdrcAxisParamsOf<S>& params, const S& b_true, const S& sample_period_s,
                       const InnerLoopErrorsOf<S>& x, const InnerLoopErrorInputsOf<S>& p)
      : loop_(params, b_true, sample_period_s), v_k_(x[kZeta]), p_(p) {
    const S z1(0.0);  // the errors fix only differences (file comment)
    const S x1 = -x[kE1];
    const S z2 = x[kE2] + p[kInputF];
    loop_.reset({x1, z1, z2});
    forcing_.f = p[kInputF];
    forcing_.f_integral = sample_period_s * p[kInputF] + p[kInputDeltaI];
  }
  /// u[k] of (20).
  S torque() const { return loop_.command(v_k_).torque_Nm; }
  /// The errors at k + 1 after the update with torque u (call once).
  InnerLoopErrorsOf<S> finish(const S& torque_Nm) {
    loop_.apply(torque_Nm, forcing_);
    const InnerLoopStateOf<S> next = loop_.state();
    const S v_next = v_k_ + p_[kInputDeltaV];
    const S f_next = p_[kInputF] + p_[kInputDeltaF];
    return {S(v_next - next.z1), S(next.z1 - next.x1), S(next.z2 - f_next)};
  }

 private:
  InnerLoopStepperOf<S> loop_;
  S v_k_;
  InnerLoopErrorInputsOf<S> p_;
  InnerLoopForcingOf<S> forcing_;
};

/// One sample of the error map on scalar `S` with gains, b and T on the same scalar.
template <class S>
InnerLoopErrorsOf<S> inner_loop_error_map(const AdrcAxisParamsOf<S>& params, const S& b_true,
                                          const S& sample_period_s, const InnerLoopErrorsOf<S>& x,
                                          const InnerLoopErrorInputsOf<S>& p) {
  InnerLoopErrorStepOf<S> step(params, b_true, sample_period_s, x, p);
  return step.finish(step.torque());
}

}  // namespace qc
