// SPDX-License-Identifier: MIT
#include "quadcert/falsify/cmaes.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "quadcert/core/error.h"

namespace qc {

void CmaesOptions::validate() const {
  require(max_evaluations > 0, "cmaes.max_evaluations", max_evaluations, "> 0");
  require(std::isfinite(initial_sigma) && initial_sigma > 0.0 && initial_sigma <= 1.0,
          "cmaes.initial_sigma", initial_sigma, "in (0, 1] (a share of the box's width)");
  require(population == 0 || population >= 2, "cmaes.population", population, "0 or >= 2");
  require(std::isfinite(restart_tolerance) && restart_tolerance > 0.0, "cmaes.restart_tolerance",
          restart_tolerance, "finite and > 0");
  require(max_condition > 1.0, "cmaes.max_condition", max_condition, "> 1");
}

namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

/// The strategy parameters of Table 1 for dimension n and population λ.
struct Strategy {
  int n = 0, lambda = 0, mu = 0;
  Vec w;  ///< μ positive weights summing to 1
  double mu_eff = 0, c_sigma = 0, d_sigma = 0, c_c = 0, c_1 = 0, c_mu = 0, chi_n = 0;

  Strategy(int dim, int population) : n(dim) {
    const double nd = double(n);
    lambda = population > 0 ? population : 4 + int(std::floor(3.0 * std::log(nd)));
    mu = lambda / 2;
    w.resize(mu);
    for (int i = 0; i < mu; ++i) w[i] = std::log((lambda + 1) / 2.0) - std::log(double(i + 1));
    w /= w.sum();
    mu_eff = 1.0 / w.squaredNorm();
    c_sigma = (mu_eff + 2.0) / (nd + mu_eff + 5.0);
    d_sigma = 1.0 + 2.0 * std::max(0.0, std::sqrt((mu_eff - 1.0) / (nd + 1.0)) - 1.0) + c_sigma;
    c_c = (4.0 + mu_eff / nd) / (nd + 4.0 + 2.0 * mu_eff / nd);
    constexpr double kAlphaCov = 2.0;
    c_1 = kAlphaCov / ((nd + 1.3) * (nd + 1.3) + mu_eff);
    c_mu = std::min(1.0 - c_1, kAlphaCov * (mu_eff - 2.0 + 1.0 / mu_eff) /
                                   ((nd + 2.0) * (nd + 2.0) + kAlphaCov * mu_eff / 2.0));
    chi_n = std::sqrt(nd) * (1.0 - 1.0 / (4.0 * nd) + 1.0 / (21.0 * nd * nd));
  }
};

/// The state of one run (between restarts).
struct State {
  Vec m, p_sigma, p_c;
  Mat C, B;
  Vec D;  ///< square roots of C's eigenvalues
  double sigma = 0;
  long generation = 0;
};

void reset(State& s, const Vec& mean, double sigma) {
  const auto n = mean.size();
  s.m = mean;
  s.p_sigma = Vec::Zero(n);
  s.p_c = Vec::Zero(n);
  s.C = Mat::Identity(n, n);
  s.B = Mat::Identity(n, n);
  s.D = Vec::Ones(n);
  s.sigma = sigma;
  s.generation = 0;
}

}  // namespace

