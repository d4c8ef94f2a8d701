// SPDX-License-Identifier: MIT
#include "quadcert/invariant/inner_loop_invariant.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "quadcert/core/error.h"
#include "quadcert/loops/inner_loop.h"

namespace qc {
namespace {

InnerLoopInvariantOptions table2_roll(double W) {
  InnerLoopInvariantOptions o;
  o.params = table2_adrc_params()[kRoll];
  o.b_true = o.params.eso.b0;
  o.sample_period_s = 1e-3;
  o.omega_bound = W;
  return o;
}

#ifdef QUADCERT_SANITIZED
constexpr int kSequences = 10000;  // sanitised builds run ~10x slower
#else
constexpr int kSequences = 100000;
#endif

/// ∫_0^T |a + bτ| dτ by the midpoint rule on n points (independent of the closed form).
double quadrature(double a, double b, double T, int n = 200000) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += std::fabs(a + b * (i + 0.5) * T / n);
  return s * T / n;
}

TEST(InnerLoopInvariantTest, SupportOfTheSampleDisturbanceMatchesQuadrature) {
  const double T = 1e-3;
  for (const auto& [a, b] : {std::pair{1.0, 0.0}, std::pair{-2.0, 500.0}, std::pair{0.3, -1000.0},
                             std::pair{-1.0, -1.0}, std::pair{0.0, 7.0}, std::pair{1e-3, -2.0}}) {
    const double q = quadrature(a, b, T);
    const double c = abs_linear_integral_upper(a, b, T);
    EXPECT_GE(c, q * (1.0 - 1e-8)) << a << " " << b;
    EXPECT_LE(c, q * (1.0 + 1e-8) + 1e-300) << a << " " << b;
  }
}

/// The linear error map of Table 2 roll at T = 1 ms with b = b0 and fal on its linear
/// branches (slopes s1 = s2 = 10), derived by hand (tests/loops/inner_loop_error_map_test.cc):
///   x' = A x + g_F Δf + g_I ΔI,  (Δf, ΔI) = ∫_0^T (1, T - s) ω(s) ds.
/// Its minimal robust invariant set has the support, in direction e_i,
///   h_i = W Σ_{m>=0} ∫_0^T |e_iᵀ A^m (g_F + g_I τ)| dτ,
/// each integral in closed form (two triangles where the integrand changes sign).
double exact_mrpi_support(int i, double W, const AdrcAxisParams& p = table2_adrc_params()[kRoll],
                          double T = 1e-3) {
  const double s = 10.0;  // δ^(α-1) = 0.01^-0.5 for both breakpoints
  Eigen::Matrix3d A;
  A << 1.0 - T * p.nlsef.alpha1 * s, T * p.eso.beta1, 0.0, 0.0, 1.0 - T * p.eso.beta1, T, 0.0,
      -T * p.eso.beta2 * s, 1.0;
  const Eigen::Vector3d gF(0.0, 0.0, -1.0), gI(0.0, -1.0, 0.0);
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  c(i) = 1.0;
  double h = 0.0;
  for (int m = 0; m < 5000; ++m) {
    const double a = c * gF, b = c * gI;
    const double e = a + b * T;
    const double term =
        (a * e >= 0.0) ? std::fabs(a + b * T / 2.0) * T : (a * a + e * e) / (2.0 * std::fabs(b));
    h += W * term;
    c = c * A;
  }
  return h;
}

// GIVEN W = 100, where the certified set lies in fal's linear branches (|ζ| <= δ2, |e1| <= δ1),
// THEN the certified ultimate bounds are the minimal robust invariant set's support (the series
// Σ A^m W, computed here independently) from above, to 1e-6.
TEST(InnerLoopInvariantTest, LinearCaseUltimateBoundIsTheMinimalRobustInvariantSet) {
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(table2_roll(100.0));
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  ASSERT_LE(r.invariant_bounds[0], 0.01);  // the precondition: linear throughout
  ASSERT_LE(r.invariant_bounds[1], 0.01);
  for (int i = 0; i < 3; ++i) {
    const double exact = exact_mrpi_support(i, 100.0);
    EXPECT_GE(r.ultimate_bounds[i], exact * (1.0 - 1e-12)) << i;
    EXPECT_LE(r.ultimate_bounds[i], exact * (1.0 + 1e-6)) << i;
    EXPECT_LE(r.ultimate_bounds[i], r.invariant_bounds[i]) << i;
  }
}

/// Membership in the certified set, with a relative tolerance for the double simulation's
/// rounding (the certificate is about the exact map).
struct SetTest {
  Eigen::Matrix3d H;
  Eigen::Vector3d R, B;
  explicit SetTest(const InnerLoopInvariantResult& r) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) H(i, j) = r.coordinates[i][j];
      R(i) = r.radii[i];
      B(i) = r.half_widths[i];
    }
  }
  bool contains(const Eigen::Vector3d& x, double tol = 1e-9) const {
    const Eigen::Vector3d y = H * x;
    for (int i = 0; i < 3; ++i) {
      if (std::fabs(y(i)) > R(i) * (1.0 + tol) || std::fabs(x(i)) > B(i) * (1.0 + tol))
        return false;
    }
    return true;
  }
  /// A random state of the set (rejection from the eigen-box).
  Eigen::Vector3d sample(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Eigen::Matrix3d Hinv = H.inverse();
    for (;;) {
      const Eigen::Vector3d x = Hinv * Eigen::Vector3d(u(rng) * R(0), u(rng) * R(1), u(rng) * R(2));
      if (contains(x, 0.0)) return x;
    }
  }
};

