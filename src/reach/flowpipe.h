// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Validated flowpipes of an autonomous ODE x' = f(x) in R^N from a zonotope of initial
/// states (issue 18): for every initial state of the set, the true solution lies, at every
/// step's end, in the step's zonotope and, over the step, in its box. No sampled value enters.
///
/// Method: a Taylor method in the mean-value (Lohner) form with the set carried as a zonotope,
/// after Kühn ("Rigorously computed orbits of dynamical systems without the wrapping effect",
/// Computing 61, 1998) and the C¹ Lohner algorithm of CAPD (Zgliczyński, "C¹ Lohner
/// algorithm", FoCM 2, 2002). Chosen over Taylor models (Flow*, TaylorModels.jl) because the
/// mean-value form needs only the project's interval jets and a series type, and over
/// CORA's conservative linearisation because its remainder is a plain Taylor remainder that a
/// test can check. One step of length h from the zonotope Z = c + G·[-1, 1]^m with hull X:
///  1. A priori enclosure: a box B with X + [0, h]·f(B) ⊆ B (Picard–Lindelöf: every solution
///     from X exists on [0, h] and stays in B), and a box of matrices W with
///     I + [0, h]·Df(B)·W ⊆ W (the same for the variational equation V' = Df(x)·V, V(0) = I).
///  2. Taylor coefficients by automatic differentiation (reach/taylor_series.h), the series
///     evaluated on interval jets: x_[j](X) with their x0-derivatives V_[j](X) for j <= P,
///     x̂_[j] at the centre c, and the remainder coefficient x_[P+1](B) with its derivative.
///  3. φ(h, c) ∈ Φ = Σ_j x̂_[j] h^j + h^(P+1)·x_[P+1](B) and, over X,
///     Dφ(h, ·) ∈ D = Σ_j V_[j](X) h^j + h^(P+1)·Dx_[P+1](B)·W (componentwise Lagrange
///     remainders of t ↦ V(t)).
///  4. Mean value form: φ(h, c + G r) ∈ Φ + D·G·r. With M = mid D: the new centre mid Φ, the
///     generators fl(M·G), and one new axis-aligned generator per coordinate bounding
///     rad Φ + the rounding of M·G + rad(D)·|G|·1.
///  5. Order reduction (Girard, HSCC 2005): beyond max_generators the generators with the
///     smallest ‖g‖₁ - ‖g‖∞ are replaced by their box; the initial set's own generators are
///     never reduced (splitting reads them).
/// The box over the step is B ∩ (Σ_j x_[j](X)·[0, h]^j + [0, h]^(P+1)·x_[P+1](B)).
///
/// f is a functor with `template <class S> std::array<S, N> operator()(const std::array<S, N>&)
/// const`, instantiated here on qc::Interval, qc::IntervalJet<N> and TaylorSeries of both:
/// the system is written once.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/interval.h"
#include "quadcert/core/interval_jet.h"
#include "quadcert/reach/taylor_series.h"

