// SPDX-License-Identifier: MIT
#include "invariant/inner_loop_invariant.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>

#include "core/error.h"
#include "core/format.h"
#include "core/interrupt.h"
#include "core/interval.h"
#include "core/interval_jet.h"
#include "loops/inner_loop_error_map.h"
#include "model/fal_jet.h"

namespace qc {

namespace {

constexpr std::size_t kJetSize = 8;  // 3 errors, 4 inputs and the re-seeded torque
constexpr std::size_t kTorqueVariable = 7;
using Jet = IntervalJet<kJetSize>;
using IVec3 = std::array<Interval, 3>;
using IMat3 = std::array<IVec3, 3>;
using IInputs = std::array<Interval, 4>;
using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;

Interval dot(const IVec3& a, const IVec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

IVec3 mul(const IMat3& m, const IVec3& x) { return {dot(m[0], x), dot(m[1], x), dot(m[2], x)}; }

IMat3 mul(const IMat3& a, const IMat3& b) {
  IMat3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  }
  return r;
}

IMat3 to_interval(const Mat3& m) {
  IMat3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i][j] = Interval(m[i][j]);
  }
  return r;
}

/// The smallest |x| over an interval.
double mig(const Interval& x) { return x.lo() > 0.0 ? x.lo() : (x.hi() < 0.0 ? -x.hi() : 0.0); }

/// Cell i of m of [-R, R]: [-R + 2iR/m, -R + 2(i+1)R/m], the first starting at -R and the last
/// ending at R exactly, neighbours sharing a bound computed once: the cells cover [-R, R].
Interval grid_cell(double R, int m, int i) {
  const double lo = i == 0 ? -R : -R + 2.0 * R * i / m;
  const double hi = i == m - 1 ? R : -R + 2.0 * R * (i + 1) / m;
  return Interval(lo, hi);
}

/// Calls visit(cell) for every cell of the m³ grid of the box |y_j| <= h_j.
template <class Visit>
void for_each_grid_cell(const Vec3& h, int m, Visit visit) {
  for (int i0 = 0; i0 < m; ++i0) {
    for (int i1 = 0; i1 < m; ++i1) {
      for (int i2 = 0; i2 < m; ++i2) {
        visit(IVec3{grid_cell(h[0], m, i0), grid_cell(h[1], m, i1), grid_cell(h[2], m, i2)});
      }
    }
  }
}

/// The loop with its gains as intervals (points here; boxes for a region certifier).
struct Loop {
  AdrcAxisParamsOf<Interval> params;
  Interval b_true, period;
  double omega_bound, v_dot_bound, f_bound;
  double period_hi() const { return period.hi(); }
  /// The inputs' ranges: f, Δv, and the box of (Δf, ΔI) (the jet's variables need ranges;
  /// their contribution is bounded by the exact support function instead).
  IInputs input_box() const {
    const double T = period_hi();
    const double dv = (Interval(v_dot_bound) * Interval(T)).hi();
    const double df = (Interval(omega_bound) * Interval(T)).hi();
    const double di = (Interval(omega_bound) * square(Interval(T)) / Interval(2.0)).hi();
    return {Interval(-f_bound, f_bound), Interval(-dv, dv), Interval(-df, df), Interval(-di, di)};
  }
};

/// The error map's Jacobian enclosure over X × P (rows: ζ', e1', e2'; columns: 3 errors,
/// 4 inputs).
struct Jacobian {
  IMat3 x;
  std::array<std::array<Interval, 4>, 3> p;
};

Jacobian jacobian(const Loop& loop, const IVec3& X, const IInputs& P) {
  const AdrcAxisParamsOf<Jet> g = loop.params.template cast<Jet>();
  const InnerLoopErrorsOf<Jet> x{Jet::variable(X[0], 0), Jet::variable(X[1], 1),
                                 Jet::variable(X[2], 2)};
  const InnerLoopErrorInputsOf<Jet> p{Jet::variable(P[0], 3), Jet::variable(P[1], 4),
                                      Jet::variable(P[2], 5), Jet::variable(P[3], 6)};
  InnerLoopErrorStepOf<Jet> step(g, Jet(loop.b_true), Jet(loop.period), x, p);
  // The two halves of the sample with the torque re-seeded (loops/inner_loop_error_map.h):
  // dF/dx = ∂F/∂x + ∂F/∂u · du/dx, each factor an enclosure in which no interval is used twice.
  const Jet u = step.torque();
  const InnerLoopErrorsOf<Jet> y = step.finish(Jet::variable(u.value(), kTorqueVariable));
  Jacobian J;
  for (int i = 0; i < 3; ++i) {
    const Interval dF_du = y[i].derivative(kTorqueVariable);
    for (int j = 0; j < 3; ++j) J.x[i][j] = y[i].derivative(j) + dF_du * u.derivative(j);
    for (int j = 0; j < 4; ++j) J.p[i][j] = y[i].derivative(3 + j) + dF_du * u.derivative(3 + j);
  }
  return J;
}

