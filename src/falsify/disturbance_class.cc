// SPDX-License-Identifier: MIT
#include "quadcert/falsify/disturbance_class.h"

#include <algorithm>
#include <cmath>

#include "quadcert/core/error.h"
#include "quadcert/core/scalar.h"

namespace qc {

namespace {
constexpr double kTwoPi = 2.0 * kPi;
/// Parameter vectors are accepted this far outside the box (relative to the bound): an
/// optimiser's iterate may overshoot a bound by rounding.
constexpr double kBoxSlack = 1e-12;
}  // namespace

const char* to_string(DisturbanceClassKind k) {
  switch (k) {
    case DisturbanceClassKind::kPiecewiseConstant:
      return "piecewise-constant";
    case DisturbanceClassKind::kPiecewiseLinear:
      return "piecewise-linear";
    case DisturbanceClassKind::kSinusoids:
      return "sinusoids";
  }
  return "?";
}

DisturbanceClassKind parse_disturbance_class_kind(const std::string& word) {
  for (auto k : {DisturbanceClassKind::kPiecewiseConstant, DisturbanceClassKind::kPiecewiseLinear,
                 DisturbanceClassKind::kSinusoids}) {
    if (word == to_string(k)) return k;
  }
  throw InvalidInput("class = " + word +
                     ": unknown disturbance class (allowed: piecewise-constant, "
                     "piecewise-linear, sinusoids)");
}

void DisturbanceClass::validate() const {
  require(std::isfinite(bound) && bound > 0.0, "bound", bound, "finite and > 0 (|d| <= bound)");
  require(std::isfinite(horizon_s) && horizon_s > 0.0, "horizon_s", horizon_s, "finite and > 0");
  switch (kind) {
    case DisturbanceClassKind::kPiecewiseLinear:
      require(std::isfinite(rate_bound) && rate_bound > 0.0, "rate_bound", rate_bound,
              "finite and > 0 (|d'| <= rate_bound)");
      [[fallthrough]];
    case DisturbanceClassKind::kPiecewiseConstant:
      require(pieces >= 1 && pieces <= kMaxDisturbancePieces, "pieces", pieces,
              "in [1, " + std::to_string(kMaxDisturbancePieces) +
                  "] (each piece is a parameter of the search; NLopt's populations hold 10-20 "
                  "(n + 1) points of n parameters)");
      break;
    case DisturbanceClassKind::kSinusoids:
      require(sinusoids >= 1 && sinusoids <= kMaxDisturbanceSinusoids, "sinusoids", sinusoids,
              "in [1, " + std::to_string(kMaxDisturbanceSinusoids) +
                  "] (3 parameters each; every sample of every evaluation sums all of them)");
      require(std::isfinite(frequency_lo_hz) && frequency_lo_hz > 0.0, "frequency_lo_hz",
              frequency_lo_hz, "finite and > 0");
      require(std::isfinite(frequency_hi_hz) && frequency_hi_hz >= frequency_lo_hz,
              "frequency_hi_hz", frequency_hi_hz,
              "finite and >= frequency_lo_hz = " + std::to_string(frequency_lo_hz));
      break;
  }
}

int DisturbanceClass::dimension() const {
  switch (kind) {
    case DisturbanceClassKind::kPiecewiseConstant:
      return pieces;
    case DisturbanceClassKind::kPiecewiseLinear:
      return pieces + 1;
    case DisturbanceClassKind::kSinusoids:
      return 3 * sinusoids;
  }
  return 0;
}

std::vector<double> DisturbanceClass::lower() const {
  std::vector<double> lo(static_cast<std::size_t>(dimension()));
  switch (kind) {
    case DisturbanceClassKind::kPiecewiseConstant:
      std::fill(lo.begin(), lo.end(), -bound);
      break;
    case DisturbanceClassKind::kPiecewiseLinear:
      lo[0] = -bound;
      std::fill(lo.begin() + 1, lo.end(), -rate_bound);
      break;
    case DisturbanceClassKind::kSinusoids:
      for (int j = 0; j < sinusoids; ++j) {
        lo[std::size_t(3 * j)] = -bound;
        lo[std::size_t(3 * j + 1)] = frequency_lo_hz;
        lo[std::size_t(3 * j + 2)] = 0.0;
      }
      break;
  }
  return lo;
}

std::vector<double> DisturbanceClass::upper() const {
  std::vector<double> hi(static_cast<std::size_t>(dimension()));
  switch (kind) {
    case DisturbanceClassKind::kPiecewiseConstant:
      std::fill(hi.begin(), hi.end(), bound);
      break;
    case DisturbanceClassKind::kPiecewiseLinear:
      hi[0] = bound;
      std::fill(hi.begin() + 1, hi.end(), rate_bound);
      break;
    case DisturbanceClassKind::kSinusoids:
      for (int j = 0; j < sinusoids; ++j) {
        hi[std::size_t(3 * j)] = bound;
        hi[std::size_t(3 * j + 1)] = frequency_hi_hz;
        hi[std::size_t(3 * j + 2)] = kTwoPi;
      }
      break;
  }
  return hi;
}

std::vector<std::string> DisturbanceClass::parameter_names() const {
  std::vector<std::string> names;
  const int n = dimension();
  for (int i = 0; i < n; ++i) {
    const std::string idx = std::to_string(i);
    switch (kind) {
      case DisturbanceClassKind::kPiecewiseConstant:
        names.push_back("d[" + idx + "]");
        break;
      case DisturbanceClassKind::kPiecewiseLinear:
        names.push_back(i == 0 ? std::string("d[0]") : "slope[" + std::to_string(i - 1) + "]");
        break;
      case DisturbanceClassKind::kSinusoids: {
        static const char* const kField[3] = {"amplitude", "frequency_hz", "phase_rad"};
        names.push_back(std::string(kField[i % 3]) + "[" + std::to_string(i / 3) + "]");
        break;
      }
    }
  }
  return names;
}

double DisturbanceClass::amplitude_bound() const {
  return kind == DisturbanceClassKind::kSinusoids ? bound * double(sinusoids) : bound;
}

namespace {
OmegaSignal as_sinusoids(const std::vector<double>& p) {
  OmegaSignal s;
  for (std::size_t j = 0; j + 2 < p.size(); j += 3) {
    s.amplitude.push_back(p[j]);
    s.frequency_hz.push_back(p[j + 1]);
    s.phase_rad.push_back(p[j + 2]);
  }
  return s;
}
}  // namespace

Disturbance::Disturbance(const DisturbanceClass& c, std::vector<double> p)
    : c_(c), p_(std::move(p)) {
  require(int(p_.size()) == c_.dimension(), "parameters", p_.size(),
          "of length " + std::to_string(c_.dimension()) + " for class " + to_string(c_.kind));
  const auto lo = c_.lower(), hi = c_.upper();
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double slack = kBoxSlack * std::fmax(1.0, std::fmax(std::abs(lo[i]), std::abs(hi[i])));
    require(std::isfinite(p_[i]) && p_[i] >= lo[i] - slack && p_[i] <= hi[i] + slack,
            "parameter " + std::to_string(i), p_[i],
            "in [" + std::to_string(lo[i]) + ", " + std::to_string(hi[i]) + "]");
    p_[i] = std::clamp(p_[i], lo[i], hi[i]);
  }
  if (c_.kind == DisturbanceClassKind::kSinusoids) {
    sines_ = as_sinusoids(p_);
    return;
  }
  const int n = c_.pieces;
  piece_s_ = c_.horizon_s / double(n);
  if (c_.kind == DisturbanceClassKind::kPiecewiseLinear) {
    nodes_.resize(std::size_t(n + 1));
    nodes_[0] = p_[0];
    for (int i = 0; i < n; ++i) {
      nodes_[std::size_t(i + 1)] = std::clamp(
          nodes_[std::size_t(i)] + p_[std::size_t(i + 1)] * piece_s_, -c_.bound, c_.bound);
    }
  }
  i1_.assign(std::size_t(n + 1), 0.0);
  i2_.assign(std::size_t(n + 1), 0.0);
  const double h = piece_s_;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = std::size_t(i);
    const bool constant = c_.kind == DisturbanceClassKind::kPiecewiseConstant;
    const double v = constant ? p_[k] : nodes_[k];
    const double s = constant ? 0.0 : (nodes_[k + 1] - nodes_[k]) / h;
    const auto in = linear_piece_integrals(v, s, h);
    i1_[k + 1] = i1_[k] + in[0];
    i2_[k + 1] = i2_[k] + i1_[k] * h + in[1];
  }
}