namespace qc {

/// How a flowpipe is computed.
struct FlowpipeOptions {
  double step_s = 0.01;            ///< h [s]
  double horizon_s = 5.0;          ///< from t = 0 to this [s]
  int max_generators = 60;         ///< zonotope order limit (generators; Girard reduction beyond)
  int apriori_attempts = 30;       ///< Picard inflations tried for B and W before giving up
  double apriori_inflation = 0.5;  ///< each attempt widens the guess by this share (+ 1e-12)
  /// Plain Picard iterations B <- hull(B, X + [0, h]·f(B)) before the inflated attempts: from a
  /// thin set whose derivatives chain (torque -> rate -> angle -> velocity -> position) each
  /// iteration fills one link, where an inflated attempt would double every coordinate.
  int apriori_plain_iterations = 0;
  /// The flowpipe stops (incomplete) when some coordinate's box is wider than this.
  double max_width = 1e6;
  /// Throws InvalidInput naming the key and the allowed range.
  void validate() const {
    const auto bad = [](const std::string& key, double v, const std::string& range) {
      throw InvalidInput("flowpipe." + key + " = " + std::to_string(v) + ": must be " + range);
    };
    if (!(step_s > 0.0 && step_s <= 1.0)) bad("step_s", step_s, "in (0, 1]");
    if (!(horizon_s > 0.0 && horizon_s / step_s <= 1e7))
      bad("horizon_s", horizon_s, "> 0 with at most 1e7 steps");
    if (!(max_generators >= 1 && max_generators <= 10000))
      bad("max_generators", max_generators, "in [1, 10000]");
    if (!(apriori_attempts >= 1 && apriori_attempts <= 1000))
      bad("apriori_attempts", apriori_attempts, "in [1, 1000]");
    if (!(apriori_inflation > 0.0 && apriori_inflation <= 10.0))
      bad("apriori_inflation", apriori_inflation, "in (0, 10]");
    if (!(apriori_plain_iterations >= 0 && apriori_plain_iterations <= 100))
      bad("apriori_plain_iterations", apriori_plain_iterations, "in [0, 100]");
    if (!(max_width > 0.0)) bad("max_width", max_width, "> 0");
  }
};

namespace flowpipe_detail {
/// The smallest r (rounded up) with x ⊆ [c - r, c + r]: the differences are rounded upward,
/// not to nearest, so that the zonotope with centre c covers x.
inline double radius_about(const Interval& x, double c) {
  return std::max((Interval(c) - Interval(x.lo())).hi(), (Interval(x.hi()) - Interval(c)).hi());
}
}  // namespace flowpipe_detail

/// Z = center + Σ_k generators[k]·r_k, r ∈ [-1, 1]^m.
template <std::size_t N>
struct Zonotope {
  std::array<double, N> center{};
  std::vector<std::array<double, N>> generators;
  /// The box hull, rounded outward.
  std::array<Interval, N> hull() const {
    std::array<Interval, N> h;
    for (std::size_t i = 0; i < N; ++i) {
      Interval r(0.0);
      for (const auto& g : generators) r += Interval(std::fabs(g[i]));
      h[i] = Interval(center[i]) + Interval(-r.hi(), r.hi());
    }
    return h;
  }
  /// A box as a zonotope (one generator per coordinate of non-zero width).
  static Zonotope of_box(const std::array<Interval, N>& box) {
    Zonotope z;
    for (std::size_t i = 0; i < N; ++i) {
      z.center[i] = box[i].mid();
      const double r = flowpipe_detail::radius_about(box[i], z.center[i]);
      if (r > 0.0) {
        std::array<double, N> g{};
        g[i] = r;
        z.generators.push_back(g);
      }
    }
    return z;
  }
};

/// One step [t0, t1]: the box of every solution over the step and the zonotope at t1.
template <std::size_t N>
struct FlowpipeStep {
  double t0 = 0.0, t1 = 0.0;
  std::array<Interval, N> over_step{};
  std::array<Interval, N> at_end{};  ///< hull of `end`
};

/// The flowpipe from t = 0: complete when it reached the horizon.
template <std::size_t N>
struct Flowpipe {
  std::vector<FlowpipeStep<N>> steps;
  bool complete = false;
  std::string stopped_because;  ///< why an incomplete flowpipe stopped
  Zonotope<N> final_set;        ///< at the last step's t1
  std::size_t max_generators_used = 0;
  /// Per generator j of the initial set and coordinate i: max over the steps of |g_j[i]| of
  /// its image (generator j stays the image of the initial generator j: reduction keeps it),
  /// the linearised sensitivity of coordinate i to that direction of the initial set.
  std::vector<std::array<double, N>> initial_generator_reach;
};

namespace flowpipe_detail {

template <std::size_t N>
using Box = std::array<Interval, N>;
template <std::size_t N>
using IMatrix = std::array<std::array<Interval, N>, N>;

template <std::size_t N>
bool inside(const Box<N>& a, const Box<N>& b) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!(a[i].lo() >= b[i].lo() && a[i].hi() <= b[i].hi())) return false;
  }
  return true;
}

template <std::size_t N>
Box<N> widen(const Box<N>& a, double share) {
  Box<N> r;
  for (std::size_t i = 0; i < N; ++i) {
    const double w = (Interval(a[i].width()) * Interval(share) + Interval(1e-12)).hi();
    r[i] = a[i] + Interval(-w, w);
  }
  return r;
}