IVec3 image(const Loop& loop, const IVec3& X, const IInputs& P) {
  return inner_loop_error_map<Interval>(loop.params, loop.b_true, loop.period, X, P);
}

/// W·max over the corners of (a, b) of ∫_0^T |a + b τ| dτ (convex in (a, b)).
double omega_support(const Interval& a, const Interval& b, double T, double W) {
  double m = 0.0;
  for (double av : {a.lo(), a.hi()}) {
    for (double bv : {b.lo(), b.hi()}) m = std::max(m, abs_linear_integral_upper(av, bv, T));
  }
  return (Interval(W) * Interval(m)).hi();
}

/// The coordinates y = H·x and an enclosure of the exact H^-1.
struct Coordinates {
  Mat3 H{};
  IMat3 H_i{}, H_inv{};
};

/// Real (Jordan) eigenvectors of `a` as the columns of V, each scaled to max-norm 1; H = V^-1.
Coordinates eigen_coordinates(const Mat3& a, std::vector<double>& re, std::vector<double>& im) {
  Eigen::Matrix3d A;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) A(i, j) = a[i][j];
  }
  Eigen::EigenSolver<Eigen::Matrix3d> es(A);
  if (es.info() != Eigen::Success)
    throw NumericalFailure("invariant set: eigen-decomposition failed");
  Eigen::Matrix3d V;
  re.clear();
  im.clear();
  for (int k = 0; k < 3; ++k) {
    const std::complex<double> l = es.eigenvalues()(k);
    re.push_back(l.real());
    im.push_back(l.imag());
  }
  for (int k = 0; k < 3; ++k) {
    const std::complex<double> l = es.eigenvalues()(k);
    const Eigen::Vector3cd v = es.eigenvectors().col(k);
    if (l.imag() == 0.0) {
      V.col(k) = v.real();
    } else if (l.imag() > 0.0) {
      V.col(k) = v.real();
      // The conjugate's column gets the imaginary part (real Jordan form).
      for (int q = 0; q < 3; ++q) {
        if (q != k && es.eigenvalues()(q) == std::conj(l)) V.col(q) = v.imag();
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    const double n = V.col(k).cwiseAbs().maxCoeff();
    if (!(n > 0.0)) throw NumericalFailure("invariant set: a zero eigenvector");
    V.col(k) /= n;
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(V);
  if (!lu.isInvertible()) {
    throw NumericalFailure("invariant set: the linear part is not diagonalisable");
  }
  const Eigen::Matrix3d Hd = lu.inverse();
  Coordinates c;
  Mat3 Vm{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      c.H[i][j] = Hd(i, j);
      Vm[i][j] = V(i, j);
    }
  }
  c.H_i = to_interval(c.H);
  // H^-1 = V (I - E)^-1 with E = I - H·V: |H^-1 - V| <= ‖V‖·e/(1 - e), e = ‖E‖ (max norms).
  const IMat3 Vi = to_interval(Vm);
  const IMat3 HV = mul(c.H_i, Vi);
  Interval e(0.0), vn(0.0);
  for (int i = 0; i < 3; ++i) {
    Interval row(0.0), vrow(0.0);
    for (int j = 0; j < 3; ++j) {
      row += abs(Interval(i == j ? 1.0 : 0.0) - HV[i][j]);
      vrow += abs(Vi[i][j]);
    }
    e = max(e, row);
    vn = max(vn, vrow);
  }
  if (!(e.hi() < 0.5)) throw NumericalFailure("invariant set: eigenvectors too ill-conditioned");
  const double pad = (vn * Interval(e.hi()) / (Interval(1.0) - Interval(e.hi()))).hi();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) c.H_inv[i][j] = Vi[i][j] + Interval(-pad, pad);
  }
  return c;
}

/// The set S(Q) = {x : |(H x)_i| <= Q_i, |x_i| <= Q_{3+i}}: a box in the eigen-coordinates
/// (which contracts the linear part) intersected with a box in the errors themselves (which
/// keeps the correlations the first box loses out of ζ).
using Radii = std::array<double, 6>;