int Disturbance::piece_of(double t) const {
  const int i = int(std::floor(t / piece_s_));
  return std::clamp(i, 0, c_.pieces - 1);
}

double Disturbance::value(double t) const {
  if (c_.kind == DisturbanceClassKind::kSinusoids) return sines_.omega(t);
  const int i = piece_of(t);
  const std::size_t k = std::size_t(i);
  if (c_.kind == DisturbanceClassKind::kPiecewiseConstant) return p_[k];
  const double tau = t - double(i) * piece_s_;
  return nodes_[k] + (nodes_[k + 1] - nodes_[k]) / piece_s_ * tau;
}

double Disturbance::value_on_piece(double t, double t_piece) const {
  if (c_.kind == DisturbanceClassKind::kSinusoids) return sines_.omega(t);
  const int i = piece_of(t_piece);
  const std::size_t k = std::size_t(i);
  if (c_.kind == DisturbanceClassKind::kPiecewiseConstant) return p_[k];
  const double tau = t - double(i) * piece_s_;
  return nodes_[k] + (nodes_[k + 1] - nodes_[k]) / piece_s_ * tau;
}

double Disturbance::integral(double t) const {
  if (c_.kind == DisturbanceClassKind::kSinusoids) return sines_.f(t);
  const int i = piece_of(t);
  const std::size_t k = std::size_t(i);
  const double tau = t - double(i) * piece_s_;
  if (c_.kind == DisturbanceClassKind::kPiecewiseConstant)
    return i1_[k] + linear_piece_integrals(p_[k], 0.0, tau)[0];
  const double s = (nodes_[k + 1] - nodes_[k]) / piece_s_;
  return i1_[k] + linear_piece_integrals(nodes_[k], s, tau)[0];
}

double Disturbance::integral2(double t) const {
  if (c_.kind == DisturbanceClassKind::kSinusoids) return sines_.f_integral(t);
  const int i = piece_of(t);
  const std::size_t k = std::size_t(i);
  const double tau = t - double(i) * piece_s_;
  if (c_.kind == DisturbanceClassKind::kPiecewiseConstant)
    return i2_[k] + i1_[k] * tau + linear_piece_integrals(p_[k], 0.0, tau)[1];
  const double s = (nodes_[k + 1] - nodes_[k]) / piece_s_;
  return i2_[k] + i1_[k] * tau + linear_piece_integrals(nodes_[k], s, tau)[1];
}

}  // namespace qc
