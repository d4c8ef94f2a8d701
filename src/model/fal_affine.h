// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// fal (model/fal.h) on qc::AffineForm, for the closed loop's sample map on affine forms
/// (reach/sampled_loop.h): the mean-value linearisation of core/affine_form.h with fal at the
/// centre by the interval overload and the slope range of model/fal_jet.h (fal is Lipschitz
/// for δ > 0, so the almost-everywhere derivative serves, as there). Include this header
/// wherever a templated equation is instantiated on AffineForm (argument-dependent lookup finds
/// these overloads).

#include "quadcert/core/affine_form.h"
#include "quadcert/core/error.h"
#include "quadcert/core/interval.h"
#include "quadcert/model/fal.h"
#include "quadcert/model/fal_jet.h"

namespace qc {

/// fal(e, α, δ) on an affine form e, δ a point.
inline AffineForm fal(const AffineForm& e, double alpha, double delta) {
  const Interval d(delta);
  if (e.is_point()) return AffineForm(fal(Interval(e.centre()), alpha, d));
  return e.apply(fal(Interval(e.centre()), alpha, d), fal_slope_range(e.range(), alpha, d));
}

/// fal with δ given as a form: δ must be a point (gains are constants of the form).
inline AffineForm fal(const AffineForm& e, double alpha, const AffineForm& delta) {
  if (!delta.is_point()) {
    throw InvalidInput("fal on an AffineForm: the breakpoint delta must be a constant");
  }
  return fal(e, alpha, delta.centre());
}

}  // namespace qc