/// One image enclosure of S(Q): Q' with F(S(Q)) ⊆ S(Q') (image_pass), or the enclosure of
/// the remainder φ over S(Q) (remainder_pass).
struct Pass {
  Radii radii{};
  Vec3 remainder{};
  long cells = 0;
  bool finite = true;
};

struct Context {
  Loop loop;
  Coordinates coords;
  Mat3 A_mid{};
  std::array<std::array<double, 4>, 3> G_mid{};
  int cells_per_axis = 4;
  int remainder_cells_per_axis = 16;
};

/// The bound on |row · F(x, p)| from a mean-value form: `center` = row·F(x̂, 0), `lin` =
/// row·J·(x - x̂) and the input coefficients row·∂F/∂p.
double row_bound(const Interval& center, const Interval& lin, const std::array<Interval, 4>& hp,
                 const IInputs& P, double T, double W) {
  const Interval s = center + lin + hp[kInputF] * P[kInputF] + hp[kInputDeltaV] * P[kInputDeltaV];
  return (Interval(s.mag()) + Interval(omega_support(hp[kInputDeltaF], hp[kInputDeltaI], T, W)))
      .hi();
}

Pass image_pass(const Context& c, const Radii& Q) {
  const int m = c.cells_per_axis;
  const IInputs P = c.loop.input_box();
  const IInputs P0{Interval(0.0), Interval(0.0), Interval(0.0), Interval(0.0)};
  const double T = c.loop.period_hi();
  const double W = c.loop.omega_bound;
  const IVec3 Bbox{Interval(-Q[3], Q[3]), Interval(-Q[4], Q[4]), Interval(-Q[5], Q[5])};
  Pass out;
  try {
    for_each_grid_cell({Q[0], Q[1], Q[2]}, m, [&](const IVec3& Y) {
      const IVec3 X = mul(c.coords.H_inv, Y);
      // The cell's part of S: X ∩ B (empty: no state of S in this cell).
      IVec3 Xb;
      bool empty = false;
      for (int i = 0; i < 3; ++i) {
        const auto x = intersect(X[i], Bbox[i]);
        if (!x) {
          empty = true;
          break;
        }
        Xb[i] = *x;
      }
      if (empty) return;
      ++out.cells;
      // Eigen-coordinates: y' ∈ H F(x̂) + (H J(X) H^-1)(Y - ŷ) + inputs, x̂ = H^-1 ŷ.
      const IVec3 yc{Interval(Y[0].mid()), Interval(Y[1].mid()), Interval(Y[2].mid())};
      const IVec3 dY{Y[0] - yc[0], Y[1] - yc[1], Y[2] - yc[2]};
      const Jacobian J = jacobian(c.loop, X, P);
      const IVec3 HFc = mul(c.coords.H_i, image(c.loop, mul(c.coords.H_inv, yc), P0));
      const IMat3 M = mul(mul(c.coords.H_i, J.x), c.coords.H_inv);
      for (int i = 0; i < 3; ++i) {
        std::array<Interval, 4> hp;
        for (int k = 0; k < 4; ++k) {
          hp[k] = c.coords.H_i[i][0] * J.p[0][k] + c.coords.H_i[i][1] * J.p[1][k] +
                  c.coords.H_i[i][2] * J.p[2][k];
        }
        out.radii[i] = std::max(out.radii[i], row_bound(HFc[i], dot(M[i], dY), hp, P, T, W));
      }
      // The errors themselves: x' ∈ F(x̂b) + J(Xb)(Xb - x̂b) + inputs, x̂b the centre of Xb.
      const IVec3 xcb{Interval(Xb[0].mid()), Interval(Xb[1].mid()), Interval(Xb[2].mid())};
      const IVec3 dXb{Xb[0] - xcb[0], Xb[1] - xcb[1], Xb[2] - xcb[2]};
      const Jacobian Jb = jacobian(c.loop, Xb, P);
      const IVec3 Fb = image(c.loop, xcb, P0);
      for (int i = 0; i < 3; ++i) {
        out.radii[3 + i] =
            std::max(out.radii[3 + i], row_bound(Fb[i], dot(Jb.x[i], dXb), Jb.p[i], P, T, W));
      }
    });
  } catch (const NumericalFailure&) {
    out.finite = false;  // a cell outside fal's or the interval operations' domain
  }
  for (double r : out.radii) out.finite = out.finite && std::isfinite(r);
  return out;
}