/// Runs the physical loop (qc::InnerLoopStepperOf, v constant) from errors x0 for n samples
/// with ω[k] = omega(k) held over each sample and f kept within |f| <= f_bound (ω reflected
/// at the bound when f_bound > 0); calls visit(k, errors) after every sample. Returns false
/// if visit returned false.
template <class Omega, class Visit>
bool run(const InnerLoopInvariantOptions& o, const Eigen::Vector3d& x0, double f0, long n,
         Omega omega, Visit visit) {
  const double T = o.sample_period_s;
  InnerLoopStepperOf<double> loop(o.params, o.b_true, T);
  const double v = 0.3;
  double f = f0;
  loop.reset({v - x0(0) - x0(1), v - x0(0), x0(2) + f});
  for (long k = 0; k < n; ++k) {
    double w = omega(k);
    if (o.f_bound > 0.0 && std::fabs(f + w * T) > o.f_bound) w = -w;
    loop.advance(v, {f, T * f + w * T * T / 2.0});
    f += w * T;
    const InnerLoopStateOf<double> s = loop.state();
    if (!visit(k, Eigen::Vector3d(v - s.z1, s.z1 - s.x1, s.z2 - f))) return false;
  }
  return true;
}

/// 10^5 sequences (constant, bang-bang and uniformly random ω, |ω| <= W) started in S never
/// leave it, for the loop whose certificate is `r`.
long exits_from_set(const InnerLoopInvariantOptions& o, const InnerLoopInvariantResult& r, double W,
                    int sequences, long samples) {
  const SetTest set(r);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long exits = 0;
  for (int q = 0; q < sequences; ++q) {
    const Eigen::Vector3d x0 = set.sample(rng);
    const int kind = q % 3;
    const double c = W * u(rng);
    std::mt19937_64 local(rng());
    const auto omega = [&](long) {
      if (kind == 0) return c;
      if (kind == 1) return (local() & 1) ? W : -W;
      return W * std::uniform_real_distribution<double>(-1.0, 1.0)(local);
    };
    const bool stayed = run(o, x0, 0.5 * o.f_bound * u(rng), samples, omega,
                            [&](long, const Eigen::Vector3d& x) { return set.contains(x); });
    if (!stayed) ++exits;
  }
  return exits;
}

// Soundness: at W = 300 (ζ beyond fal's linear branch) no sequence leaves S.
TEST(InnerLoopInvariantTest, RandomDisturbancesStartedInTheSetNeverLeaveIt) {
  const InnerLoopInvariantOptions o = table2_roll(300.0);
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  EXPECT_EQ(exits_from_set(o, r, 300.0, kSequences, 60), 0);
}

// The same test can fail: a certificate computed without the disturbance term (W = 0, the
// mutation) is left by the W = 300 sequences.
TEST(InnerLoopInvariantTest, ACertificateWithoutTheDisturbanceTermIsLeft) {
  InnerLoopInvariantOptions o = table2_roll(0.0);
  o.basin_half_widths = {0.02, 2e-3, 2.0};
  o.max_iterations = 100;  // without a disturbance the set shrinks towards 0 for ever
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  EXPECT_GT(exits_from_set(o, r, 300.0, 3000, 60), 0);
}

