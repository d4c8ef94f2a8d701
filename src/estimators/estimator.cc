// SPDX-License-Identifier: MIT
#include "quadcert/estimators/estimator.h"

#include <cmath>

#include "quadcert/core/error.h"

namespace qc {

void LinearEsoGains::validate(const std::string& prefix) const {
  require_positive(prefix + ".omega0", omega0_rad_s);
  require_positive(prefix + ".b0", b0);
}

Matrix2d zoh_transition(const LinearEsoGains& g, double sample_period_s) {
  const double w = g.omega0_rad_s;
  const double t = sample_period_s;
  const double decay = std::exp(-w * t);
  return {{{decay * (1.0 - w * t), decay * t}, {-decay * w * w * t, decay * (1.0 + w * t)}}};
}

namespace {

/// (16)-(17), forward Euler: the simulator's qc::NonlinearEso itself.
class NonlinearEulerEstimator final : public Estimator {
 public:
  NonlinearEulerEstimator(const EsoGains& g, double t) : eso_(g, t) {}
  void reset(double z1, double z2) override { eso_.reset(z1, z2); }
  void update(double y, double u) override { eso_.update(y, u); }
  double z1() const override { return eso_.z1(); }
  double z2() const override { return eso_.z2(); }
  std::string name() const override { return to_string(EstimatorKind::kNonlinearEuler); }

 private:
  NonlinearEso eso_;
};

/// (16)-(17), Heun (explicit trapezoidal RK2), y and u held over [kT, (k+1)T]:
///   k1 = rhs(z[k]),  k2 = rhs(z[k] + T·k1),  z[k+1] = z[k] + T/2·(k1 + k2).
class NonlinearHeunEstimator final : public Estimator {
 public:
  NonlinearHeunEstimator(const EsoGains& g, double t) : g_(g), t_(t) {}
  void reset(double z1, double z2) override { z_ = {z1, z2}; }
  void update(double y, double u) override {
    z_ = observer_heun_step([this, y, u](double a, double b) { return eso_rhs(g_, a, b, y, u); },
                            z_, t_);
  }
  double z1() const override { return z_[0]; }
  double z2() const override { return z_[1]; }
  std::string name() const override { return to_string(EstimatorKind::kNonlinearHeun); }

 private:
  EsoGains g_;
  double t_;
  std::array<double, 2> z_{};
};

/// Linear ESO, forward Euler: z[k+1] = z[k] + T·linear_eso_rhs(z[k], y[k], u[k]).
class LinearEulerEstimator final : public Estimator {
 public:
  LinearEulerEstimator(const LinearEsoGains& g, double t) : g_(g), t_(t) {}
  void reset(double z1, double z2) override { z_ = {z1, z2}; }
  void update(double y, double u) override {
    z_ = observer_euler_step(
        [this, y, u](double a, double b) { return linear_eso_rhs(g_, a, b, y, u); }, z_, t_);
  }
  double z1() const override { return z_[0]; }
  double z2() const override { return z_[1]; }
  std::string name() const override { return to_string(EstimatorKind::kLinearEuler); }

 private:
  LinearEsoGains g_;
  double t_;
  std::array<double, 2> z_{};
};

/// Linear ESO, exact under zero-order hold of y and u. With y, u held, the equilibrium of
/// linear_eso_rhs is z* = (y, -b0·u) (both right sides vanish there), and z - z* obeys the
/// error system d/dt (z - z*) = A·(z - z*), so
///   z[k+1] = z* + Φ·(z[k] - z*),   Φ = zoh_transition() = exp(A·T).
class LinearZohEstimator final : public Estimator {
 public:
  LinearZohEstimator(const LinearEsoGains& g, double t) : g_(g), phi_(zoh_transition(g, t)) {}
  void reset(double z1, double z2) override { z_ = {z1, z2}; }
  void update(double y, double u) override {
    const double d1 = z_[0] - y;
    const double d2 = z_[1] + g_.b0 * u;
    z_[0] = y + phi_[0][0] * d1 + phi_[0][1] * d2;
    z_[1] = -g_.b0 * u + phi_[1][0] * d1 + phi_[1][1] * d2;
  }
  double z1() const override { return z_[0]; }
  double z2() const override { return z_[1]; }
  std::string name() const override { return to_string(EstimatorKind::kLinearZoh); }

 private:
  LinearEsoGains g_;
  Matrix2d phi_;
  std::array<double, 2> z_{};
};

}  // namespace

EstimatorKind parse_estimator_kind(const std::string& name, const std::string& key) {
  for (auto k : {EstimatorKind::kNonlinearEuler, EstimatorKind::kNonlinearHeun,
                 EstimatorKind::kLinearEuler, EstimatorKind::kLinearZoh}) {
    if (name == to_string(k)) return k;
  }
  throw InvalidInput(key + " = \"" + name +
                     "\": must be one of \"nleso-euler\", \"nleso-heun\", \"leso-euler\", "
                     "\"leso-zoh\"");
}

std::string to_string(EstimatorKind kind) {
  switch (kind) {
    case EstimatorKind::kNonlinearEuler:
      return "nleso-euler";
    case EstimatorKind::kNonlinearHeun:
      return "nleso-heun";
    case EstimatorKind::kLinearEuler:
      return "leso-euler";
    case EstimatorKind::kLinearZoh:
      return "leso-zoh";
  }
  return "?";
}

bool is_nonlinear(EstimatorKind kind) {
  return kind == EstimatorKind::kNonlinearEuler || kind == EstimatorKind::kNonlinearHeun;
}

void EstimatorOptions::validate(const std::string& prefix) const {
  require_positive(prefix + ".sample_period_s", sample_period_s);
  if (is_nonlinear(kind)) {
    nonlinear.validate(prefix);
  } else {
    linear.validate(prefix);
  }
}

std::unique_ptr<Estimator> make_estimator(const EstimatorOptions& o) {
  o.validate();
  switch (o.kind) {
    case EstimatorKind::kNonlinearEuler:
      return std::make_unique<NonlinearEulerEstimator>(o.nonlinear, o.sample_period_s);
    case EstimatorKind::kNonlinearHeun:
      return std::make_unique<NonlinearHeunEstimator>(o.nonlinear, o.sample_period_s);
    case EstimatorKind::kLinearEuler:
      return std::make_unique<LinearEulerEstimator>(o.linear, o.sample_period_s);
    case EstimatorKind::kLinearZoh:
      return std::make_unique<LinearZohEstimator>(o.linear, o.sample_period_s);
  }
  throw InvalidInput("estimator.kind: unknown");
}

}  // namespace qc