/// The remainder φ = F(x, p) - A_c x - G_c p over S(Q) × P, on a grid of the box
/// |x_i| <= Q_{3+i} in the errors themselves (cells outside the eigen-box skipped): φ comes
/// from fal's curvature, which a grid in ζ and e1 resolves.
Pass remainder_pass(const Context& c, const Radii& Q) {
  const int m = c.remainder_cells_per_axis;
  const IInputs P = c.loop.input_box();
  const IInputs P0{Interval(0.0), Interval(0.0), Interval(0.0), Interval(0.0)};
  const IMat3 Ai = to_interval(c.A_mid);
  Pass out;
  try {
    for_each_grid_cell({Q[3], Q[4], Q[5]}, m, [&](const IVec3& X) {
      const IVec3 Y = mul(c.coords.H_i, X);
      bool outside = false;
      for (int i = 0; i < 3; ++i) outside = outside || mig(Y[i]) > Q[i];
      if (outside) return;
      ++out.cells;
      const IVec3 xc{Interval(X[0].mid()), Interval(X[1].mid()), Interval(X[2].mid())};
      const IVec3 dX{X[0] - xc[0], X[1] - xc[1], X[2] - xc[2]};
      const Jacobian J = jacobian(c.loop, X, P);
      const IVec3 Fc = image(c.loop, xc, P0);
      const IVec3 AXc = mul(Ai, xc);
      for (int i = 0; i < 3; ++i) {
        Interval phi = Fc[i] - AXc[i];
        for (int j = 0; j < 3; ++j) phi += (J.x[i][j] - Interval(c.A_mid[i][j])) * dX[j];
        for (int k = 0; k < 4; ++k) phi += (J.p[i][k] - Interval(c.G_mid[i][k])) * P[k];
        out.remainder[i] = std::max(out.remainder[i], phi.mag());
      }
    });
  } catch (const NumericalFailure&) {
    out.finite = false;
  }
  for (double v : out.remainder) out.finite = out.finite && std::isfinite(v);
  return out;
}

/// One sample of a box in the eigen-coordinates by the mean-value form (no inputs): the
/// enclosure of a point trajectory grows like the trajectory, not like ρ(|A|)^k.
IVec3 propagate_box(const Context& c, const IVec3& Y) {
  const IInputs P0{Interval(0.0), Interval(0.0), Interval(0.0), Interval(0.0)};
  const IVec3 yc{Interval(Y[0].mid()), Interval(Y[1].mid()), Interval(Y[2].mid())};
  const IVec3 dY{Y[0] - yc[0], Y[1] - yc[1], Y[2] - yc[2]};
  const Jacobian J = jacobian(c.loop, mul(c.coords.H_inv, Y), P0);
  const IVec3 HFc = mul(c.coords.H_i, image(c.loop, mul(c.coords.H_inv, yc), P0));
  const IMat3 M = mul(mul(c.coords.H_i, J.x), c.coords.H_inv);
  return {HFc[0] + dot(M[0], dY), HFc[1] + dot(M[1], dY), HFc[2] + dot(M[2], dY)};
}

bool all_le(const Radii& a, const Radii& b) {
  for (int i = 0; i < 6; ++i) {
    if (!(a[i] <= b[i])) return false;
  }
  return true;
}

/// sup_{x in S(Q)} |x_i| <= min(Σ_j |H^-1_ij|·Q_j, Q_{3+i}).
Vec3 set_bounds(const Coordinates& c, const Radii& Q) {
  Vec3 b{};
  for (int i = 0; i < 3; ++i) {
    Interval s(0.0);
    for (int j = 0; j < 3; ++j) s += Interval(c.H_inv[i][j].mag()) * Interval(Q[j]);
    b[i] = std::min(s.hi(), Q[3 + i]);
  }
  return b;
}

/// Q covering the box |x_j| <= w_j: Q_i = Σ_j |H_ij|·w_j (upper bound), Q_{3+i} = w_i.
Radii radii_of_box(const Coordinates& c, const Vec3& w) {
  Radii r{};
  for (int i = 0; i < 3; ++i) {
    Interval s(0.0);
    for (int j = 0; j < 3; ++j) s += Interval(std::fabs(c.H[i][j])) * Interval(w[j]);
    r[i] = s.hi();
    r[3 + i] = w[i];
  }
  return r;
}