// After ultimate_samples samples every trajectory from S obeys the ultimate bounds, and a
// constant ω = W (the slowest, steady disturbance) comes within 1.5 of them: the certified
// bound is never below what a simulation finds, and not far above it (the goal).
TEST(InnerLoopInvariantTest, UltimateBoundsHoldAndAreReachedWithinTheGoal) {
  const InnerLoopInvariantOptions o = table2_roll(300.0);
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  const SetTest set(r);
  std::mt19937_64 rng(9);
  const long n = r.ultimate_samples + 500;
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3d x0 = set.sample(rng);
    std::mt19937_64 local(rng());
    run(
        o, x0, 0.0, n, [&](long) { return (local() % 7 < 3) ? 300.0 : -300.0; },
        [&](long k, const Eigen::Vector3d& x) {
          if (k >= r.ultimate_samples) {
            for (int i = 0; i < 3; ++i)
              EXPECT_LE(std::fabs(x(i)), r.ultimate_bounds[i] * (1 + 1e-9));
          }
          return true;
        });
  }
  Eigen::Vector3d peak = Eigen::Vector3d::Zero();
  run(
      o, Eigen::Vector3d::Zero(), 0.0, 3000, [](long) { return 300.0; },
      [&](long, const Eigen::Vector3d& x) {
        peak = peak.cwiseMax(x.cwiseAbs());
        return true;
      });
  for (int i = 0; i < 3; ++i) {
    // The certificate is about the exact map; the double run may exceed it by its rounding.
    EXPECT_GE(r.ultimate_bounds[i] * (1.0 + 1e-9), peak(i)) << i;
    EXPECT_LE(r.ultimate_bounds[i], 1.5 * peak(i)) << i;
  }
}

// The basin: every state of the basin box is in S from basin_samples on (the corners and
// random states, with random disturbances).
TEST(InnerLoopInvariantTest, TheBasinBoxEntersTheSet) {
  const InnerLoopInvariantOptions o = table2_roll(300.0);
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  ASSERT_GT(r.basin_samples, 0);
  const SetTest set(r);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int q = 0; q < 500; ++q) {
    Eigen::Vector3d x0;
    for (int i = 0; i < 3; ++i) {
      x0(i) = r.basin_half_widths[i] * (q < 8 ? ((q >> i) & 1 ? 1.0 : -1.0) : u(rng));
    }
    std::mt19937_64 local(rng());
    run(
        o, x0, 0.0, r.basin_samples + 200, [&](long) { return (local() & 1) ? 300.0 : -300.0; },
        [&](long k, const Eigen::Vector3d& x) {
          if (k + 1 >= r.basin_samples) {
            EXPECT_TRUE(set.contains(x)) << q << " at " << k;
          }
          return true;
        });
  }
}

// With b ≠ b0 the map depends on f: certified under |f| <= D, and sound for such f.
TEST(InnerLoopInvariantTest, MismatchedB0IsCertifiedUnderAnFBound) {
  InnerLoopInvariantOptions o = table2_roll(300.0);
  o.b_true = 0.9 * o.params.eso.b0;
  o.f_bound = 0.0;
  EXPECT_THROW(certify_inner_loop_invariant(o), InvalidInput);
  o.f_bound = 5.0;
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  EXPECT_EQ(exits_from_set(o, r, 300.0, 3000, 60), 0);
  const InnerLoopInvariantResult exact = certify_inner_loop_invariant(table2_roll(300.0));
  EXPECT_GT(r.ultimate_bounds[1], exact.ultimate_bounds[1]);  // (ρ - 1) T f widens e1
}

// A moving reference (|v'| <= 4π rad/s², F9's 1 rad/s at 2 Hz) drives ζ into fal's square-root
// branch: certified, and the ζ bound lies above the continuous Theorem 2 value
// ζ0 = (M1/α1)² with M1 = V' + β1·sup|e1| only by the sampled loop's own margin.
TEST(InnerLoopInvariantTest, MovingReferenceIsCertifiedNearTheorem2sZeta0) {
  InnerLoopInvariantOptions o = table2_roll(100.0);
  o.v_dot_bound = 4.0 * kPi;
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  const double M1 = o.v_dot_bound + o.params.eso.beta1 * r.ultimate_bounds[1];
  const double zeta0 = std::pow(M1 / o.params.nlsef.alpha1, 2.0);
  EXPECT_GT(r.ultimate_bounds[0], 0.9 * zeta0);
  EXPECT_LT(r.ultimate_bounds[0], 1.2 * zeta0);
}

