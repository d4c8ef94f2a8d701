// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Disturbance classes of the worst-case search: each is a finite parameter vector p in a box
/// [lower, upper] and a map p -> d(t) on [0, horizon]. Every d(t) the map produces satisfies
/// the class's bounds (so any point of the box is a valid disturbance, and an optimiser needs
/// only box constraints):
///  - piecewise-constant: d = p_i on the i-th of N equal pieces, |p_i| <= D;
///  - piecewise-linear:   d continuous and linear on N equal pieces, node values
///                        v_0 = p_0, v_{i+1} = clamp(v_i + p_{i+1}·Δ, -D, D) with slopes
///                        |p_{i+1}| <= R, Δ = horizon/N: |d| <= D and |d'| <= R, and every
///                        such function is reached (p_{i+1} = (v_{i+1} - v_i)/Δ);
///  - sinusoids:          d = Σ_j A_j sin(2π F_j t + φ_j), |A_j| <= A, F_j in [F_lo, F_hi],
///                        φ_j in [0, 2π]; p = (A_1, F_1, φ_1, ..., A_K, F_K, φ_K).
/// The class also gives ∫_0^t d and ∫_0^t ∫_0^s d exactly (the inner loop's f = f0 + ∫ω and
/// the plant's ∫f over a held interval, so that (14) is integrated exactly).

#include <array>
#include <string>
#include <vector>

#include "quadcert/lyapunov/subsystems.h"

namespace qc {

enum class DisturbanceClassKind { kPiecewiseConstant, kPiecewiseLinear, kSinusoids };

/// "piecewise-constant", "piecewise-linear", "sinusoids".
const char* to_string(DisturbanceClassKind k);
/// Inverse of to_string; throws InvalidInput naming the allowed words.
DisturbanceClassKind parse_disturbance_class_kind(const std::string& word);

/// Most pieces of a piecewise class: each is a parameter of the search (and for ipopt a piece
/// of the transcription, its states and defect constraints); NLopt's populations hold 10-20
/// (n + 1) points of n parameters.
inline constexpr int kMaxDisturbancePieces = 10000;
/// Most sinusoids: 3 parameters each, and every sample of every evaluation sums all of them.
inline constexpr int kMaxDisturbanceSinusoids = 1000;

/// A disturbance class with its bounds (the keys of `--set` and of the problem file).
struct DisturbanceClass {
  DisturbanceClassKind kind = DisturbanceClassKind::kPiecewiseConstant;
  double bound = 1.0;             ///< D (piecewise classes), A per sinusoid [unit of d]
  double rate_bound = 10.0;       ///< R = max |d'| (piecewise-linear) [unit of d per s]
  int pieces = 10;                ///< N (piecewise classes)
  int sinusoids = 2;              ///< K (sinusoids)
  double frequency_lo_hz = 0.1;   ///< F_lo [Hz]
  double frequency_hi_hz = 10.0;  ///< F_hi [Hz]
  double horizon_s = 20.0;        ///< the pieces divide [0, horizon] [s]

  /// Throws InvalidInput naming the key when a bound is empty, inverted or not finite.
  void validate() const;
  /// Length of the parameter vector.
  int dimension() const;
  std::vector<double> lower() const;  ///< box lower bounds of p
  std::vector<double> upper() const;  ///< box upper bounds of p
  /// Names of the parameters ("d[0]", "A[1]", ...), for the JSON.
  std::vector<std::string> parameter_names() const;
  /// The largest |d(t)| any member can have (D, or K·A for sinusoids).
  double amplitude_bound() const;
};

/// The first two integrals of a linear piece d(s) = v + slope·s from its start:
/// (∫_0^τ d, ∫_0^τ ∫_0^s d) = (v τ + slope τ²/2, v τ²/2 + slope τ³/6), exact, on scalar `S`
/// (double for qc::Disturbance, an AD scalar for the Ipopt transcription; a constant piece has
/// slope 0).
template <class S>
std::array<S, 2> linear_piece_integrals(const S& v, const S& slope, double tau) {
  return {S(v * tau + 0.5 * slope * tau * tau),
          S(0.5 * v * tau * tau + slope * (tau * tau * tau / 6.0))};
}

/// A member of a class: d(t) and its first two integrals from 0, all exact.
class Disturbance {
 public:
  /// Throws InvalidInput if `p` has the wrong length or lies outside the class's box.
  Disturbance(const DisturbanceClass& c, std::vector<double> p);
  double value(double t) const;  ///< d(t)
  /// d at time t by the formula of the piece that contains `t_piece` (for an integrator
  /// stage at a piece boundary: the step's own piece, not the next one).
  double value_on_piece(double t, double t_piece) const;
  double integral(double t) const;   ///< ∫_0^t d
  double integral2(double t) const;  ///< ∫_0^t ∫_0^s d(r) dr ds
  const std::vector<double>& parameters() const { return p_; }
  const DisturbanceClass& disturbance_class() const { return c_; }

 private:
  DisturbanceClass c_;
  std::vector<double> p_;
  std::vector<double> nodes_;  ///< piecewise-linear node values v_0..v_N
  std::vector<double> i1_;     ///< ∫_0^{t_i} d at the piece starts
  std::vector<double> i2_;     ///< ∫∫ at the piece starts
  double piece_s_ = 0.0;
  OmegaSignal sines_;  ///< the sinusoids class (the same closed forms as lyapunov-check)
  int piece_of(double t) const;
};

}  // namespace qc