CmaesResult cmaes_minimize(const CmaesBatchObjective& f, const std::vector<double>& lo,
                           const std::vector<double>& hi, const CmaesOptions& o) {
  o.validate();
  require(!lo.empty() && lo.size() == hi.size(), "cmaes box dimension", double(lo.size()),
          ">= 1, lower and upper of one length");
  for (std::size_t i = 0; i < lo.size(); ++i) {
    require(std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] < hi[i], "cmaes box entry",
            double(i), "finite with lower < upper");
  }
  const int n = int(lo.size());
  const Strategy st(n, o.population);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto to_box = [&](const Vec& u) {
    std::vector<double> x(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      x[std::size_t(i)] = lo[std::size_t(i)] + u[i] * (hi[std::size_t(i)] - lo[std::size_t(i)]);
    return x;
  };
  const auto start_mean = [&](bool first) {
    Vec m(n);
    for (int i = 0; i < n; ++i) m[i] = (first && !o.random_start) ? 0.5 : u01(rng);
    return m;
  };
  // The longest step a repaired sample may take (Hansen 2011, eq. (3)).
  const double max_mahalanobis = std::sqrt(double(n)) + 2.0 * n / (n + 2.0);

  CmaesResult res;
  res.best_f = std::numeric_limits<double>::infinity();
  State s;
  reset(s, start_mean(true), o.initial_sigma);
  while (res.evaluations < o.max_evaluations) {
    const long want = std::min<long>(st.lambda, o.max_evaluations - res.evaluations);
    // Sample, repair onto [0,1]^n, and keep the repaired step y = (u - m) / σ.
    Mat Y(n, want);
    std::vector<std::vector<double>> points;
    const Mat BD = s.B * s.D.asDiagonal();
    const Mat C_inv_sqrt = s.B * s.D.cwiseInverse().asDiagonal() * s.B.transpose();
    for (long k = 0; k < want; ++k) {
      Vec z(n);
      for (int i = 0; i < n; ++i) z[i] = gauss(rng);
      Vec u = s.m + s.sigma * (BD * z);
      u = u.cwiseMax(0.0).cwiseMin(1.0);
      Vec y = (u - s.m) / s.sigma;
      const double len = (C_inv_sqrt * y).norm();
      if (len > max_mahalanobis) {
        y *= max_mahalanobis / len;
        u = s.m + s.sigma * y;
      }
      Y.col(k) = y;
      points.push_back(to_box(u));
    }
    std::vector<double> values = f(points);
    const bool partial = long(values.size()) < want;
    for (double& v : values)
      if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < values.size(); ++k) {
      ++res.evaluations;
      if (values[k] < res.best_f || res.best_x.empty()) {
        res.best_f = values[k];
        res.best_x = points[k];
      }
    }
    if (partial) {
      res.stop_reason = "stopped by the objective";
      break;
    }
    if (want < st.lambda) {  // the budget ends inside a generation: no update from it
      res.stop_reason = "budget exhausted";
      break;
    }
    ++res.generations;
    ++s.generation;
    // Selection and recombination (tutorial eq. (41)-(42)).
    std::vector<int> order(static_cast<std::size_t>(want));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return values[std::size_t(a)] < values[std::size_t(b)]; });
    Vec y_w = Vec::Zero(n);
    for (int i = 0; i < st.mu; ++i) y_w += st.w[i] * Y.col(order[std::size_t(i)]);
    s.m += s.sigma * y_w;                   // c_m = 1
    s.m = s.m.cwiseMax(0.0).cwiseMin(1.0);  // a no-op up to rounding (a convex combination)
    // Step-size control (43)-(44).
    s.p_sigma = (1.0 - st.c_sigma) * s.p_sigma +
                std::sqrt(st.c_sigma * (2.0 - st.c_sigma) * st.mu_eff) * (C_inv_sqrt * y_w);
    const double ps_norm = s.p_sigma.norm();
    // Covariance matrix adaptation (45)-(47) with the h_σ stall.
    const double h_sigma_lhs =
        ps_norm / std::sqrt(1.0 - std::pow(1.0 - st.c_sigma, 2.0 * double(s.generation)));
    const double h_sigma = h_sigma_lhs < (1.4 + 2.0 / (n + 1.0)) * st.chi_n ? 1.0 : 0.0;
    s.p_c = (1.0 - st.c_c) * s.p_c + h_sigma * std::sqrt(st.c_c * (2.0 - st.c_c) * st.mu_eff) * y_w;
    const double delta_h = (1.0 - h_sigma) * st.c_c * (2.0 - st.c_c);
    Mat rank_mu = Mat::Zero(n, n);
    for (int i = 0; i < st.mu; ++i) {
      const Vec yi = Y.col(order[std::size_t(i)]);
      rank_mu += st.w[i] * yi * yi.transpose();
    }
    s.C = (1.0 + st.c_1 * delta_h - st.c_1 - st.c_mu) * s.C + st.c_1 * s.p_c * s.p_c.transpose() +
          st.c_mu * rank_mu;
    s.sigma *= std::exp(st.c_sigma / st.d_sigma * (ps_norm / st.chi_n - 1.0));
    // Eigendecomposition C = B D² Bᵀ (every generation: n is small here).
    s.C = 0.5 * (s.C + s.C.transpose());
    Eigen::SelfAdjointEigenSolver<Mat> eig(s.C);
    const Vec ev = eig.eigenvalues();
    const bool bad = eig.info() != Eigen::Success || !(ev.minCoeff() > 0.0) ||
                     ev.maxCoeff() / ev.minCoeff() > o.max_condition || !std::isfinite(s.sigma);
    if (!bad) {
      s.B = eig.eigenvectors();
      s.D = ev.cwiseSqrt();
    }
    if (bad || s.sigma * s.D.maxCoeff() < o.restart_tolerance) {
      ++res.restarts;
      reset(s, start_mean(false), o.initial_sigma);
    }
  }
  if (res.stop_reason.empty()) res.stop_reason = "budget exhausted";
  return res;
}

}  // namespace qc