// T = 2 ms (the paper's experiment): the linear part has an eigenvalue below -1 and the
// trajectory from a small e1 leaves the divergence bound, validated in interval arithmetic.
TEST(InnerLoopInvariantTest, TwoMillisecondsIsRefutedByAValidatedDivergentTrajectory) {
  InnerLoopInvariantOptions o = table2_roll(300.0);
  o.sample_period_s = 2e-3;
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o);
  EXPECT_EQ(r.verdict, Verdict::kFalsified) << r.reason;
  EXPECT_GT(r.spectral_radius, 1.0);
  EXPECT_GT(r.divergence_samples, 0);
  bool outside = false;
  for (int i = 0; i < 3; ++i)
    outside = outside || r.divergence_reached_lo[i] > o.divergence_bound[i];
  EXPECT_TRUE(outside);
  EXPECT_NE(r.reason.find("below -1"), std::string::npos) << r.reason;
}

// Bounds scale with the disturbance: linear in W where the set stays linear.
TEST(InnerLoopInvariantTest, LinearBoundsScaleWithW) {
  const InnerLoopInvariantResult a = certify_inner_loop_invariant(table2_roll(50.0));
  const InnerLoopInvariantResult b = certify_inner_loop_invariant(table2_roll(100.0));
  ASSERT_EQ(a.verdict, Verdict::kCertified);
  ASSERT_EQ(b.verdict, Verdict::kCertified);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(b.ultimate_bounds[i] / a.ultimate_bounds[i], 2.0, 1e-5);
}

TEST(InnerLoopInvariantTest, BadOptionsNameTheKey) {
  InnerLoopInvariantOptions o = table2_roll(300.0);
  o.omega_bound = -1.0;
  try {
    certify_inner_loop_invariant(o);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("invariant.omega_bound = -1"), std::string::npos);
  }
  o = table2_roll(300.0);
  o.cells_per_axis = 0;
  EXPECT_THROW(certify_inner_loop_invariant(o), InvalidInput);
  o = table2_roll(300.0);
  o.basin_half_widths[1] = 0.0;
  EXPECT_THROW(certify_inner_loop_invariant(o), InvalidInput);
}

/// A box of (β1, β2, α1) around Table 2 roll (±`rel`) with b = b0 fixed.
InnerLoopGainBox roll_box(double rel, double T_lo = 1e-3, double T_hi = 1e-3) {
  const AdrcAxisParams p = table2_adrc_params()[kRoll];
  InnerLoopGainBox b;
  b.params = p.cast<Interval>();
  const auto around = [rel](double v) { return Interval(v * (1.0 - rel), v * (1.0 + rel)); };
  b.params.eso.beta1 = around(p.eso.beta1);
  b.params.eso.beta2 = around(p.eso.beta2);
  b.params.nlsef.alpha1 = around(p.nlsef.alpha1);
  b.b_true = Interval(p.eso.b0);
  b.sample_period_s = Interval(T_lo, T_hi);
  return b;
}

// GIVEN a box of gains (±0.5 % in β1, β2, α1 and T in [0.99, 1.01] ms) and W = 100, where the
// loop is linear throughout, THEN the box's certificate bounds the exact minimal robust
// invariant set's support at every corner and at random points of the box (each computed
// independently by the series), and lies above the point certificate of the centre.
TEST(InnerLoopInvariantTest, AGainBoxCertificateCoversEveryPointOfTheBox) {
  const InnerLoopInvariantOptions o = table2_roll(100.0);
  const InnerLoopGainBox box = roll_box(0.005, 0.99e-3, 1.01e-3);
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o, box);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int q = 0; q < 24; ++q) {
    const auto pick = [&](const Interval& iv, int bit) {
      const double t = q < 16 ? double((q >> bit) & 1) : u(rng);
      return iv.lo() + t * (iv.hi() - iv.lo());
    };
    AdrcAxisParams p = table2_adrc_params()[kRoll];
    p.eso.beta1 = pick(box.params.eso.beta1, 0);
    p.eso.beta2 = pick(box.params.eso.beta2, 1);
    p.nlsef.alpha1 = pick(box.params.nlsef.alpha1, 2);
    const double T = pick(box.sample_period_s, 3);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(exact_mrpi_support(i, 100.0, p, T), r.ultimate_bounds[i]) << q << " " << i;
    }
  }
  const InnerLoopInvariantResult centre = certify_inner_loop_invariant(o);
  for (int i = 0; i < 3; ++i) EXPECT_GE(r.ultimate_bounds[i], centre.ultimate_bounds[i]) << i;
}

