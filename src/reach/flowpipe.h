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

/// The flowpipe of f from z0 (file comment). Stops early, incomplete, when an a priori
/// enclosure is not found, a box exceeds max_width, an interval operation leaves its domain
/// (qc::NumericalFailure), or on an interrupt (qc::interrupt_requested).
template <std::size_t N, std::size_t P, class F>
Flowpipe<N> compute_flowpipe(const F& f, const Zonotope<N>& z0, const FlowpipeOptions& o) {
  using namespace flowpipe_detail;
  o.validate();
  Flowpipe<N> out;
  Zonotope<N> z = z0;
  const std::size_t m0 = z0.generators.size();
  out.initial_generator_reach.assign(m0, std::array<double, N>{});
  const Interval h(o.step_s), Ih(0.0, o.step_s);
  const long steps = static_cast<long>(std::ceil(o.horizon_s / o.step_s - 1e-9));
  // h^j and [0, h]^j, j = 0..P+1.
  std::array<Interval, P + 2> hp, Ihp;
  hp[0] = Interval(1.0);
  Ihp[0] = Interval(1.0);
  for (std::size_t j = 1; j < P + 2; ++j) {
    hp[j] = hp[j - 1] * h;
    Ihp[j] = Ihp[j - 1] * Ih;
  }
  try {
    for (long k = 0; k < steps; ++k) {
      if (interrupt_requested()) {
        out.stopped_because = "interrupted";
        break;
      }
      const Box<N> X = z.hull();
      // 1. A priori enclosure B of every solution from X over [0, h].
      const auto picard = [&](const Box<N>& b) {
        const Box<N> fb = f(b);
        Box<N> r;
        for (std::size_t i = 0; i < N; ++i) r[i] = X[i] + Ih * fb[i];
        return r;
      };
      Box<N> B = widen<N>(picard(X), o.apriori_inflation);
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
      if (!found) {
        out.stopped_because =
            "no a priori enclosure at t = " + std::to_string(static_cast<double>(k) * o.step_s);
        break;
      }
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
        out.stopped_because = "no a priori enclosure of the variational equation at t = " +
                              std::to_string(static_cast<double>(k) * o.step_s);
        break;
      }
      // 2. Taylor coefficients: over X with x0-derivatives, at the centre, and the remainder's
      //    at B.
      const auto cX = flow_coefficients<P>(f, seeded<N>(X));
      const auto cB = flow_coefficients<P + 1>(f, seeded<N>(B));
      std::array<Interval, N> xc;
      for (std::size_t i = 0; i < N; ++i) xc[i] = Interval(z.center[i]);
      const auto cc = flow_coefficients<P>(f, xc);
      // 3. Φ ∋ φ(h, c), D ∋ Dφ(h, y) for y in X, and the box over the step.
      Box<N> Phi, over;
      IMatrix<N> D;
      for (std::size_t i = 0; i < N; ++i) {
        Interval s(0.0), so(0.0);
        for (std::size_t j = 0; j <= P; ++j) {
          s += cc[j][i] * hp[j];
          so += cX[j][i].value() * Ihp[j];
        }
        Phi[i] = s + cB[P + 1][i].value() * hp[P + 1];
        so += cB[P + 1][i].value() * Ihp[P + 1];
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
      Zonotope<N> next;
      std::array<Interval, N> left;
      for (std::size_t i = 0; i < N; ++i) {
        next.center[i] = Phi[i].mid();
        left[i] = Interval(radius_about(Phi[i], next.center[i]));
      }
      for (const auto& g : z.generators) {
        std::array<double, N> ng{};
        for (std::size_t i = 0; i < N; ++i) {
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
      for (std::size_t i = 0; i < N; ++i) {
        if (left[i].hi() > 0.0) {
          std::array<double, N> e{};
          e[i] = left[i].hi();
          next.generators.push_back(e);
        }
      }
      // 5. Order reduction; the initial set's generators (the first m0) are kept in place, so
      //    that generator j < m0 is the image of the initial set's generator j.
      if (next.generators.size() > std::max<std::size_t>(o.max_generators, m0 + N)) {
        const std::size_t budget = static_cast<std::size_t>(o.max_generators);
        const std::size_t keep = budget > m0 + N ? budget - m0 - N : 0;
        std::vector<std::pair<double, std::size_t>> score;
        for (std::size_t g = m0; g < next.generators.size(); ++g) {
          double l1 = 0.0, linf = 0.0;
          for (double v : next.generators[g]) {
            l1 += std::fabs(v);
            linf = std::max(linf, std::fabs(v));
          }
          score.push_back({l1 - linf, g});
        }
        std::sort(score.begin(), score.end(), [](const auto& a, const auto& b) {
          return a.first > b.first || (a.first == b.first && a.second < b.second);
        });
        std::vector<std::array<double, N>> kept(next.generators.begin(),
                                                next.generators.begin() + m0);
        std::array<Interval, N> boxed{};
        for (std::size_t r = 0; r < score.size(); ++r) {
          const auto& g = next.generators[score[r].second];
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
        next.generators = std::move(kept);
      }
      out.max_generators_used = std::max(out.max_generators_used, next.generators.size());
      for (std::size_t g = 0; g < m0; ++g) {
        for (std::size_t i = 0; i < N; ++i) {
          out.initial_generator_reach[g][i] =
              std::max(out.initial_generator_reach[g][i], std::fabs(next.generators[g][i]));
        }
      }
      FlowpipeStep<N> step;
      step.t0 = static_cast<double>(k) * o.step_s;
      step.t1 = static_cast<double>(k + 1) * o.step_s;
      step.over_step = over;
      step.at_end = next.hull();
      bool too_wide = false;
      for (std::size_t i = 0; i < N; ++i) {
        too_wide = too_wide || !(step.over_step[i].width() <= o.max_width);
      }
      out.steps.push_back(step);
      z = std::move(next);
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
