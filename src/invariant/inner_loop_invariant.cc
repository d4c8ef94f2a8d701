// SPDX-License-Identifier: MIT
#include "quadcert/invariant/inner_loop_invariant.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/interval.h"
#include "quadcert/core/interval_jet.h"
#include "quadcert/core/mpfi_interval.h"
#include "quadcert/loops/inner_loop_error_map.h"
#include "quadcert/model/fal_jet.h"

namespace qc {

namespace {

constexpr std::size_t kJetSize = 8;  // 3 errors, 4 inputs and the re-seeded torque
constexpr std::size_t kTorqueVariable = 7;
// The image enclosures are templates of the interval type I: qc::Interval for the certifier,
// qc::MpfiInterval for its recheck (recheck_inner_loop_invariant), one code for both.
template <class I>
using JetOf = IntervalJet<kJetSize, I>;
template <class I>
using Vec3Of = std::array<I, 3>;
template <class I>
using Mat3Of = std::array<Vec3Of<I>, 3>;
template <class I>
using InputsOf = std::array<I, 4>;
using IVec3 = Vec3Of<Interval>;
using IMat3 = Mat3Of<Interval>;
using IInputs = InputsOf<Interval>;
using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;

/// [lo, hi] on interval type I; an MPFI interval at the computation's precision `bits` (the
/// bounds are doubles, exact at any precision).
template <class I>
I make_interval(double lo, double hi, long bits) {
  if constexpr (std::is_same_v<I, MpfiInterval>) {
    return MpfiInterval(lo, hi, bits);
  } else {
    (void)bits;
    return I(lo, hi);
  }
}

/// The largest and the smallest |x| over an interval (from its outward-rounded bounds).
template <class I>
double mag_of(const I& x) {
  return std::max(-x.lo(), x.hi());
}
template <class I>
double mig(const I& x) {
  return x.lo() > 0.0 ? x.lo() : (x.hi() < 0.0 ? -x.hi() : 0.0);
}

/// a ∩ b, or nothing when they are disjoint.
template <class I>
std::optional<I> intersect_of(const I& a, const I& b, long bits) {
  const double lo = std::max(a.lo(), b.lo()), hi = std::min(a.hi(), b.hi());
  if (!(lo <= hi)) return std::nullopt;
  return make_interval<I>(lo, hi, bits);
}

template <class I>
I dot(const Vec3Of<I>& a, const Vec3Of<I>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

template <class I>
Vec3Of<I> mul(const Mat3Of<I>& m, const Vec3Of<I>& x) {
  return {dot(m[0], x), dot(m[1], x), dot(m[2], x)};
}

template <class I>
Mat3Of<I> mul(const Mat3Of<I>& a, const Mat3Of<I>& b) {
  Mat3Of<I> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  }
  return r;
}

template <class I>
Mat3Of<I> to_interval(const Mat3& m) {
  Mat3Of<I> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i][j] = I(m[i][j]);
  }
  return r;
}

/// Cell i of m of [-R, R]: [-R + 2iR/m, -R + 2(i+1)R/m], the first starting at -R and the last
/// ending at R exactly, neighbours sharing a bound computed once: the cells cover [-R, R].
template <class I>
I grid_cell(double R, int m, int i, long bits) {
  const double lo = i == 0 ? -R : -R + 2.0 * R * i / m;
  const double hi = i == m - 1 ? R : -R + 2.0 * R * (i + 1) / m;
  return make_interval<I>(lo, hi, bits);
}

/// Calls visit(cell) for every cell of the m³ grid of the box |y_j| <= h_j.
template <class I, class Visit>
void for_each_grid_cell(const Vec3& h, int m, long bits, Visit visit) {
  for (int i0 = 0; i0 < m; ++i0) {
    for (int i1 = 0; i1 < m; ++i1) {
      for (int i2 = 0; i2 < m; ++i2) {
        visit(Vec3Of<I>{grid_cell<I>(h[0], m, i0, bits), grid_cell<I>(h[1], m, i1, bits),
                        grid_cell<I>(h[2], m, i2, bits)});
      }
    }
  }
}

/// The gains that can be variables of the jets (the mean-value form in the gains): the ESO's
/// β1, β2, b0, the NLSEF's α1, the plant's b and the period T. The breakpoints δ1, δ2 stay
/// interval constants (model/fal_jet.h's fal has no derivative in δ) and the exponents are
/// fixed values.
enum GainSlot { kGainBeta1 = 0, kGainBeta2, kGainB0, kGainAlpha1, kGainB, kGainPeriod, kGainSlots };
/// At most this many gains of a box are variables (the widest, relative to their midpoint);
/// the others stay interval constants, which is sound, only wider.
constexpr std::size_t kGainVariables = 4;
constexpr std::size_t kGainJetSize = kGainVariables + 1;  // the gains and the re-seeded torque
constexpr std::size_t kGainTorqueVariable = kGainVariables;
// The refutation's sensitivity jet: 3 errors, the gains and the torque (inputs are points).
constexpr std::size_t kSensJetSize = 3 + kGainVariables + 1;
constexpr std::size_t kSensTorqueVariable = 3 + kGainVariables;

template <class S>
S& gain_of(AdrcAxisParamsOf<S>& g, S& b, S& T, int slot) {
  switch (slot) {
    case kGainBeta1:
      return g.eso.beta1;
    case kGainBeta2:
      return g.eso.beta2;
    case kGainB0:
      return g.eso.b0;
    case kGainAlpha1:
      return g.nlsef.alpha1;
    case kGainB:
      return b;
    default:
      return T;
  }
}

