// SPDX-License-Identifier: MIT
// Boxes of gains and the mean-value form in the gains (invariant/inner_loop_invariant.h,
// InnerLoopInvariantOptions::gain_mean_value): the form with the gains as jet variables is
// never looser than the one with them as interval constants, decides boxes the latter cannot,
// its certificates are confirmed in MPFI, and they hold for random gains of the box under
// random disturbances (a point certificate of the box's centre, i.e. the gains' variation left
// out, is left by the same trajectories).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "quadcert/invariant/inner_loop_invariant.h"
#include "quadcert/loops/inner_loop.h"
#include "quadcert/loops/inner_loop_error_map.h"

namespace qc {
namespace {

/// The engine as the gain-region condition inner-loop-invariant runs it (certify/
/// inner_loop_invariant_condition.cc), Table 2 roll, W = 300, b = b0.
InnerLoopInvariantOptions condition_like(bool gain_mean_value) {
  InnerLoopInvariantOptions o;
  o.params = table2_adrc_params()[kRoll];
  o.b_true = o.params.eso.b0;
  o.omega_bound = 300.0;
  o.basin_half_widths = {0.01, 0.001, 1.0};
  o.basin_retries = 0;
  o.stop_at_first_invariant = true;
  o.ultimate_bound = false;
  o.max_iterations = 60;
  o.max_refutation_samples = 20000;
  o.divergence_bound = {0.2, 0.01, 10.0};
  o.gain_mean_value = gain_mean_value;
  return o;
}

/// Table 2 roll with β1, β2 within ±wb, T within 1 ms·(1 ± wT) (or around T0), δ1 within ±wd.
InnerLoopGainBox box_of(double wb, double wT, double wd = 0.0, double T0 = 1e-3) {
  InnerLoopGainBox b;
  b.params = table2_adrc_params()[kRoll].cast<Interval>();
  b.params.eso.beta1 = Interval(1400.0 * (1 - wb), 1400.0 * (1 + wb));
  b.params.eso.beta2 = Interval(29000.0 * (1 - wb), 29000.0 * (1 + wb));
  b.params.eso.delta1 = Interval(0.01 * (1 - wd), 0.01 * (1 + wd));
  b.b_true = Interval(500.0);
  b.sample_period_s = Interval(T0 * (1 - wT), T0 * (1 + wT));
  return b;
}

// GIVEN boxes small enough that both forms certify them (β1, β2 ±5 %; T ±0.3 %, ±1 %),
// THEN the reach and set bounds of the mean-value form in the gains are no larger than those
// of the constant form (its centre image is intersected with the constant form's, and the
// rest of the form is the same; 1e-6 relative for the iteration's rounding). β1, β2 enter the
// map once each, linearly (the plain enclosure has no dependency to remove there: equal up to
// rounding); T multiplies every term, so over a T box the new bound on ζ is strictly smaller.
TEST(InnerLoopGainBoxTest, TheMeanValueFormInTheGainsIsNoLooserThanTheConstantForm) {
  const struct {
    double wb, wT;
    bool strict;
  } cases[] = {{0.05, 0.0, false}, {0.0, 0.003, true}, {0.0, 0.01, true}};
  for (const auto& c : cases) {
    const InnerLoopGainBox box = box_of(c.wb, c.wT);
    const InnerLoopInvariantResult old_r = certify_inner_loop_invariant(condition_like(false), box);
    const InnerLoopInvariantResult new_r = certify_inner_loop_invariant(condition_like(true), box);
    ASSERT_EQ(old_r.verdict, Verdict::kCertified) << old_r.reason;
    ASSERT_EQ(new_r.verdict, Verdict::kCertified) << new_r.reason;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(new_r.reach_bounds[i], old_r.reach_bounds[i] * (1.0 + 1e-6)) << c.wT << " " << i;
      EXPECT_LE(new_r.invariant_bounds[i], old_r.invariant_bounds[i] * (1.0 + 1e-6))
          << c.wT << " " << i;
    }
    if (c.strict) {
      EXPECT_LT(new_r.reach_bounds[0], old_r.reach_bounds[0] * (1.0 - 1e-3)) << c.wT;
    }
  }
}

// GIVEN T in 1 ms ± 3 % (the constant form's enclosures of F^k(basin) never nest: undecided),
// THEN the mean-value form certifies it, the MPFI recheck at 113 bits confirms the certificate,
// and rejects it for a box twice as wide in T.
TEST(InnerLoopGainBoxTest, APeriodBoxTheConstantFormCannotDecideIsCertifiedAndRechecked) {
  const InnerLoopGainBox box = box_of(0.0, 0.03);
  const InnerLoopInvariantOptions o_old = condition_like(false), o = condition_like(true);
  EXPECT_NE(certify_inner_loop_invariant(o_old, box).verdict, Verdict::kCertified);
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o, box);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  EXPECT_TRUE(recheck_inner_loop_invariant(o, box, r, 113));
  EXPECT_FALSE(recheck_inner_loop_invariant(o, box_of(0.0, 0.06), r, 113));
  InnerLoopInvariantResult tightened = r;
  for (int i = 0; i < 6; ++i) tightened.iterates.back()[i] *= 0.9;
  EXPECT_FALSE(recheck_inner_loop_invariant(o, box, tightened, 113));
}