/// Taylor coefficients x_[0..K] of the flow from x0 (any coefficient scalar S, f evaluated on
/// TaylorSeries<S, K>): x_[k] = (f(x))_[k-1] / k, each pass exact one order further.
template <std::size_t K, class S, std::size_t N, class F>
std::array<std::array<S, N>, K + 1> flow_coefficients(const F& f, const std::array<S, N>& x0) {
  using Series = TaylorSeries<S, K>;
  std::array<std::array<S, N>, K + 1> c{};
  c[0] = x0;
  for (std::size_t k = 1; k <= K; ++k) {
    std::array<Series, N> xs;
    for (std::size_t i = 0; i < N; ++i) {
      std::array<S, K + 1> ci{};
      for (std::size_t j = 0; j < k; ++j) ci[j] = c[j][i];
      xs[i] = Series::with_coefficients(ci, k);
    }
    const std::array<Series, N> ys = f(xs);
    for (std::size_t i = 0; i < N; ++i) c[k][i] = ys[i][k - 1] / S{static_cast<double>(k)};
  }
  return c;
}

/// Seeds a box as jets (derivative e_i in coordinate i).
template <std::size_t N>
std::array<IntervalJet<N>, N> seeded(const Box<N>& x) {
  std::array<IntervalJet<N>, N> j;
  for (std::size_t i = 0; i < N; ++i) j[i] = IntervalJet<N>::variable(x[i], i);
  return j;
}

}  // namespace flowpipe_detail

/// What one step needs besides the system: h, the powers h^j and [0, h]^j, j = 0..P+1, and
/// the bounds of an additive input.
template <std::size_t N, std::size_t P>
struct FlowStepConstants {
  double step_s = 0.0;
  Interval h, Ih;
  std::array<Interval, P + 2> hp, Ihp;
  /// ε: the flow is x' = f(x) + w(t) with |w_i(t)| <= ε_i for every t (a differential
  /// inclusion; w measurable, not necessarily continuous). All zero: the autonomous flow.
  std::array<double, N> input_bound{};
  bool has_input = false;
  static FlowStepConstants make(double step_s, const std::array<double, N>& input_bound = {}) {
    FlowStepConstants c;
    c.step_s = step_s;
    c.h = Interval(step_s);
    c.Ih = Interval(0.0, step_s);
    c.hp[0] = Interval(1.0);
    c.Ihp[0] = Interval(1.0);
    for (std::size_t j = 1; j < P + 2; ++j) {
      c.hp[j] = c.hp[j - 1] * c.h;
      c.Ihp[j] = c.Ihp[j - 1] * c.Ih;
    }
    c.input_bound = input_bound;
    for (double e : input_bound) {
      if (!(e >= 0.0)) throw InvalidInput("flowpipe input bound must be >= 0");
      c.has_input = c.has_input || e > 0.0;
    }
    return c;
  }
};

/// The next zonotope of the affine enclosure y ∈ Φ + D·(x - c) for x in z (c its centre):
/// centre mid Φ, generators fl(mid D·g) (the first ones the images of z's), and one
/// axis-aligned generator per coordinate of R bounding rad Φ, the rounding of mid D·g,
/// rad(D)·|g|, and `extra` (a radius per coordinate, added to the box).
template <std::size_t R, std::size_t N>
Zonotope<R> mean_value_image(const Zonotope<N>& z, const std::array<Interval, R>& Phi,
                             const std::array<std::array<Interval, N>, R>& D,
                             const std::array<double, R>& extra = {}) {
  using namespace flowpipe_detail;
  Zonotope<R> next;
  std::array<Interval, R> left;
  for (std::size_t i = 0; i < R; ++i) {
    next.center[i] = Phi[i].mid();
    left[i] = Interval(radius_about(Phi[i], next.center[i]));
  }
  for (const auto& g : z.generators) {
    std::array<double, R> ng{};
    for (std::size_t i = 0; i < R; ++i) {
      Interval mg(0.0), spread(0.0);
      for (std::size_t q = 0; q < N; ++q) {
        if (g[q] == 0.0) continue;
        mg += Interval(D[i][q].mid()) * Interval(g[q]);
        spread += Interval(D[i][q].rad()) * Interval(std::fabs(g[q]));
      }
      ng[i] = mg.mid();
      left[i] += Interval(radius_about(mg, ng[i])) + spread;
    }
    next.generators.push_back(ng);
  }
  for (std::size_t i = 0; i < R; ++i) {
    if (extra[i] > 0.0) left[i] += Interval(extra[i]);
    if (left[i].hi() > 0.0) {
      std::array<double, R> e{};
      e[i] = left[i].hi();
      next.generators.push_back(e);
    }
  }
  return next;
}