// A box of periods around 2 ms, and one across the stability boundary of the linear part
// (T from 1.2 to 1.6 ms: Jury fails at about 1.43 ms, 2a - b = 4), are not certified. (With
// the engine's default divergence bound 10⁶ the ±1 % box around 2 ms is not refuted either,
// with the mean-value form in the gains or without: the enclosure of the trajectory widens in
// fal's outer branch; a ±0.2 % box is refuted against the condition's bound,
// inner_loop_gain_box_test.cc; proofs/invariant_sets.md.)
TEST(InnerLoopInvariantTest, GainBoxesBeyondTheStabilityBoundaryAreNotCertified) {
  InnerLoopInvariantOptions o = table2_roll(300.0);
  const InnerLoopInvariantResult slow =
      certify_inner_loop_invariant(o, roll_box(0.002, 1.98e-3, 2.02e-3));
  EXPECT_NE(slow.verdict, Verdict::kCertified) << slow.reason;
  EXPECT_NE(slow.reason.find("below -1"), std::string::npos) << slow.reason;
  o.max_iterations = 300;
  const InnerLoopInvariantResult across =
      certify_inner_loop_invariant(o, roll_box(0.0, 1.2e-3, 1.6e-3));
  EXPECT_NE(across.verdict, Verdict::kCertified) << across.reason;
}

}  // namespace
}  // namespace qc