/// Step 5 of the header: the ultimate bound of coordinate `i` and the N it needs. The
/// directions d_j ≈ (A_c^j)ᵀ e_i are computed in double; with x[k+1] = A_c x[k] + u[k],
///   e_iᵀ x[N] = Σ_{j<N} (d_jᵀ u[N-1-j] + r_jᵀ x[N-1-j]) + d_Nᵀ x[0],   r_j = A_cᵀ d_j - d_{j+1},
/// an identity for any d_j, and r_j (the rounding of the product, enclosed) only costs
/// h_S(r_j) per term. (Interval powers of A_c would widen by ρ(|A_c|) per power, which
/// exceeds 1 for the ESO.)
std::pair<double, long> ultimate_bound(const Context& c, const Radii& Q, const Vec3& phi, int i,
                                       int max_samples) {
  const IInputs P = c.loop.input_box();
  const double T = c.loop.period_hi();
  // h_S(d) <= min(Σ_m Q_m·|(dᵀ H^-1)_m|, Σ_m |d_m|·Q_{3+m}) for an enclosed direction d.
  const auto support = [&](const IVec3& dir) {
    Interval t(0.0), tb(0.0);
    for (int mm = 0; mm < 3; ++mm) {
      const Interval comp = dir[0] * c.coords.H_inv[0][mm] + dir[1] * c.coords.H_inv[1][mm] +
                            dir[2] * c.coords.H_inv[2][mm];
      t += Interval(comp.mag()) * Interval(Q[mm]);
      tb += Interval(dir[mm].mag()) * Interval(Q[3 + mm]);
    }
    return std::min(t.hi(), tb.hi());
  };
  Vec3 d{0.0, 0.0, 0.0};
  d[i] = 1.0;
  const auto as_interval = [](const Vec3& v) {
    return IVec3{Interval(v[0]), Interval(v[1]), Interval(v[2])};
  };
  Interval sum(0.0);
  long n = 0;
  for (; n < max_samples; ++n) {
    const double t = support(as_interval(d));
    if (t <= 1e-12 * sum.hi()) break;
    const IVec3 di = as_interval(d);
    std::array<Interval, 4> g;
    for (int k = 0; k < 4; ++k) {
      g[k] = di[0] * Interval(c.G_mid[0][k]) + di[1] * Interval(c.G_mid[1][k]) +
             di[2] * Interval(c.G_mid[2][k]);
    }
    sum += Interval((g[kInputF] * P[kInputF]).mag()) +
           Interval((g[kInputDeltaV] * P[kInputDeltaV]).mag());
    sum += Interval(omega_support(g[kInputDeltaF], g[kInputDeltaI], T, c.loop.omega_bound));
    for (int mm = 0; mm < 3; ++mm) sum += Interval(std::fabs(d[mm])) * Interval(phi[mm]);
    // d_{j+1} = fl(A_cᵀ d_j) and the enclosed rounding r_j.
    Vec3 next{};
    IVec3 exact;
    for (int q = 0; q < 3; ++q) {
      exact[q] = Interval(c.A_mid[0][q]) * di[0] + Interval(c.A_mid[1][q]) * di[1] +
                 Interval(c.A_mid[2][q]) * di[2];
      next[q] = exact[q].mid();
    }
    const IVec3 rj{exact[0] - Interval(next[0]), exact[1] - Interval(next[1]),
                   exact[2] - Interval(next[2])};
    sum += Interval(support(rj));
    d = next;
  }
  return {(sum + Interval(support(as_interval(d)))).hi(), n};
}

/// det(λI - A) at λ = `lambda`, enclosed.
Interval characteristic(const IMat3& A, double lambda) {
  IMat3 m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i][j] = Interval(i == j ? lambda : 0.0) - A[i][j];
  }
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/// Step 6: a trajectory from a small e1 with p = 0, validated in interval arithmetic.
bool refute(const InnerLoopInvariantOptions& o, const Context& c, InnerLoopInvariantResult& r) {
  const Vec3 x0{0.0, 1e-2 * o.basin_half_widths[1], 0.0};
  // The double run at the centre of the gain box finds the exit sample; the enclosure over
  // the whole box decides.
  const Loop& L = c.loop;
  AdrcAxisParams g = o.params;
  g.eso.beta1 = L.params.eso.beta1.mid();
  g.eso.beta2 = L.params.eso.beta2.mid();
  g.eso.b0 = L.params.eso.b0.mid();
  g.eso.delta1 = L.params.eso.delta1.mid();
  g.eso.alpha = L.params.eso.alpha.mid();
  g.nlsef.alpha1 = L.params.nlsef.alpha1.mid();
  g.nlsef.delta2 = L.params.nlsef.delta2.mid();
  g.nlsef.sigma1 = L.params.nlsef.sigma1.mid();
  const double b_mid = L.b_true.mid(), T_mid = L.period.mid();
  InnerLoopErrorsOf<double> x{x0[0], x0[1], x0[2]};
  long exit_k = -1;
  const long most = 200000;
  for (long k = 1; k <= most && exit_k < 0; ++k) {
    x = inner_loop_error_map<double>(g, b_mid, T_mid, x, {0.0, 0.0, 0.0, 0.0});
    for (int i = 0; i < 3; ++i) {
      if (!(std::fabs(x[i]) <= o.divergence_bound[i])) exit_k = k;
    }
    if (!std::isfinite(x[0] + x[1] + x[2])) break;
  }
  if (exit_k < 0) return false;
  // The same trajectory enclosed: the point x0 in eigen-coordinates, propagated by the mean
  // value form (plain interval evaluation would widen by the dependency problem each sample).
  IVec3 Y = mul(c.coords.H_i, IVec3{Interval(x0[0]), Interval(x0[1]), Interval(x0[2])});
  try {
    for (long k = 1; k <= exit_k; ++k) Y = propagate_box(c, Y);
  } catch (const NumericalFailure&) {
    return false;
  }
  const IVec3 X = mul(c.coords.H_inv, Y);
  bool outside = false;
  for (int i = 0; i < 3; ++i) {
    r.divergence_reached_lo[i] = mig(X[i]);
    outside = outside || mig(X[i]) > o.divergence_bound[i];
  }
  r.divergence_start = x0;
  r.divergence_samples = exit_k;
  return outside;
}