/// Membership in S = {x : |(H x)_i| <= R_i, |x_i| <= B_i} (relative tolerance for the double
/// simulation's rounding) and uniform samples of it.
struct SetOf {
  Eigen::Matrix3d H;
  Eigen::Vector3d R, B;
  explicit SetOf(const InnerLoopInvariantResult& r) {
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
  Eigen::Vector3d sample(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Eigen::Matrix3d Hinv = H.inverse();
    for (;;) {
      // Half of the samples on a face of the eigen-box (where leaving is likeliest).
      Eigen::Vector3d y(u(rng) * R(0), u(rng) * R(1), u(rng) * R(2));
      if (rng() & 1) {
        const int f = int(rng() % 3);
        y(f) = (rng() & 1) ? R(f) : -R(f);
      }
      const Eigen::Vector3d x = Hinv * y;
      if (contains(x, 0.0)) return x;
    }
  }
};

/// Sequences from random states of the set of `r`, each with its own random gains of `box`
/// (a corner with probability 1/2, else uniform) and its own disturbance (constant, bang-bang
/// or uniformly random ω held over each sample, |ω| <= W; v constant), run on the physical
/// loop (qc::InnerLoopStepperOf) for `samples` samples; returns how many left the set.
long exits_with_random_gains(const InnerLoopGainBox& box, const InnerLoopInvariantResult& r,
                             double W, int sequences, long samples) {
  const SetOf set(r);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long exits = 0;
  for (int q = 0; q < sequences; ++q) {
    const bool corner = rng() & 1;
    const auto pick = [&](const Interval& iv) {
      const double t = corner ? double(rng() & 1) : u(rng);
      return iv.lo() + t * (iv.hi() - iv.lo());
    };
    AdrcAxisParams p = table2_adrc_params()[kRoll];
    p.eso.beta1 = pick(box.params.eso.beta1);
    p.eso.beta2 = pick(box.params.eso.beta2);
    p.eso.delta1 = pick(box.params.eso.delta1);
    const double T = pick(box.sample_period_s);
    const double b = box.b_true.mid();
    const Eigen::Vector3d x0 = set.sample(rng);
    const int kind = q % 3;
    const double c = W * (2.0 * u(rng) - 1.0);
    InnerLoopStepperOf<double> loop(p, b, T);
    const double v = 0.3;
    double f = 0.0;
    loop.reset({v - x0(0) - x0(1), v - x0(0), x0(2) + f});
    for (long k = 0; k < samples; ++k) {
      const double w = kind == 0 ? c : kind == 1 ? ((rng() & 1) ? W : -W) : W * (2.0 * u(rng) - 1);
      loop.advance(v, {f, T * f + w * T * T / 2.0});
      f += w * T;
      const InnerLoopStateOf<double> s = loop.state();
      if (!set.contains(Eigen::Vector3d(v - s.z1, s.z1 - s.x1, s.z2 - f))) {
        ++exits;
        break;
      }
    }
  }
  return exits;
}

#ifdef QUADCERT_SANITIZED
constexpr int kSequences = 300;
#else
constexpr int kSequences = 10000;
#endif

/// A box of β1, β2 ±1 %, T ±2 %, δ1 ±2 % and its certificate (the set refined past its first
/// nested step, so that it is tight and the check below has something to find).
InnerLoopGainBox soundness_box() { return box_of(0.01, 0.02, 0.02); }
InnerLoopInvariantOptions refined(InnerLoopInvariantOptions o) {
  o.stop_at_first_invariant = false;
  o.max_iterations = 400;
  return o;
}

// Soundness: sequences with random gains of the box, started in S, never leave it.
TEST(InnerLoopGainBoxTest, RandomGainsAndDisturbancesStartedInTheSetNeverLeaveIt) {
  const InnerLoopGainBox box = soundness_box();
  const InnerLoopInvariantResult r =
      certify_inner_loop_invariant(refined(condition_like(true)), box);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  EXPECT_EQ(exits_with_random_gains(box, r, 300.0, kSequences, 60), 0);
}

// The same check can fail: the certificate of the box's centre alone (the gains' variation,
// which the term ∂F/∂θ·(Θ − θ̂) carries, left out) is left by the same sequences.
TEST(InnerLoopGainBoxTest, TheCentresCertificateIsLeftByGainsOfTheBox) {
  const InnerLoopGainBox box = soundness_box();
  InnerLoopGainBox centre = box;
  centre.params.eso.beta1 = Interval(box.params.eso.beta1.mid());
  centre.params.eso.beta2 = Interval(box.params.eso.beta2.mid());
  centre.params.eso.delta1 = Interval(box.params.eso.delta1.mid());
  centre.sample_period_s = Interval(box.sample_period_s.mid());
  const InnerLoopInvariantResult r =
      certify_inner_loop_invariant(refined(condition_like(true)), centre);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  EXPECT_GT(exits_with_random_gains(box, r, 300.0, kSequences, 60), 0);
}

/// The vertices of S(Q) = {x : |(H x)_i| <= Q_i, |x_i| <= Q_{3+i}} (12 half-spaces in R³: every
/// feasible intersection of three of their planes).
std::vector<Eigen::Vector3d> vertices_of(const Eigen::Matrix3d& H, const std::array<double, 6>& Q) {
  std::vector<Eigen::RowVector3d> n;
  std::vector<double> c;
  for (int i = 0; i < 3; ++i) {
    for (double s : {1.0, -1.0}) {
      n.push_back(s * H.row(i));
      c.push_back(Q[i]);
      Eigen::RowVector3d e = Eigen::RowVector3d::Zero();
      e(i) = s;
      n.push_back(e);
      c.push_back(Q[3 + i]);
    }
  }
  std::vector<Eigen::Vector3d> v;
  for (std::size_t a = 0; a < n.size(); ++a) {
    for (std::size_t b = a + 1; b < n.size(); ++b) {
      for (std::size_t d = b + 1; d < n.size(); ++d) {
        Eigen::Matrix3d M;
        M << n[a], n[b], n[d];
        if (std::fabs(M.determinant()) < 1e-12 * M.cwiseAbs().maxCoeff()) continue;
        const Eigen::Vector3d x = M.fullPivLu().solve(Eigen::Vector3d(c[a], c[b], c[d]));
        bool inside = true;
        for (std::size_t k = 0; k < n.size(); ++k) inside = inside && n[k] * x <= c[k] * (1 + 1e-9);
        if (inside) v.push_back(x);
      }
    }
  }
  return v;
}

// GIVEN a box of β1, β2 ±5 % and T ±3 % with W = 0 and a basin inside fal's linear branches
// (so F(·, θ) is linear, A(θ)x, and the sup of a linear function over the polytope S(Q_0) is
// at a vertex, and over the gains at a corner: (H A(θ) x)_i is affine in each gain), THEN the
// engine's first recorded image radii Q_1 bound |(H F(x, θ))_i| and |F_i(x, θ)| at every
// vertex of S(Q_0) and every corner of the box, computed here in double by the map itself.
// With 16 cells per axis the Jacobian's width over the box times a cell's half-width carries
// only 1/16 of the gains' effect: without the term ∂F/∂θ·(Θ − θ̂) (the mutation) Q_1 is below
// these exact images. (1e-9 relative for the double evaluation.)
TEST(InnerLoopGainBoxTest, TheFirstImageBoundsTheExactImageAtEveryVertexAndCorner) {
  InnerLoopInvariantOptions o = condition_like(true);
  o.omega_bound = 0.0;
  o.basin_half_widths = {0.002, 0.0005, 0.5};
  o.cells_per_axis = 16;
  const InnerLoopGainBox box = box_of(0.05, 0.03);
  const InnerLoopInvariantResult r = certify_inner_loop_invariant(o, box);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.reason;
  ASSERT_GE(r.iterates.size(), 2u);
  Eigen::Matrix3d H;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) H(i, j) = r.coordinates[i][j];
  }
  const std::vector<Eigen::Vector3d> V = vertices_of(H, r.iterates[0]);
  ASSERT_GE(V.size(), 8u);
  std::array<double, 6> worst{};
  for (int corner = 0; corner < 8; ++corner) {
    const auto pick = [&](const Interval& iv, int bit) {
      return (corner >> bit) & 1 ? iv.hi() : iv.lo();
    };
    AdrcAxisParams p = table2_adrc_params()[kRoll];
    p.eso.beta1 = pick(box.params.eso.beta1, 0);
    p.eso.beta2 = pick(box.params.eso.beta2, 1);
    const double T = pick(box.sample_period_s, 2);
    for (const Eigen::Vector3d& x : V) {
      ASSERT_LE(std::fabs(x(0)), 0.01);  // fal's linear branches (δ1 = δ2 = 0.01)
      ASSERT_LE(std::fabs(x(1)), 0.01);
      const auto y =
          inner_loop_error_map<double>(p, 500.0, T, {x(0), x(1), x(2)}, {0.0, 0.0, 0.0, 0.0});
      const Eigen::Vector3d Fx(y[0], y[1], y[2]);
      const Eigen::Vector3d HF = H * Fx;
      for (int i = 0; i < 3; ++i) {
        worst[i] = std::max(worst[i], std::fabs(HF(i)));
        worst[3 + i] = std::max(worst[3 + i], std::fabs(Fx(i)));
      }
    }
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(worst[i], r.iterates[1][i] * (1.0 + 1e-9)) << i;
    // Not vacuous: the bound is within 20 % of the exact image (the enclosure is tight).
    EXPECT_GE(worst[i], r.iterates[1][i] * 0.8) << i;
  }
}