namespace qc {
namespace {

// The reach bound is the certified sup of |x_i| over every sample of every trajectory from
// the basin box: never below the basin box itself nor the set S, and never exceeded by
// bang-bang, constant or random disturbances from the basin's corners and random points.
TEST(InnerLoopInvariantTest, TrajectoriesFromTheBasinStayWithinTheReachBounds) {
  InnerLoopInvariantOptions o = table2_roll(300.0);
  o.basin_half_widths = {0.01, 1e-3, 1.0};
  o.basin_retries = 0;
  o.stop_at_first_invariant = true;
  o.ultimate_bound = false;
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  ASSERT_GE(r.iterates.size(), 2u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(r.reach_bounds[i], o.basin_half_widths[i]);
    EXPECT_GE(r.reach_bounds[i], r.invariant_bounds[i]);
  }
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double seen_max[3] = {0.0, 0.0, 0.0};
  for (int q = 0; q < 3000; ++q) {
    Eigen::Vector3d x0;
    for (int i = 0; i < 3; ++i) {
      x0(i) = o.basin_half_widths[i] * (q < 8 ? ((q >> i) & 1 ? 1.0 : -1.0) : u(rng));
    }
    const int kind = q % 3;
    const double c = 300.0 * u(rng);
    std::mt19937_64 local(rng());
    run(
        o, x0, 0.0, 400,
        [&](long) {
          if (kind == 0) return c;
          if (kind == 1) return (local() & 1) ? 300.0 : -300.0;
          return 300.0 * u(local);
        },
        [&](long k, const Eigen::Vector3d& x) {
          for (int i = 0; i < 3; ++i) {
            seen_max[i] = std::max(seen_max[i], std::fabs(x(i)));
            EXPECT_LE(std::fabs(x(i)), r.reach_bounds[i]) << q << " at " << k << " error " << i;
          }
          return true;
        });
  }
  // Not vacuous: the simulations come within a factor 10 of each bound's transient part.
  for (int i = 0; i < 3; ++i) EXPECT_GT(seen_max[i], 0.1 * r.reach_bounds[i]) << i;
}

// A stable loop whose bound is too small for the steady response to ω = W: refuted by the
// driven trajectory (b), which a double simulation confirms leaves the bound at that sample.
TEST(InnerLoopInvariantTest, ABoundBelowTheSteadyResponseIsRefutedByTheDrivenTrajectory) {
  InnerLoopInvariantOptions o = table2_roll(300.0);
  o.basin_half_widths = {0.01, 1e-3, 1.0};
  const InnerLoopInvariantResult cert = certify_inner_loop_invariant(o);
  ASSERT_EQ(cert.verdict, Verdict::kCertified) << cert.reason;
  // Half the certified ultimate |e2| bound: the steady response to ω = W exceeds it (e2 → about
  // W/β2·β1... a constant ω makes e2 settle near its worst value).
  o.divergence_bound = {1e6, 1e6, 0.5 * cert.ultimate_bounds[2]};
  const InnerLoopInvariantResult r = refute_inner_loop_bound(
      o,
      InnerLoopGainBox{o.params.cast<Interval>(), Interval(o.b_true), Interval(o.sample_period_s)});
  ASSERT_EQ(r.verdict, Verdict::kFalsified) << r.reason;
  EXPECT_TRUE(r.divergence_driven);
  EXPECT_GT(r.divergence_reached_lo[2], o.divergence_bound[2]);
  // The same trajectory in double: ω = W held from 0 (b = b0: f does not matter).
  long exit = -1;
  run(
      o, Eigen::Vector3d::Zero(), 0.0, r.divergence_samples, [](long) { return 300.0; },
      [&](long k, const Eigen::Vector3d& x) {
        if (exit < 0 && std::fabs(x(2)) > o.divergence_bound[2]) exit = k + 1;
        return true;
      });
  EXPECT_EQ(exit, r.divergence_samples);
  // And the bound the certificate gives is not refuted.
  o.divergence_bound = {1e6, 1e6, cert.ultimate_bounds[2] * 1.01};
  EXPECT_EQ(
      refute_inner_loop_bound(o, InnerLoopGainBox{o.params.cast<Interval>(), Interval(o.b_true),
                                                  Interval(o.sample_period_s)})
          .verdict,
      Verdict::kUndecided);
}

// The MPFI recheck confirms a certificate of a gain box, and rejects the same certificate
// with any of its claims tightened (the last set, the reach bound, a middle iterate): the
// recheck evaluates the inclusions, it does not echo them.
TEST(InnerLoopInvariantTest, MpfiRecheckConfirmsTheCertificateAndRejectsATightenedOne) {
  InnerLoopInvariantOptions o = table2_roll(300.0);
  o.basin_half_widths = {0.01, 1e-3, 1.0};
  o.basin_retries = 0;
  o.stop_at_first_invariant = true;
  o.ultimate_bound = false;
  InnerLoopGainBox box{o.params.cast<Interval>(), Interval(o.b_true), Interval(o.sample_period_s)};
  box.params.eso.beta1 = Interval(o.params.eso.beta1 * 0.999, o.params.eso.beta1 * 1.001);
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o, box);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  ASSERT_GE(r.iterates.size(), 3u);
  EXPECT_TRUE(recheck_inner_loop_invariant(o, box, r, 113));

  InnerLoopInvariantResult last = r;
  for (int i = 0; i < 6; ++i) last.iterates.back()[i] *= 0.9;
  EXPECT_FALSE(recheck_inner_loop_invariant(o, box, last, 113));
  InnerLoopInvariantResult reach = r;
  reach.reach_bounds[0] *= 0.5;
  EXPECT_FALSE(recheck_inner_loop_invariant(o, box, reach, 113));
  InnerLoopInvariantResult middle = r;
  for (int i = 0; i < 6; ++i) middle.iterates[middle.iterates.size() / 2][i] *= 0.5;
  EXPECT_FALSE(recheck_inner_loop_invariant(o, box, middle, 113));
  // A wider gain box than the one certified: the inclusions fail somewhere.
  InnerLoopGainBox wider = box;
  wider.params.eso.beta1 = Interval(o.params.eso.beta1 * 0.5, o.params.eso.beta1 * 1.5);
  EXPECT_FALSE(recheck_inner_loop_invariant(o, wider, r, 113));

  InnerLoopInvariantResult none;
  EXPECT_THROW(recheck_inner_loop_invariant(o, box, none, 113), std::invalid_argument);
}

}  // namespace
}  // namespace qc