/// The refutation's trajectory in words (the verdict's reason).
std::string divergence_words(const InnerLoopInvariantResult& r) {
  return "the trajectory from e1 = " + format_number(r.divergence_start[1]) +
         " rad/s with no disturbance leaves the divergence bound at sample " +
         std::to_string(r.divergence_samples) + " (interval-validated)";
}

}  // namespace

double abs_linear_integral_upper(double a, double b, double T) {
  const Interval A(a), B(b), Ti(T);
  const Interval e = A + B * Ti;  // the integrand at τ = T
  const Interval same = abs(A * Ti + B * square(Ti) / Interval(2.0));
  // |a + bτ| <= |a| + |b|τ: always an upper bound (and the value when b = 0).
  const double triangle = (abs(A) * Ti + abs(B) * square(Ti) / Interval(2.0)).hi();
  if (b == 0.0) return triangle;
  const bool certainly_same = (a >= 0.0 && e.lo() >= 0.0) || (a <= 0.0 && e.hi() <= 0.0);
  if (certainly_same) return std::min(triangle, same.hi());
  // The integrand changes sign at τ0 = -a/b in (0, T): two triangles, (a² + (a + bT)²)/(2|b|).
  const Interval opposite = (square(A) + square(e)) / (Interval(2.0) * abs(B));
  const bool certainly_opposite = (a > 0.0 && e.hi() < 0.0) || (a < 0.0 && e.lo() > 0.0);
  if (certainly_opposite) return std::min(triangle, opposite.hi());
  return std::min(triangle, std::max(same.hi(), opposite.hi()));
}

void InnerLoopInvariantOptions::validate() const {
  const std::string p = "invariant.";
  params.validate("invariant");
  require_positive(p + "b_true", b_true);
  require_positive(p + "sample_period_s", sample_period_s);
  require_non_negative(p + "omega_bound", omega_bound);
  require_non_negative(p + "v_dot_bound", v_dot_bound);
  require_non_negative(p + "f_bound", f_bound);
  require(b_true == params.eso.b0 || f_bound > 0.0, p + "f_bound", f_bound,
          "> 0 when b_true (" + format_number(b_true) + ") differs from b0 (" +
              format_number(params.eso.b0) + "): the loop then depends on f itself");
  for (int i = 0; i < 3; ++i) {
    require_positive(p + "basin_half_widths[" + std::to_string(i) + "]", basin_half_widths[i]);
    require_positive(p + "divergence_bound[" + std::to_string(i) + "]", divergence_bound[i]);
  }
  require(cells_per_axis >= 1 && cells_per_axis <= 64, p + "cells_per_axis", cells_per_axis,
          "in [1, 64]");
  require(remainder_cells_per_axis >= 1 && remainder_cells_per_axis <= 64,
          p + "remainder_cells_per_axis", remainder_cells_per_axis, "in [1, 64]");
  require(max_iterations >= 1 && max_iterations <= 1000000, p + "max_iterations", max_iterations,
          "in [1, 1000000]");
  require(stop_relative > 0.0 && stop_relative < 1.0, p + "stop_relative", stop_relative,
          "in (0, 1)");
  require(max_ultimate_rounds >= 1 && max_ultimate_rounds <= 1000, p + "max_ultimate_rounds",
          max_ultimate_rounds, "in [1, 1000]");
  require_in_range(p + "inflation", inflation, 0.0, 10.0);
  require(basin_retries >= 0 && basin_retries <= 20, p + "basin_retries", basin_retries,
          "in [0, 20]");
  require(basin_retry_factor > 0.0 && basin_retry_factor < 1.0, p + "basin_retry_factor",
          basin_retry_factor, "in (0, 1)");
  require(max_ultimate_samples >= 1 && max_ultimate_samples <= 10000000, p + "max_ultimate_samples",
          max_ultimate_samples, "in [1, 10000000]");
}