/// The loop with its gains as intervals (points here; boxes for a region certifier).
template <class I>
struct Loop {
  AdrcAxisParamsOf<I> params;
  I b_true, period;
  /// The mean-value form in the gains: gain_slot[q] (a GainSlot, or -1) is variable q of the
  /// gain jets, over its box value in params/b_true/period; the centre's gains are the box's
  /// with each variable at its midpoint θ̂_q (a double, exact on every I), and dtheta[q] =
  /// Θ_q − θ̂_q. n_gains = 0 at a point.
  std::array<int, kGainVariables> gain_slot{-1, -1, -1, -1};
  std::size_t n_gains = 0;
  AdrcAxisParamsOf<I> centre_params;
  I centre_b_true, centre_period;
  std::array<I, kGainVariables> dtheta{};
  double omega_bound = 0.0, v_dot_bound = 0.0, f_bound = 0.0;
  long bits = MpfiInterval::kDoublePrecisionBits;  ///< precision of MPFI intervals made here
  double period_hi() const { return period.hi(); }
  /// The inputs' ranges: f, Δv, and the box of (Δf, ΔI) (the jet's variables need ranges;
  /// their contribution is bounded by the exact support function instead).
  InputsOf<I> input_box() const {
    const double T = period_hi();
    const double dv = (I(v_dot_bound) * I(T)).hi();
    const double df = (I(omega_bound) * I(T)).hi();
    const double di = (I(omega_bound) * square(I(T)) / I(2.0)).hi();
    return {make_interval<I>(-f_bound, f_bound, bits), make_interval<I>(-dv, dv, bits),
            make_interval<I>(-df, df, bits), make_interval<I>(-di, di, bits)};
  }
};

/// The error map's Jacobian enclosure over X × P (rows: ζ', e1', e2'; columns: 3 errors,
/// 4 inputs).
template <class I>
struct Jacobian {
  Mat3Of<I> x;
  std::array<std::array<I, 4>, 3> p;
};

template <class I>
Jacobian<I> jacobian(const Loop<I>& loop, const Vec3Of<I>& X, const InputsOf<I>& P) {
  using Jet = JetOf<I>;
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
  Jacobian<I> J;
  for (int i = 0; i < 3; ++i) {
    const I dF_du = y[i].derivative(kTorqueVariable);
    for (int j = 0; j < 3; ++j) J.x[i][j] = y[i].derivative(j) + dF_du * u.derivative(j);
    for (int j = 0; j < 4; ++j) J.p[i][j] = y[i].derivative(3 + j) + dF_du * u.derivative(3 + j);
  }
  return J;
}

template <class I>
Vec3Of<I> image(const Loop<I>& loop, const Vec3Of<I>& X, const InputsOf<I>& P) {
  return inner_loop_error_map<I>(loop.params, loop.b_true, loop.period, X, P);
}

/// F at the gains' centre θ̂ (the box's other gains as they are).
template <class I>
Vec3Of<I> centre_image(const Loop<I>& loop, const Vec3Of<I>& X, const InputsOf<I>& P) {
  return inner_loop_error_map<I>(loop.centre_params, loop.centre_b_true, loop.centre_period, X, P);
}

/// F(x̂, p) over the gain box and its derivative in the gain variables there, for a point
/// (or thin) x̂ and p: value = the plain interval enclosure of F(x̂, p, Θ), d[i][q] ⊇
/// ∂F_i/∂θ_q over Θ (the torque re-seeded as in jacobian()).
template <class I>
struct GainJet {
  Vec3Of<I> value;
  std::array<std::array<I, kGainVariables>, 3> d{};
};

template <class I>
GainJet<I> gain_jet(const Loop<I>& loop, const Vec3Of<I>& x, const InputsOf<I>& p) {
  if (loop.n_gains == 0) return {image(loop, x, p), {}};  // a point: the plain enclosure
  using Jet = IntervalJet<kGainJetSize, I>;
  AdrcAxisParamsOf<Jet> g = loop.params.template cast<Jet>();
  Jet b(loop.b_true), T(loop.period);
  for (std::size_t q = 0; q < loop.n_gains; ++q) {
    Jet& v = gain_of(g, b, T, loop.gain_slot[q]);
    v = Jet::variable(v.value(), q);
  }
  InnerLoopErrorStepOf<Jet> step(g, b, T, {Jet(x[0]), Jet(x[1]), Jet(x[2])},
                                 {Jet(p[0]), Jet(p[1]), Jet(p[2]), Jet(p[3])});
  const Jet u = step.torque();
  const InnerLoopErrorsOf<Jet> y = step.finish(Jet::variable(u.value(), kGainTorqueVariable));
  GainJet<I> r;
  for (int i = 0; i < 3; ++i) {
    r.value[i] = y[i].value();
    const I dF_du = y[i].derivative(kGainTorqueVariable);
    for (std::size_t q = 0; q < loop.n_gains; ++q) {
      r.d[i][q] = y[i].derivative(q) + dF_du * u.derivative(q);
    }
  }
  return r;
}

/// The enclosure of {row·F(x̂, p, θ) : θ ∈ Θ} by the mean-value form in the gains,
/// row·F(x̂, p, θ̂) + Σ_q (row·∂F/∂θ_q)(x̂, p, Θ)·(Θ_q − θ̂_q), intersected with the plain
/// enclosure row·F(x̂, p, Θ) (both contain the set; at a point they coincide).
template <class I>
I centre_row(const Loop<I>& loop, const Vec3Of<I>& row, const Vec3Of<I>& Fc, const GainJet<I>& gj) {
  const I plain = dot(row, gj.value);
  if (loop.n_gains == 0) return plain;
  I mv = dot(row, Fc);
  for (std::size_t q = 0; q < loop.n_gains; ++q) {
    mv += (row[0] * gj.d[0][q] + row[1] * gj.d[1][q] + row[2] * gj.d[2][q]) * loop.dtheta[q];
  }
  const double lo = std::max(plain.lo(), mv.lo()), hi = std::min(plain.hi(), mv.hi());
  if (!(lo <= hi)) return mv;  // cannot happen in exact arithmetic; either is an enclosure
  return make_interval<I>(lo, hi, loop.bits);
}