/// Girard's order reduction beyond max_generators (at least m0 + N are kept): the generators
/// with the smallest ‖g‖₁ - ‖g‖∞ are replaced by their box; the first m0 (the initial set's,
/// whose images splitting reads) are kept in place.
template <std::size_t N>
void reduce_order(Zonotope<N>& z, std::size_t m0, int max_generators) {
  if (z.generators.size() <= std::max<std::size_t>(max_generators, m0 + N)) return;
  const std::size_t budget = static_cast<std::size_t>(max_generators);
  const std::size_t keep = budget > m0 + N ? budget - m0 - N : 0;
  std::vector<std::pair<double, std::size_t>> score;
  for (std::size_t g = m0; g < z.generators.size(); ++g) {
    double l1 = 0.0, linf = 0.0;
    for (double v : z.generators[g]) {
      l1 += std::fabs(v);
      linf = std::max(linf, std::fabs(v));
    }
    score.push_back({l1 - linf, g});
  }
  std::sort(score.begin(), score.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
  std::vector<std::array<double, N>> kept(z.generators.begin(), z.generators.begin() + m0);
  std::array<Interval, N> boxed{};
  for (std::size_t r = 0; r < score.size(); ++r) {
    const auto& g = z.generators[score[r].second];
    if (r < keep) {
      kept.push_back(g);
    } else {
      for (std::size_t i = 0; i < N; ++i) boxed[i] += Interval(std::fabs(g[i]));
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (boxed[i].hi() > 0.0) {
      std::array<double, N> e{};
      e[i] = boxed[i].hi();
      kept.push_back(e);
    }
  }
  z.generators = std::move(kept);
}

/// One validated step of length c.step_s from z (file comment, steps 1-4; no reduction):
/// on success z becomes the zonotope at the step's end, `over` the box of every solution over
/// the step, and the result is empty; otherwise the reason, and z is unchanged. With an input
/// bound ε (FlowStepConstants::input_bound) the enclosures are those of every solution of
/// x' = f(x) + w, |w_i| <= ε_i: the a priori box is X + [0, h]·(f(B) + [-ε, ε]), and the
/// distance of a disturbed solution from the undisturbed one from the same point is at most
///   δ = h·ε + (h²/2)·exp(‖C‖∞·h)·‖C·ε‖∞
/// per coordinate, with C the nonnegative matrix C_ii = max(0, sup ∂f_i/∂x_i), C_ij = mag
/// ∂f_i/∂x_j (i ≠ j) over B: Δ = x_w - x solves Δ' = J̃(t)·Δ + w with J̃ the averaged Jacobian
/// (in Df(B), B convex), so |Δ| is bounded by the solution u = ∫_0^h exp(C·s)·ε ds of the
/// comparison system u' = C·u + ε (Kamke: C is quasi-monotone), and Σ_k C^k h^(k+1)/(k+1)!·ε
/// is at most h·ε plus the tail written above. δ is added to the end box and to the box over
/// the step.
template <std::size_t N, std::size_t P, class F>
std::string flowpipe_step(const F& f, Zonotope<N>& z, const FlowStepConstants<N, P>& c,
                          const FlowpipeOptions& o, double t0, std::array<Interval, N>& over) {
  using namespace flowpipe_detail;
  const Interval& Ih = c.Ih;
  const auto& hp = c.hp;
  const auto& Ihp = c.Ihp;
  const Box<N> X = z.hull();
  Box<N> E{};
  if (c.has_input) {
    for (std::size_t i = 0; i < N; ++i) E[i] = Interval(-c.input_bound[i], c.input_bound[i]);
  }
  // 1. A priori enclosure B of every solution from X over [0, h].
  const auto picard = [&](const Box<N>& b) {
    const Box<N> fb = f(b);
    Box<N> r;
    for (std::size_t i = 0; i < N; ++i) {
      r[i] = c.has_input ? X[i] + Ih * (fb[i] + E[i]) : X[i] + Ih * fb[i];
    }
    return r;
  };
  Box<N> B0 = picard(X);
  for (int a = 0; a < o.apriori_plain_iterations; ++a) {
    const Box<N> next = picard(B0);
    for (std::size_t i = 0; i < N; ++i) B0[i] = hull(B0[i], next[i]);
  }
  Box<N> B = widen<N>(B0, o.apriori_inflation);
  bool found = false;
  for (int a = 0; a < o.apriori_attempts && !found; ++a) {
    const Box<N> next = picard(B);
    if (inside<N>(next, B)) {
      B = next;  // still an enclosure: the solutions lie in X + [0, h]·f(B)
      found = true;
    } else {
      Box<N> hullb;
      for (std::size_t i = 0; i < N; ++i) hullb[i] = hull(B[i], next[i]);
      B = widen<N>(hullb, o.apriori_inflation);
    }
  }
  if (!found) return "no a priori enclosure at t = " + std::to_string(t0);
  //    and W ∋ V(t) for t in [0, h]: I + [0, h]·Df(B)·W ⊆ W.
  const std::array<IntervalJet<N>, N> fB = f(seeded<N>(B));
  IMatrix<N> J, W;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j < N; ++j) {
      J[i][j] = fB[i].derivative(j);
      W[i][j] = Interval(i == j ? 1.0 : 0.0);
    }
  }
  const auto picard_v = [&](const IMatrix<N>& w) {
    IMatrix<N> r;
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t j = 0; j < N; ++j) {
        Interval s(0.0);
        for (std::size_t l = 0; l < N; ++l) s += J[i][l] * w[l][j];
        r[i][j] = Interval(i == j ? 1.0 : 0.0) + Ih * s;
      }
    }
    return r;
  };
  found = false;
  for (int a = 0; a < o.apriori_attempts && !found; ++a) {
    const IMatrix<N> next = picard_v(W);
    bool in = true;
    for (std::size_t i = 0; i < N && in; ++i) {
      for (std::size_t j = 0; j < N && in; ++j) {
        in = next[i][j].lo() >= W[i][j].lo() && next[i][j].hi() <= W[i][j].hi();
      }
    }
    if (in) {
      W = next;
      found = true;
    } else {
      for (std::size_t i = 0; i < N; ++i) {
        for (std::size_t j = 0; j < N; ++j) {
          const Interval u = hull(W[i][j], next[i][j]);
          const double w =
              (Interval(u.width()) * Interval(o.apriori_inflation) + Interval(1e-12)).hi();
          W[i][j] = u + Interval(-w, w);
        }
      }
    }
  }
  if (!found) {
    return "no a priori enclosure of the variational equation at t = " + std::to_string(t0);
  }
  // The input's effect δ (see above).
  std::array<double, N> delta{};
  if (c.has_input) {
    Interval norm_c(0.0), norm_ce(0.0);
    for (std::size_t i = 0; i < N; ++i) {
      Interval row(0.0), row_e(0.0);
      for (std::size_t j = 0; j < N; ++j) {
        const double cij = i == j ? std::max(0.0, J[i][j].hi()) : J[i][j].mag();
        row += Interval(cij);
        row_e += Interval(cij) * Interval(c.input_bound[j]);
      }
      norm_c = max(norm_c, row);
      norm_ce = max(norm_ce, row_e);
    }
    const Interval tail =
        c.hp[2] / Interval(2.0) * exp(Interval(norm_c.hi()) * c.h) * Interval(norm_ce.hi());
    for (std::size_t i = 0; i < N; ++i) {
      if (c.input_bound[i] > 0.0 || norm_ce.hi() > 0.0) {
        delta[i] = (c.h * Interval(c.input_bound[i]) + tail).hi();
      }
    }
  }
  // 2. Taylor coefficients: over X with x0-derivatives, at the centre, and the remainder's
  //    at B.
  const auto cX = flow_coefficients<P>(f, seeded<N>(X));
  const auto cB = flow_coefficients<P + 1>(f, seeded<N>(B));
  std::array<Interval, N> xc;
  for (std::size_t i = 0; i < N; ++i) xc[i] = Interval(z.center[i]);
  const auto cc = flow_coefficients<P>(f, xc);
  // 3. Φ ∋ φ(h, c), D ∋ Dφ(h, y) for y in X, and the box over the step.
  Box<N> Phi;
  IMatrix<N> D;
  for (std::size_t i = 0; i < N; ++i) {
    Interval s(0.0), so(0.0);
    for (std::size_t j = 0; j <= P; ++j) {
      s += cc[j][i] * hp[j];
      so += cX[j][i].value() * Ihp[j];
    }
    Phi[i] = s + cB[P + 1][i].value() * hp[P + 1];
    so += cB[P + 1][i].value() * Ihp[P + 1];
    if (c.has_input && delta[i] > 0.0) so += Interval(-delta[i], delta[i]);
    const auto cut = intersect(B[i], so);
    over[i] = cut ? *cut : B[i];
    for (std::size_t q = 0; q < N; ++q) {
      Interval d(0.0);
      for (std::size_t j = 0; j <= P; ++j) d += cX[j][i].derivative(q) * hp[j];
      Interval rem(0.0);
      for (std::size_t l = 0; l < N; ++l) rem += cB[P + 1][i].derivative(l) * W[l][q];
      D[i][q] = d + rem * hp[P + 1];
    }
  }
  // 4. The new zonotope: centre mid Φ, generators fl(M·G), and the box of what is left.
  z = mean_value_image<N, N>(z, Phi, D, delta);
  return {};
}