InnerLoopInvariantResult certify_inner_loop_invariant(const InnerLoopInvariantOptions& o) {
  o.validate();
  InnerLoopGainBox box;
  box.params = o.params.cast<Interval>();
  box.b_true = Interval(o.b_true);
  box.sample_period_s = Interval(o.sample_period_s);
  return certify_inner_loop_invariant(o, box);
}

InnerLoopInvariantResult certify_inner_loop_invariant(const InnerLoopInvariantOptions& o,
                                                      const InnerLoopGainBox& box) {
  o.validate();
  if (!(box.sample_period_s.lo() > 0.0) || !(box.b_true.lo() > 0.0) ||
      !(box.params.eso.b0.lo() > 0.0) || !(box.params.eso.delta1.lo() > 0.0) ||
      !(box.params.nlsef.delta2.lo() > 0.0) || !box.params.eso.alpha.degenerate() ||
      !box.params.nlsef.sigma1.degenerate()) {
    throw InvalidInput(
        "invariant: the gain box needs T, b, b0, delta1, delta2 > 0 and fixed exponents alpha, "
        "sigma1");
  }
  const bool exact_b0 = box.b_true.degenerate() && box.params.eso.b0.degenerate() &&
                        box.b_true.lo() == box.params.eso.b0.lo();
  if (!exact_b0 && !(o.f_bound > 0.0)) {
    throw InvalidInput("invariant.f_bound = " + format_number(o.f_bound) +
                       ": must be > 0 unless b and b0 are one fixed value (the loop then depends "
                       "on f itself)");
  }
  const auto start = std::chrono::steady_clock::now();
  InnerLoopInvariantResult r;
  const auto finish = [&](Verdict v, std::string reason) {
    r.verdict = v;
    r.reason = std::move(reason);
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };

  Context c;
  c.loop.params = box.params;
  c.loop.b_true = box.b_true;
  c.loop.period = box.sample_period_s;
  c.loop.omega_bound = o.omega_bound;
  c.loop.v_dot_bound = o.v_dot_bound;
  // With b = b0 (one fixed value), F does not depend on f: the point f = 0 stands for every f.
  c.loop.f_bound = exact_b0 ? 0.0 : o.f_bound;
  c.cells_per_axis = o.cells_per_axis;
  c.remainder_cells_per_axis = o.remainder_cells_per_axis;

  // 1. The linear part at the origin (a point: every fal on its linear branch).
  const IVec3 origin{Interval(0.0), Interval(0.0), Interval(0.0)};
  const IInputs P0{Interval(0.0), Interval(0.0), Interval(0.0), Interval(0.0)};
  const Jacobian J0 = jacobian(c.loop, origin, P0);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) c.A_mid[i][j] = J0.x[i][j].mid();
    for (int k = 0; k < 4; ++k) c.G_mid[i][k] = J0.p[i][k].mid();
  }
  r.linear_map = c.A_mid;
  c.coords = eigen_coordinates(c.A_mid, r.eigenvalues_re, r.eigenvalues_im);
  for (std::size_t k = 0; k < r.eigenvalues_re.size(); ++k) {
    r.spectral_radius =
        std::max(r.spectral_radius, std::hypot(r.eigenvalues_re[k], r.eigenvalues_im[k]));
  }
  r.coordinates = c.coords.H;

  if (r.spectral_radius >= 1.0) {
    const Interval p_minus = characteristic(J0.x, -1.0), p_plus = characteristic(J0.x, 1.0);
    std::string why = "the linear part at the origin is not Schur stable (spectral radius " +
                      format_number(r.spectral_radius) + ")";
    if (p_minus.lo() > 0.0) why += "; det(-I - A) > 0 proves a real eigenvalue below -1";
    if (p_plus.hi() < 0.0) why += "; det(I - A) < 0 proves a real eigenvalue above 1";
    if (refute(o, c, r)) return finish(Verdict::kFalsified, why + "; " + divergence_words(r));
    return finish(Verdict::kUndecided,
                  why + ", but no validated trajectory left the divergence bound");
  }

  // 2-4. The invariant set and the basin: the plain iteration Q_{k+1} = Q'(Q_k) from the
  // basin box encloses F^k(basin); each nested step Q_{k+1} <= Q_k certifies S(Q_{k+1}) and
  // that the basin is inside it from sample k + 1 on. It stops when no radius shrinks by
  // more than stop_relative (the ultimate bound below does the fine work).
  // A basin too large for the eigen-coordinates (the Jacobian over it too far from A) makes
  // the enclosures grow; the iteration is then retried from the basin shrunk by
  // basin_retry_factor, up to basin_retries times, and the basin shown is reported.
  Radii certified{};
  bool have_certified = false;
  Vec3 basin = o.basin_half_widths;
  for (int attempt = 0; attempt <= o.basin_retries && !have_certified; ++attempt) {
    if (attempt > 0) {
      for (double& b : basin) b *= o.basin_retry_factor;
    }
    r.basin_half_widths = basin;
    Radii Q = radii_of_box(c.coords, basin);
    for (int it = 0; it < o.max_iterations; ++it) {
      if (interrupt_requested()) return finish(Verdict::kUndecided, "interrupted");
      const Pass p = image_pass(c, Q);
      ++r.iterations;
      r.cells += p.cells;
      if (!p.finite) break;
      const Radii Qn = p.radii;
      const Radii Q_before = Q;
      if (all_le(Qn, Q)) {
        certified = Qn;
        have_certified = true;
        r.basin_samples = it + 1;
        double shrink = 0.0;
        for (int i = 0; i < 6; ++i) shrink = std::max(shrink, (Q[i] - Qn[i]) / Q[i]);
        if (shrink < o.stop_relative) break;
      }
      // A radius that grew is inflated past its image (still an enclosure of F^k(basin)), so
      // that a sequence climbing to its fixed point from below overshoots it and then nests.
      Q = Qn;
      if (!all_le(Qn, Q_before)) {
        for (int i = 0; i < 6; ++i) {
          if (Qn[i] > Q_before[i]) Q[i] = (Interval(Qn[i]) * Interval(1.0 + o.inflation)).hi();
        }
      }
      bool blown = false;
      for (int i = 0; i < 6; ++i) blown = blown || !(Q[i] < 1e30);
      if (blown) break;
    }
  }
  if (!have_certified) {
    if (refute(o, c, r)) {
      return finish(Verdict::kFalsified, "no invariant set: " + divergence_words(r));
    }
    return finish(Verdict::kUndecided,
                  "the image enclosure of the basin box never fell inside it (" +
                      std::to_string(r.iterations) + " iterations)");
  }
  for (int i = 0; i < 3; ++i) {
    r.radii[i] = certified[i];
    r.half_widths[i] = certified[3 + i];
  }
  r.invariant_bounds = set_bounds(c.coords, certified);

  // 5. The ultimate bound, in rounds: E_0 = S; on E_r (every trajectory from S is in it from
  // sample K_r on) the remainder φ and the series bound u_{r+1}; E_{r+1} = E_r ∩ {|x| <= u},
  // K_{r+1} = K_r + N. A smaller E has a smaller φ, down to 0 where fal is linear.
  Radii E = certified;
  r.ultimate_bounds = r.invariant_bounds;
  for (int round = 0; round < o.max_ultimate_rounds; ++round) {
    if (interrupt_requested()) return finish(Verdict::kUndecided, "interrupted");
    const Pass rem = remainder_pass(c, E);
    ++r.iterations;
    r.cells += rem.cells;
    if (!rem.finite) break;
    if (round == 0) r.remainder_bounds = rem.remainder;
    long n_max = 0;
    bool shrunk = false;
    Vec3 u = r.ultimate_bounds;
    for (int i = 0; i < 3; ++i) {
      const auto [h, n] = ultimate_bound(c, E, rem.remainder, i, o.max_ultimate_samples);
      n_max = std::max(n_max, n);
      if (h < u[i] * (1.0 - o.stop_relative)) {
        u[i] = h;
        shrunk = true;
      }
    }
    if (!shrunk) break;
    r.ultimate_bounds = u;
    r.ultimate_samples += n_max;
    r.ultimate_rounds = round + 1;
    for (int i = 0; i < 3; ++i) E[3 + i] = std::min(E[3 + i], u[i]);
  }

  std::string why =
      "S = {x : |(H x)_i| <= R_i, |x_i| <= B_i} is mapped into itself under every admissible "
      "disturbance (interval-enclosed image, " +
      std::to_string(r.cells) + " cells)";
  return finish(Verdict::kCertified, why);
}

}  // namespace qc