/// ∫_0^T |a + b·τ| dτ (upper bound) in interval type I (abs_linear_integral_upper's body).
template <class I>
double abs_linear_integral_upper_of(double a, double b, double T) {
  const I A(a), B(b), Ti(T);
  const I e = A + B * Ti;  // the integrand at τ = T
  const I same = abs(A * Ti + B * square(Ti) / I(2.0));
  // |a + bτ| <= |a| + |b|τ: always an upper bound (and the value when b = 0).
  const double triangle = (abs(A) * Ti + abs(B) * square(Ti) / I(2.0)).hi();
  if (b == 0.0) return triangle;
  const bool certainly_same = (a >= 0.0 && e.lo() >= 0.0) || (a <= 0.0 && e.hi() <= 0.0);
  if (certainly_same) return std::min(triangle, same.hi());
  // The integrand changes sign at τ0 = -a/b in (0, T): two triangles, (a² + (a + bT)²)/(2|b|).
  const I opposite = (square(A) + square(e)) / (I(2.0) * abs(B));
  const bool certainly_opposite = (a > 0.0 && e.hi() < 0.0) || (a < 0.0 && e.lo() > 0.0);
  if (certainly_opposite) return std::min(triangle, opposite.hi());
  return std::min(triangle, std::max(same.hi(), opposite.hi()));
}

/// W·max over the corners of (a, b) of ∫_0^T |a + b τ| dτ (convex in (a, b)).
template <class I>
double omega_support(const I& a, const I& b, double T, double W) {
  double m = 0.0;
  for (double av : {a.lo(), a.hi()}) {
    for (double bv : {b.lo(), b.hi()}) {
      m = std::max(m, abs_linear_integral_upper_of<I>(av, bv, T));
    }
  }
  return (I(W) * I(m)).hi();
}

/// The coordinates y = H·x and an enclosure of the exact H^-1.
template <class I>
struct Coordinates {
  Mat3 H{};
  Mat3Of<I> H_i{}, H_inv{};
};

/// The coordinates of H with the enclosure of H^-1 from V ≈ H^-1:
/// H^-1 = V (I - E)^-1 with E = I - H·V: |H^-1 - V| <= ‖V‖·e/(1 - e), e = ‖E‖ (max norms).
template <class I>
Coordinates<I> coordinates_from(const Mat3& H, const Mat3& V, long bits) {
  Coordinates<I> c;
  c.H = H;
  c.H_i = to_interval<I>(H);
  const Mat3Of<I> Vi = to_interval<I>(V);
  const Mat3Of<I> HV = mul(c.H_i, Vi);
  I e(0.0), vn(0.0);
  for (int i = 0; i < 3; ++i) {
    I row(0.0), vrow(0.0);
    for (int j = 0; j < 3; ++j) {
      row += abs(I(i == j ? 1.0 : 0.0) - HV[i][j]);
      vrow += abs(Vi[i][j]);
    }
    e = max(e, row);
    vn = max(vn, vrow);
  }
  if (!(e.hi() < 0.5)) throw NumericalFailure("invariant set: eigenvectors too ill-conditioned");
  const double pad = (vn * I(e.hi()) / (I(1.0) - I(e.hi()))).hi();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) c.H_inv[i][j] = Vi[i][j] + make_interval<I>(-pad, pad, bits);
  }
  return c;
}

/// Real (Jordan) eigenvectors of `a` as the columns of V, each scaled to max-norm 1; H = V^-1.
Coordinates<Interval> eigen_coordinates(const Mat3& a, std::vector<double>& re,
                                        std::vector<double>& im) {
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
  Mat3 H{}, Vm{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      H[i][j] = Hd(i, j);
      Vm[i][j] = V(i, j);
    }
  }
  return coordinates_from<Interval>(H, Vm, MpfiInterval::kDoublePrecisionBits);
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

template <class I>
struct Context {
  Loop<I> loop;
  Coordinates<I> coords;
  Mat3 A_mid{};
  std::array<std::array<double, 4>, 3> G_mid{};
  int cells_per_axis = 4;
  int remainder_cells_per_axis = 16;
  long bits() const { return loop.bits; }
};

/// The bound on |row · F(x, p)| from a mean-value form: `center` = row·F(x̂, 0), `lin` =
/// row·J·(x - x̂) and the input coefficients row·∂F/∂p.
template <class I>
double row_bound(const I& center, const I& lin, const std::array<I, 4>& hp, const InputsOf<I>& P,
                 double T, double W) {
  const I s = center + lin + hp[kInputF] * P[kInputF] + hp[kInputDeltaV] * P[kInputDeltaV];
  return (I(mag_of(s)) + I(omega_support(hp[kInputDeltaF], hp[kInputDeltaI], T, W))).hi();
}

template <class I>
Vec3Of<I> midpoints(const Vec3Of<I>& X) {
  return {I(X[0].mid()), I(X[1].mid()), I(X[2].mid())};
}