/// The flowpipe of f from z0 (file comment). Stops early, incomplete, when an a priori
/// enclosure is not found, a box exceeds max_width, an interval operation leaves its domain
/// (qc::NumericalFailure), or on an interrupt (qc::interrupt_requested).
template <std::size_t N, std::size_t P, class F>
Flowpipe<N> compute_flowpipe(const F& f, const Zonotope<N>& z0, const FlowpipeOptions& o) {
  o.validate();
  Flowpipe<N> out;
  Zonotope<N> z = z0;
  const std::size_t m0 = z0.generators.size();
  out.initial_generator_reach.assign(m0, std::array<double, N>{});
  const auto c = FlowStepConstants<N, P>::make(o.step_s);
  const long steps = static_cast<long>(std::ceil(o.horizon_s / o.step_s - 1e-9));
  try {
    for (long k = 0; k < steps; ++k) {
      if (interrupt_requested()) {
        out.stopped_because = "interrupted";
        break;
      }
      FlowpipeStep<N> step;
      step.t0 = static_cast<double>(k) * o.step_s;
      step.t1 = static_cast<double>(k + 1) * o.step_s;
      out.stopped_because = flowpipe_step<N, P>(f, z, c, o, step.t0, step.over_step);
      if (!out.stopped_because.empty()) break;
      // 5. Order reduction; the initial set's generators (the first m0) are kept in place, so
      //    that generator j < m0 is the image of the initial set's generator j.
      reduce_order(z, m0, o.max_generators);
      out.max_generators_used = std::max(out.max_generators_used, z.generators.size());
      for (std::size_t g = 0; g < m0; ++g) {
        for (std::size_t i = 0; i < N; ++i) {
          out.initial_generator_reach[g][i] =
              std::max(out.initial_generator_reach[g][i], std::fabs(z.generators[g][i]));
        }
      }
      step.at_end = z.hull();
      bool too_wide = false;
      for (std::size_t i = 0; i < N; ++i) {
        too_wide = too_wide || !(step.over_step[i].width() <= o.max_width);
      }
      out.steps.push_back(step);
      if (too_wide) {
        out.stopped_because = "an enclosure wider than max_width at t = " + std::to_string(step.t1);
        break;
      }
    }
  } catch (const NumericalFailure& e) {
    out.stopped_because = std::string("interval failure: ") + e.what();
  }
  out.final_set = z;
  out.complete = out.stopped_because.empty() && static_cast<long>(out.steps.size()) == steps;
  return out;
}

}  // namespace qc