// Refutation over a box: T in 2 ms ± 0.2 % (a real eigenvalue near −1.29 throughout). The
// trajectory's enclosure with the gains as constants widens past the bound's complement
// (undecided); with the sensitivity in T carried (x_k(θ) ∈ x_k(θ̂) + D_k·(Θ − θ̂)) it lies
// wholly outside |e1| <= 0.01 for every T of the box: falsified.
TEST(InnerLoopGainBoxTest, APeriodBoxAroundTwoMillisecondsIsRefutedWithTheSensitivity) {
  const InnerLoopGainBox box = box_of(0.0, 0.002, 0.0, 2e-3);
  EXPECT_EQ(refute_inner_loop_bound(condition_like(false), box).verdict, Verdict::kUndecided);
  const InnerLoopInvariantResult r = refute_inner_loop_bound(condition_like(true), box);
  ASSERT_EQ(r.verdict, Verdict::kFalsified) << r.reason;
  EXPECT_GT(r.divergence_reached_lo[1], 0.01);
  // The witness at the box's corners, in double: every one leaves |e1| <= 0.01 by the
  // reported sample (the interval claim covers every T between).
  for (double T : {box.sample_period_s.lo(), box.sample_period_s.hi()}) {
    InnerLoopStepperOf<double> loop(table2_adrc_params()[kRoll], 500.0, T);
    loop.reset({-r.divergence_start[1], 0.0, 0.0});
    bool left = false;
    for (long k = 0; k < r.divergence_samples && !left; ++k) {
      loop.advance(0.0, {0.0, 0.0});
      const InnerLoopStateOf<double> s = loop.state();
      left = std::fabs(s.z1 - s.x1) > 0.01 || std::fabs(-s.z1) > 0.2 || std::fabs(s.z2) > 10.0;
    }
    EXPECT_TRUE(left) << T;
  }
}

}  // namespace
}  // namespace qc