template <class I>
Pass image_pass(const Context<I>& c, const Radii& Q) {
  const int m = c.cells_per_axis;
  const long bits = c.bits();
  const InputsOf<I> P = c.loop.input_box();
  const InputsOf<I> P0{I(0.0), I(0.0), I(0.0), I(0.0)};
  const double T = c.loop.period_hi();
  const double W = c.loop.omega_bound;
  const Vec3Of<I> Bbox{make_interval<I>(-Q[3], Q[3], bits), make_interval<I>(-Q[4], Q[4], bits),
                       make_interval<I>(-Q[5], Q[5], bits)};
  Pass out;
  try {
    for_each_grid_cell<I>({Q[0], Q[1], Q[2]}, m, bits, [&](const Vec3Of<I>& Y) {
      const Vec3Of<I> X = mul(c.coords.H_inv, Y);
      // The cell's part of S: X ∩ B (empty: no state of S in this cell).
      // When B contains X (its outward-rounded bounds inside B's), Xb is X itself and the
      // error rows below reuse the eigen rows' Jacobian over X.
      Vec3Of<I> Xb;
      bool clipped = false;
      for (int i = 0; i < 3; ++i) {
        clipped = clipped || X[i].lo() < Bbox[i].lo() || X[i].hi() > Bbox[i].hi();
      }
      if (!clipped) {
        Xb = X;
      } else {
        for (int i = 0; i < 3; ++i) {
          auto x = intersect_of(X[i], Bbox[i], bits);
          if (!x) return;
          Xb[i] = std::move(*x);
        }
      }
      ++out.cells;
      // Eigen-coordinates: y' ∈ H F(x̂) + (H J(X) H^-1)(Y - ŷ) + inputs, x̂ = H^-1 ŷ.
      const Vec3Of<I> yc = midpoints(Y);
      const Vec3Of<I> dY{Y[0] - yc[0], Y[1] - yc[1], Y[2] - yc[2]};
      // The centre's image over the gain box: H·F(x̂, 0, θ̂) + (H·∂F/∂θ(x̂, 0, Θ))·(Θ − θ̂)
      // (centre_row), then the errors' and inputs' part with J over X × P × Θ.
      const Jacobian<I> J = jacobian(c.loop, X, P);
      const Vec3Of<I> xc = mul(c.coords.H_inv, yc);
      const Vec3Of<I> Fc = centre_image(c.loop, xc, P0);
      const GainJet<I> gj = gain_jet(c.loop, xc, P0);
      const Mat3Of<I> M = mul(mul(c.coords.H_i, J.x), c.coords.H_inv);
      for (int i = 0; i < 3; ++i) {
        std::array<I, 4> hp;
        for (int k = 0; k < 4; ++k) {
          hp[k] = c.coords.H_i[i][0] * J.p[0][k] + c.coords.H_i[i][1] * J.p[1][k] +
                  c.coords.H_i[i][2] * J.p[2][k];
        }
        const I HFc = centre_row(c.loop, c.coords.H_i[i], Fc, gj);
        out.radii[i] = std::max(out.radii[i], row_bound(HFc, dot(M[i], dY), hp, P, T, W));
      }
      // The errors themselves: x' ∈ F(x̂b, Θ) + J(Xb)(Xb - x̂b) + inputs, x̂b the centre of Xb
      // (any point of the convex Xb will do: unclipped, the eigen rows' x̂ = H^-1 ŷ, which lies
      // in X, and its images are reused).
      const Vec3Of<I> xcb = clipped ? midpoints(Xb) : xc;
      const Vec3Of<I> dXb{Xb[0] - xcb[0], Xb[1] - xcb[1], Xb[2] - xcb[2]};
      const Jacobian<I> Jb = clipped ? jacobian(c.loop, Xb, P) : J;
      const Vec3Of<I> Fb = clipped ? centre_image(c.loop, xcb, P0) : Fc;
      const GainJet<I> gjb = clipped ? gain_jet(c.loop, xcb, P0) : gj;
      for (int i = 0; i < 3; ++i) {
        Vec3Of<I> e{I(0.0), I(0.0), I(0.0)};
        e[i] = I(1.0);
        const I Fbi = centre_row(c.loop, e, Fb, gjb);
        out.radii[3 + i] =
            std::max(out.radii[3 + i], row_bound(Fbi, dot(Jb.x[i], dXb), Jb.p[i], P, T, W));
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
Pass remainder_pass(const Context<Interval>& c, const Radii& Q) {
  const int m = c.remainder_cells_per_axis;
  const IInputs P = c.loop.input_box();
  const IInputs P0{Interval(0.0), Interval(0.0), Interval(0.0), Interval(0.0)};
  const IMat3 Ai = to_interval<Interval>(c.A_mid);
  Pass out;
  try {
    for_each_grid_cell<Interval>({Q[3], Q[4], Q[5]}, m, c.bits(), [&](const IVec3& X) {
      const IVec3 Y = mul(c.coords.H_i, X);
      bool outside = false;
      for (int i = 0; i < 3; ++i) outside = outside || mig(Y[i]) > Q[i];
      if (outside) return;
      ++out.cells;
      const IVec3 xc = midpoints(X);
      const IVec3 dX{X[0] - xc[0], X[1] - xc[1], X[2] - xc[2]};
      const Jacobian<Interval> J = jacobian(c.loop, X, P);
      const IVec3 Fp = centre_image(c.loop, xc, P0);
      const GainJet<Interval> gj = gain_jet(c.loop, xc, P0);
      const IVec3 AXc = mul(Ai, xc);
      for (int i = 0; i < 3; ++i) {
        IVec3 e{Interval(0.0), Interval(0.0), Interval(0.0)};
        e[i] = Interval(1.0);
        Interval phi = centre_row(c.loop, e, Fp, gj) - AXc[i];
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

/// One sample of a box in the eigen-coordinates by the mean-value form, with the inputs P
/// (point values): the enclosure of a point trajectory grows like the trajectory, not like
/// ρ(|A|)^k.
IVec3 propagate_box(const Context<Interval>& c, const IVec3& Y, const IInputs& P) {
  const IVec3 yc = midpoints(Y);
  const IVec3 dY{Y[0] - yc[0], Y[1] - yc[1], Y[2] - yc[2]};
  const Jacobian<Interval> J = jacobian(c.loop, mul(c.coords.H_inv, Y), P);
  const IVec3 HFc = mul(c.coords.H_i, image(c.loop, mul(c.coords.H_inv, yc), P));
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
template <class I>
Vec3 set_bounds(const Coordinates<I>& c, const Radii& Q) {
  Vec3 b{};
  for (int i = 0; i < 3; ++i) {
    I s(0.0);
    for (int j = 0; j < 3; ++j) s += I(mag_of(c.H_inv[i][j])) * I(Q[j]);
    b[i] = std::min(s.hi(), Q[3 + i]);
  }
  return b;
}

/// Q covering the box |x_j| <= w_j: Q_i = Σ_j |H_ij|·w_j (upper bound), Q_{3+i} = w_i.
template <class I>
Radii radii_of_box(const Coordinates<I>& c, const Vec3& w) {
  Radii r{};
  for (int i = 0; i < 3; ++i) {
    I s(0.0);
    for (int j = 0; j < 3; ++j) s += I(std::fabs(c.H[i][j])) * I(w[j]);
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
std::pair<double, long> ultimate_bound(const Context<Interval>& c, const Radii& Q, const Vec3& phi,
                                       int i, int max_samples) {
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

/// The gains at the centre of the box (the double runs that find a refutation's exit sample).
AdrcAxisParams centre_params(const AdrcAxisParamsOf<Interval>& p) {
  AdrcAxisParams g;
  g.eso.beta1 = p.eso.beta1.mid();
  g.eso.beta2 = p.eso.beta2.mid();
  g.eso.b0 = p.eso.b0.mid();
  g.eso.delta1 = p.eso.delta1.mid();
  g.eso.alpha = p.eso.alpha.mid();
  g.nlsef.alpha1 = p.nlsef.alpha1.mid();
  g.nlsef.delta2 = p.nlsef.delta2.mid();
  g.nlsef.sigma1 = p.nlsef.sigma1.mid();
  g.outer.kp = p.outer.kp.mid();
  g.outer.td = p.outer.td.mid();
  return g;
}

/// The inputs of sample k of a refutation trajectory (refute_inner_loop_bound's header) as
/// functions of the period T, p = (c_f·T, c_v·T, c_w·T, c_w·T²/2): none (kind 0), or ω = +W
/// and v' = +V' held from 0 (kind 1) with ω = 0 from the first sample after which |f| would
/// exceed D when f matters (b ≠ b0), decided at the box's largest T so that |f| <= D for every
/// T of the box (f[k] = c_f·T, c_f = W·(samples with ω = W so far)). The inputs are those of an
/// admissible disturbance for every T of the box, the same schedule in the double run and in
/// the enclosures. `held` counts the samples with ω = W so far, updated here.
struct RefutationInputs {
  Interval c_f{0.0};  ///< W·held, enclosed (f[k] = W·T·held exactly for the disturbance)
  double c_v = 0.0, c_w = 0.0;
  /// On an interval scalar or a jet: enclosures of the exact inputs.
  template <class S>
  std::array<S, 4> at(const S& T) const {
    return {S(S(c_f) * T), S(S(c_v) * T), S(S(c_w) * T), S(S(0.5 * c_w) * T * T)};
  }
  /// In double (the run that finds the exit sample; not part of the proof).
  std::array<double, 4> at(double T) const {
    return {c_f.mid() * T, c_v * T, c_w * T, 0.5 * c_w * T * T};
  }
};

RefutationInputs refutation_inputs(int kind, const Loop<Interval>& L, bool f_matters, long& held) {
  if (kind == 0) return {};
  const double W = L.omega_bound;
  const Interval T_hi(L.period.hi());
  bool hold = true;
  if (f_matters) {
    // |f[k+1]| = (held + 1)·W·T <= D for every T <= T_hi, else ω = 0 from here on.
    hold = (Interval(double(held + 1)) * Interval(W) * T_hi).hi() <= L.f_bound;
  }
  RefutationInputs p;
  p.c_f = Interval(double(held)) * Interval(W);
  p.c_v = L.v_dot_bound;
  p.c_w = hold ? W : 0.0;
  if (hold) ++held;
  return p;
}

/// The Jacobians of F in the errors and in the gain variables over X × {p} × Θ (p a point),
/// for the refutation's sensitivity (the torque re-seeded as in jacobian()).
struct SensitivityJacobian {
  IMat3 x;
  std::array<std::array<Interval, kGainVariables>, 3> g{};
};

SensitivityJacobian sensitivity_jacobian(const Loop<Interval>& loop, const IVec3& X,
                                         const RefutationInputs& inputs) {
  using Jet = IntervalJet<kSensJetSize, Interval>;
  AdrcAxisParamsOf<Jet> g = loop.params.template cast<Jet>();
  Jet b(loop.b_true), T(loop.period);
  for (std::size_t q = 0; q < loop.n_gains; ++q) {
    Jet& v = gain_of(g, b, T, loop.gain_slot[q]);
    v = Jet::variable(v.value(), 3 + q);
  }
  InnerLoopErrorStepOf<Jet> step(
      g, b, T, {Jet::variable(X[0], 0), Jet::variable(X[1], 1), Jet::variable(X[2], 2)},
      inputs.at(T));  // the inputs' dependence on T included
  const Jet u = step.torque();
  const InnerLoopErrorsOf<Jet> y = step.finish(Jet::variable(u.value(), kSensTorqueVariable));
  SensitivityJacobian J;
  for (int i = 0; i < 3; ++i) {
    const Interval dF_du = y[i].derivative(kSensTorqueVariable);
    for (int j = 0; j < 3; ++j) J.x[i][j] = y[i].derivative(j) + dF_du * u.derivative(j);
    for (std::size_t q = 0; q < loop.n_gains; ++q) {
      J.g[i][q] = y[i].derivative(3 + q) + dF_du * u.derivative(3 + q);
    }
  }
  return J;
}

/// Samples after the centre's exit sample at which a refutation's enclosure is also tried
/// (measured on 544 boxes of the betas preset's size with β1 in [1700, 2800]: 50 refuted at 0
/// extra samples, 160 at 20, 200 and 2000).
constexpr long kRefutationExtraSamples = 20;

/// Step 6: the refutation trajectories of refute_inner_loop_bound (kinds 0 and 1), each
/// found in double at the centre of the box and validated over the whole box; fills the
/// divergence_* fields of the first one whose enclosure leaves the bound, and returns true.
bool refute(const InnerLoopInvariantOptions& o, const Context<Interval>& c,
            InnerLoopInvariantResult& r) {
  const Loop<Interval>& L = c.loop;
  // The context at the gains' centre θ̂ (same coordinates): the point trajectory below.
  Context<Interval> centre = c;
  centre.loop.params = L.centre_params;
  centre.loop.b_true = L.centre_b_true;
  centre.loop.period = L.centre_period;
  centre.loop.n_gains = 0;
  const AdrcAxisParams g = centre_params(L.params);
  const double b_mid = L.b_true.mid(), T_mid = L.period.mid();
  const bool f_matters = L.f_bound > 0.0;
  for (int kind = 0; kind < 2; ++kind) {
    if (kind == 1 && o.omega_bound == 0.0 && o.v_dot_bound == 0.0) break;  // = kind 0 from 0
    const Vec3 x0{0.0, kind == 0 ? 1e-2 * o.basin_half_widths[1] : 0.0, 0.0};
    InnerLoopErrorsOf<double> x{x0[0], x0[1], x0[2]};
    long exit_k = -1;
    long held = 0;
    for (long k = 1; k <= o.max_refutation_samples && exit_k < 0; ++k) {
      const auto p = refutation_inputs(kind, L, f_matters, held).at(T_mid);
      x = inner_loop_error_map<double>(g, b_mid, T_mid, x, p);
      for (int i = 0; i < 3; ++i) {
        if (!(std::fabs(x[i]) <= o.divergence_bound[i])) exit_k = k;
      }
      if (!std::isfinite(x[0] + x[1] + x[2])) break;
    }
    if (exit_k < 0) continue;
    // The same trajectory enclosed over the box by the mean-value form in the gains:
    // x_k(θ) ∈ x_k(θ̂) + D_k·(Θ − θ̂), in eigen-coordinates. y_k(θ̂) = H·x_k(θ̂) is the point
    // gains' trajectory from the point x0, propagated by the mean-value form in the errors
    // (plain interval evaluation would widen by the dependency problem each sample), and
    // D_k ⊇ H·∂x_k/∂θ over Θ by the chain rule D_{k+1} = (H J_x H^-1)·D_k + H·J_θ, with J_x,
    // J_θ enclosed over the enclosure X_k of x_k(Θ) and over Θ (D_0 = 0: x0 is a point). The
    // verdict needs, at some sample from exit_k on, the enclosure wholly outside the bound; it
    // is checked up to `extra` samples after exit_k (the point trajectory's margin beyond the
    // bound grows while the sensitivity's share of the enclosure grows too).
    const long extra = std::min<long>(exit_k, kRefutationExtraSamples);
    // Two enclosures of the same trajectory, either of which proves the verdict: `constant`
    // (the gains as interval constants, the form before the gains were variables; measured
    // tighter over β boxes, whose gains enter once) and, over a box with gain variables, the
    // mean-value form in the gains (tighter over T boxes).
    const auto validate = [&](bool sensitivity, IVec3& X_found) -> long {
      const Context<Interval>& ctx = sensitivity ? centre : c;
      IVec3 Y = mul(c.coords.H_i, IVec3{Interval(x0[0]), Interval(x0[1]), Interval(x0[2])});
      std::array<std::array<Interval, kGainVariables>, 3> D{};
      for (auto& row : D) row.fill(Interval(0.0));
      const std::size_t n_gains = sensitivity ? L.n_gains : 0;
      const auto spread = [&](const IVec3& y) {
        IVec3 yb = y;
        for (int i = 0; i < 3; ++i) {
          for (std::size_t q = 0; q < n_gains; ++q) yb[i] += D[i][q] * L.dtheta[q];
        }
        return yb;
      };
      long held_v = 0;
      try {
        for (long k = 1; k <= exit_k + extra; ++k) {
          const RefutationInputs pk = refutation_inputs(kind, L, f_matters, held_v);
          const IInputs p = pk.at(ctx.loop.period);
          if (n_gains > 0) {
            const SensitivityJacobian S =
                sensitivity_jacobian(L, mul(c.coords.H_inv, spread(Y)), pk);
            const IMat3 M = mul(mul(c.coords.H_i, S.x), c.coords.H_inv);
            std::array<std::array<Interval, kGainVariables>, 3> Dn{};
            for (int i = 0; i < 3; ++i) {
              for (std::size_t q = 0; q < n_gains; ++q) {
                Interval v = c.coords.H_i[i][0] * S.g[0][q] + c.coords.H_i[i][1] * S.g[1][q] +
                             c.coords.H_i[i][2] * S.g[2][q];
                for (int j = 0; j < 3; ++j) v += M[i][j] * D[j][q];
                Dn[i][q] = v;
              }
            }
            D = Dn;
          }
          Y = propagate_box(ctx, Y, p);
          if (k < exit_k) continue;
          const IVec3 X = mul(c.coords.H_inv, spread(Y));
          bool finite = true;
          for (int i = 0; i < 3; ++i) finite = finite && std::isfinite(X[i].lo() + X[i].hi());
          if (!finite) return -1;
          for (int i = 0; i < 3; ++i) {
            if (mig(X[i]) > o.divergence_bound[i]) {
              X_found = X;
              return k;
            }
          }
        }
      } catch (const NumericalFailure&) {
      }
      return -1;
    };
    IVec3 X_found;
    long found = validate(false, X_found);
    if (found < 0 && L.n_gains > 0) found = validate(true, X_found);
    if (found < 0) continue;
    for (int i = 0; i < 3; ++i) r.divergence_reached_lo[i] = mig(X_found[i]);
    r.divergence_start = x0;
    r.divergence_samples = found;
    r.divergence_driven = kind == 1;
    return true;
  }
  return false;
}

/// The refutation's trajectory in words (the verdict's reason).
std::string divergence_words(const InnerLoopInvariantResult& r) {
  const std::string from = r.divergence_driven ? "0 with omega = +W and v' = +V' held"
                                               : "e1 = " + format_number(r.divergence_start[1]) +
                                                     " rad/s with no disturbance";
  return "the trajectory from " + from + " leaves the bound at sample " +
         std::to_string(r.divergence_samples) + " (interval-validated)";
}

/// Throws InvalidInput unless the box is one the certifier is defined on; returns whether b
/// and b0 are one fixed value (then F does not depend on f).
bool check_gain_box(const InnerLoopInvariantOptions& o, const InnerLoopGainBox& box) {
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
  return exact_b0;
}

/// The loop of a box on interval type I (MPFI at `bits`).
template <class I>
Loop<I> loop_of(const InnerLoopInvariantOptions& o, const InnerLoopGainBox& box, bool exact_b0,
                long bits) {
  Loop<I> L;
  const auto conv = [bits](const Interval& x) -> I {
    (void)bits;  // used by the MPFI instantiation only
    if constexpr (std::is_same_v<I, MpfiInterval>) {
      return MpfiInterval(x, bits);
    } else {
      return x;
    }
  };
  const auto& p = box.params;
  L.params = {
      {conv(p.eso.beta1), conv(p.eso.beta2), conv(p.eso.b0), conv(p.eso.alpha), conv(p.eso.delta1)},
      {conv(p.nlsef.alpha1), conv(p.nlsef.sigma1), conv(p.nlsef.delta2)},
      {conv(p.outer.kp), conv(p.outer.td)}};
  L.b_true = conv(box.b_true);
  L.period = conv(box.sample_period_s);
  // The gain variables: the widest non-degenerate gains relative to their midpoints (the same
  // choice for every I: it is made on the Interval box). θ̂ = the Interval box's midpoint.
  {
    AdrcAxisParamsOf<Interval> pb = box.params;
    Interval bb = box.b_true, Tb = box.sample_period_s;
    std::vector<std::pair<double, int>> widths;
    for (int slot = 0; slot < kGainSlots; ++slot) {
      const Interval& v = gain_of(pb, bb, Tb, slot);
      // A gain a few ulps wide (b = 1/I of a double inertia) has no dependency worth a variable.
      const double rel = (v.hi() - v.lo()) / std::fabs(v.mid());
      if (rel > 1e-12) widths.push_back({rel, slot});
    }
    std::stable_sort(widths.begin(), widths.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    L.centre_params = L.params;
    L.centre_b_true = L.b_true;
    L.centre_period = L.period;
    L.n_gains = o.gain_mean_value ? std::min(widths.size(), kGainVariables) : 0;
    for (std::size_t q = 0; q < L.n_gains; ++q) {
      const int slot = widths[q].second;
      L.gain_slot[q] = slot;
      const double mid = gain_of(pb, bb, Tb, slot).mid();
      I& c = gain_of(L.centre_params, L.centre_b_true, L.centre_period, slot);
      c = make_interval<I>(mid, mid, bits);
      L.dtheta[q] = gain_of(L.params, L.b_true, L.period, slot) - c;
    }
  }
  L.omega_bound = o.omega_bound;
  L.v_dot_bound = o.v_dot_bound;
  // With b = b0 (one fixed value), F does not depend on f: the point f = 0 stands for every f.
  L.f_bound = exact_b0 ? 0.0 : o.f_bound;
  L.bits = bits;
  return L;
}

/// The context of a box: the loop, its linear part at the origin (a point: every fal on its
/// linear branch) and the eigen-coordinates of its midpoint; r's linear-part fields are set.
Context<Interval> context_of(const InnerLoopInvariantOptions& o, const InnerLoopGainBox& box,
                             bool exact_b0, InnerLoopInvariantResult& r, IMat3& A_enclosure) {
  Context<Interval> c;
  c.loop = loop_of<Interval>(o, box, exact_b0, MpfiInterval::kDoublePrecisionBits);
  c.cells_per_axis = o.cells_per_axis;
  c.remainder_cells_per_axis = o.remainder_cells_per_axis;
  const IVec3 origin{Interval(0.0), Interval(0.0), Interval(0.0)};
  const IInputs P0{Interval(0.0), Interval(0.0), Interval(0.0), Interval(0.0)};
  const Jacobian<Interval> J0 = jacobian(c.loop, origin, P0);
  A_enclosure = J0.x;
  // H (and A_c, G_c of the ultimate bound) from the linear part at the gains' centre θ̂.
  Loop<Interval> centre = c.loop;
  centre.params = c.loop.centre_params;
  centre.b_true = c.loop.centre_b_true;
  centre.period = c.loop.centre_period;
  const Jacobian<Interval> Jc = jacobian(centre, origin, P0);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) c.A_mid[i][j] = Jc.x[i][j].mid();
    for (int k = 0; k < 4; ++k) c.G_mid[i][k] = Jc.p[i][k].mid();
  }
  r.linear_map = c.A_mid;
  c.coords = eigen_coordinates(c.A_mid, r.eigenvalues_re, r.eigenvalues_im);
  r.spectral_radius = 0.0;
  for (std::size_t k = 0; k < r.eigenvalues_re.size(); ++k) {
    r.spectral_radius =
        std::max(r.spectral_radius, std::hypot(r.eigenvalues_re[k], r.eigenvalues_im[k]));
  }
  r.coordinates = c.coords.H;
  return c;
}

}  // namespace

double abs_linear_integral_upper(double a, double b, double T) {
  return abs_linear_integral_upper_of<Interval>(a, b, T);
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
  require_in_range(p + "certificate_slack", certificate_slack, 0.0, 1e-3);
  require(basin_retries >= 0 && basin_retries <= 20, p + "basin_retries", basin_retries,
          "in [0, 20]");
  require(basin_retry_factor > 0.0 && basin_retry_factor < 1.0, p + "basin_retry_factor",
          basin_retry_factor, "in (0, 1)");
  require(max_refutation_samples >= 1 && max_refutation_samples <= 100000000,
          p + "max_refutation_samples", max_refutation_samples, "in [1, 100000000]");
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
  const bool exact_b0 = check_gain_box(o, box);
  const auto start = std::chrono::steady_clock::now();
  InnerLoopInvariantResult r;
  const auto finish = [&](Verdict v, std::string reason) {
    r.verdict = v;
    r.reason = std::move(reason);
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };

  // 1. The linear part at the origin and its eigen-coordinates.
  IMat3 A0;
  const Context<Interval> c = context_of(o, box, exact_b0, r, A0);

  if (r.spectral_radius >= 1.0) {
    const Interval p_minus = characteristic(A0, -1.0), p_plus = characteristic(A0, 1.0);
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
  // that the basin is inside it from sample k + 1 on. It stops at the first nested step
  // (stop_at_first_invariant) or when no radius shrinks by more than stop_relative (the
  // ultimate bound below does the fine work).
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
    std::vector<Radii> iterates{Q};
    std::size_t certified_index = 0;
    for (int it = 0; it < o.max_iterations; ++it) {
      if (interrupt_requested()) return finish(Verdict::kUndecided, "interrupted");
      const Pass p = image_pass(c, Q);
      ++r.iterations;
      r.cells += p.cells;
      if (!p.finite) break;
      const Radii Qn = p.radii;
      const Radii Q_before = Q;
      // Every recorded radius is its image's times (1 + certificate_slack), capped at Q on a
      // nested step (so it stays nested): still an enclosure, and one that a recheck in
      // another interval arithmetic (MPFI) can confirm although its own rounding differs.
      const auto with_slack = [&](double image) {
        return (Interval(image) * Interval(1.0 + o.certificate_slack)).hi();
      };
      if (all_le(Qn, Q)) {
        Radii Qs;
        for (int i = 0; i < 6; ++i) Qs[i] = std::min(Q[i], with_slack(Qn[i]));
        certified = Qs;
        have_certified = true;
        r.basin_samples = it + 1;
        iterates.push_back(Qs);
        certified_index = iterates.size() - 1;
        double shrink = 0.0;
        for (int i = 0; i < 6; ++i) shrink = std::max(shrink, (Q[i] - Qn[i]) / Q[i]);
        if (o.stop_at_first_invariant || shrink < o.stop_relative) break;
        Q = Qs;
        continue;
      }
      // A radius that grew is inflated past its image (still an enclosure of F^k(basin)), so
      // that a sequence climbing to its fixed point from below overshoots it and then nests.
      for (int i = 0; i < 6; ++i) {
        Q[i] = Qn[i] > Q_before[i] ? (Interval(Qn[i]) * Interval(1.0 + o.inflation)).hi()
                                   : with_slack(Qn[i]);
      }
      iterates.push_back(Q);
      bool blown = false;
      for (int i = 0; i < 6; ++i) blown = blown || !(Q[i] < 1e30);
      if (blown) break;
    }
    if (have_certified) {
      // The certificate: Q_0 ⊇ basin, F(S(Q_k)) ⊆ S(Q_{k+1}) up to the last nested step.
      iterates.resize(certified_index + 1);
      r.iterates = iterates;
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
  // Both bounds carry the certificate's slack (o.certificate_slack), so that a recheck whose
  // enclosure of H^-1 rounds differently can confirm them.
  const auto with_slack = [&](double bound) {
    return (Interval(bound) * Interval(1.0 + o.certificate_slack)).hi();
  };
  r.invariant_bounds = set_bounds(c.coords, certified);
  for (double& b : r.invariant_bounds) b = with_slack(b);
  // The transient: F^k(basin) ⊆ S(Q_k) for every recorded k, and in S from then on.
  r.reach_bounds = r.invariant_bounds;
  for (const Radii& Q : r.iterates) {
    const Vec3 b = set_bounds(c.coords, Q);
    for (int i = 0; i < 3; ++i) r.reach_bounds[i] = std::max(r.reach_bounds[i], with_slack(b[i]));
  }

  // 5. The ultimate bound, in rounds: E_0 = S; on E_r (every trajectory from S is in it from
  // sample K_r on) the remainder φ and the series bound u_{r+1}; E_{r+1} = E_r ∩ {|x| <= u},
  // K_{r+1} = K_r + N. A smaller E has a smaller φ, down to 0 where fal is linear.
  Radii E = certified;
  r.ultimate_bounds = r.invariant_bounds;
  for (int round = 0; o.ultimate_bound && round < o.max_ultimate_rounds; ++round) {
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

InnerLoopInvariantResult refute_inner_loop_bound(const InnerLoopInvariantOptions& o,
                                                 const InnerLoopGainBox& box) {
  o.validate();
  const bool exact_b0 = check_gain_box(o, box);
  const auto start = std::chrono::steady_clock::now();
  InnerLoopInvariantResult r;
  IMat3 A0;
  const Context<Interval> c = context_of(o, box, exact_b0, r, A0);
  if (refute(o, c, r)) {
    r.verdict = Verdict::kFalsified;
    r.reason = divergence_words(r);
  } else {
    r.verdict = Verdict::kUndecided;
    r.reason = "no validated trajectory from the basin left the bound within " +
               std::to_string(o.max_refutation_samples) + " samples";
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

bool recheck_inner_loop_invariant(const InnerLoopInvariantOptions& o, const InnerLoopGainBox& box,
                                  const InnerLoopInvariantResult& r, long precision_bits) {
  if (r.verdict != Verdict::kCertified || r.iterates.empty()) {
    throw std::invalid_argument("recheck_inner_loop_invariant: the result is not a certificate");
  }
  o.validate();
  const bool exact_b0 = check_gain_box(o, box);
  // The certificate's coordinates H; V ≈ H^-1 in double (any approximation: the enclosure of
  // H^-1 is computed from it in MPFI).
  Eigen::Matrix3d Hd;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Hd(i, j) = r.coordinates[i][j];
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(Hd);
  if (!lu.isInvertible()) return false;
  const Eigen::Matrix3d Vd = lu.inverse();
  Mat3 V{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) V[i][j] = Vd(i, j);
  }
  Context<MpfiInterval> c;
  c.loop = loop_of<MpfiInterval>(o, box, exact_b0, precision_bits);
  c.cells_per_axis = o.cells_per_axis;
  try {
    c.coords = coordinates_from<MpfiInterval>(r.coordinates, V, precision_bits);
  } catch (const NumericalFailure&) {
    return false;
  }
  const auto le = [](const Vec3& a, const std::array<double, 3>& b) {
    return a[0] <= b[0] && a[1] <= b[1] && a[2] <= b[2];
  };
  // Q_0 covers the basin box.
  const Radii Q0 = radii_of_box(c.coords, r.basin_half_widths);
  if (!all_le(Q0, r.iterates.front())) return false;
  // Each recorded inclusion, and the reach bound over each set.
  for (std::size_t k = 0; k < r.iterates.size(); ++k) {
    if (!le(set_bounds(c.coords, r.iterates[k]), r.reach_bounds)) return false;
    if (k + 1 == r.iterates.size()) break;
    if (interrupt_requested()) return false;
    const Pass p = image_pass(c, r.iterates[k]);
    if (!p.finite || !all_le(p.radii, r.iterates[k + 1])) return false;
  }
  // The last step is nested, and the set's bounds.
  const std::size_t n = r.iterates.size();
  if (n < 2 || !all_le(r.iterates[n - 1], r.iterates[n - 2])) return false;
  return le(set_bounds(c.coords, r.iterates.back()), r.invariant_bounds);
}

}  // namespace qc
