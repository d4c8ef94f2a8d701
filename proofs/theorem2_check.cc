// SPDX-License-Identifier: MIT
/// @file
/// Machine check of the algebra of the inner loop (§4.1) and of Theorem 2's proof
/// (proofs/theorem2.md) with GiNaC. States: x1 (rate), f = x2 (total disturbance), z1, z2
/// (ESO), v (rate reference). fal(e1) and fal(ζ) enter only as values (no derivative of fal
/// is needed), so they are kept as abstract symbols F_e1, F_zeta. Time derivative of an
/// expression: D(E) = Σ ∂E/∂q · q' over the states q, with
///   x1' = f + b·u (plant (13)/(14); b = b0 is Theorem 2's assumption),  f' = ω   (15)
///   z1' = z2 - β1 e1 + b0 u (16),  z2' = -β2 fal(e1) (17),  u = (α1 fal(ζ) - z2)/b0 (20)
/// Checked: ζ = s1 - e1; (18)-(19) from (14)-(17); s1' as the text states; (22) with ũ = u;
/// ζ' = v' + β1 e1 - α1 fal(ζ), also when b ≠ b0; both printed lines of V3'; and self-tests
/// (wrong identities must be rejected). The inequality steps (|ζ(v' + β1 e1)| <= M1|ζ| and
/// -α1 ζ fal(ζ) + M1 |ζ| < 0 for |ζ| > ζ0) are not algebra: the numerical checker evaluates them.

#include <ginac/ginac.h>

#include <iostream>
#include <string>

#include "identity_check.h"

using namespace GiNaC;

using proofs::expect;

int main() {
  const realsymbol x1("x1"), f("f"), z1("z1"), z2("z2"), v("v");
  const realsymbol vdot("vdot"), omega("omega"), b0("b0"), b("b"), beta1("beta1"), beta2("beta2"),
      alpha1("alpha1"), fal_e1("F_e1"), fal_zeta("F_zeta");
  const ex e1 = z1 - x1, e2 = z2 - f, zeta = v - z1, s1 = v - x1;
  const ex u = (alpha1 * fal_zeta - z2) / b0;  // (20), fal(ζ) abstract

  // D(E) along the loop with plant gain `gain` (b0 for Theorem 2, b for a mismatch).
  const auto D = [&](const ex& E, const ex& gain) {
    return diff(E, x1) * (f + gain * u) + diff(E, f) * omega +
           diff(E, z1) * (z2 - beta1 * e1 + b0 * u) + diff(E, z2) * (-beta2 * fal_e1) +
           diff(E, v) * vdot;
  };

  expect("zeta = s1 - e1", zeta, s1 - e1, true);
  expect("(18) e1' = e2 - beta1 e1 (exact b0)", D(e1, b0), e2 - beta1 * e1, true);
  expect("(19) e2' = -omega - beta2 fal(e1)", D(e2, b0), -omega - beta2 * fal_e1, true);
  expect("(18) with b != b0 needs the extra term (b0 - b) u", D(e1, b),
         e2 - beta1 * e1 + (b0 - b) * u, true);
  expect("self-test: (18) with b != b0 without the extra term", D(e1, b), e2 - beta1 * e1, false);
  expect("text: s1' = v' - alpha1 fal(zeta) + e2", D(s1, b0), vdot - alpha1 * fal_zeta + e2, true);
  expect("(22): s1' = v' - f - b0 u (reading u~ as u)", D(s1, b0), vdot - f - b0 * u, true);
  const ex zeta_dot = vdot + beta1 * e1 - alpha1 * fal_zeta;
  expect("zeta' = v' + beta1 e1 - alpha1 fal(zeta) (exact b0)", D(zeta, b0), zeta_dot, true);
  expect("zeta' = v' + beta1 e1 - alpha1 fal(zeta) also for b != b0", D(zeta, b), zeta_dot, true);
  expect("self-test: zeta' = v' - beta1 e1 - alpha1 fal(zeta) (wrong sign)", D(zeta, b0),
         vdot - beta1 * e1 - alpha1 * fal_zeta, false);

  // V3 = ½(s1 - e1)² and the two printed lines of its derivative.
  const ex v3 = numeric(1, 2) * pow(s1 - e1, 2);
  const ex line1 = (s1 - e1) * (vdot - alpha1 * fal_zeta + e2 - (e2 - beta1 * e1));
  const ex line2 = -(s1 - e1) * alpha1 * fal_zeta + (s1 - e1) * (vdot + beta1 * e1);
  expect("V3' = printed line 1", D(v3, b0), line1, true);
  expect("V3' = printed line 2: -zeta alpha1 fal(zeta) + zeta (v' + beta1 e1)", D(v3, b0), line2,
         true);
  expect("V3' = line 2 also for b != b0", D(v3, b), line2, true);
  expect("self-test: V3' = -zeta alpha1 fal(zeta) + zeta (v' - beta1 e1)", D(v3, b0),
         -(s1 - e1) * alpha1 * fal_zeta + (s1 - e1) * (vdot - beta1 * e1), false);

  std::cout
      << "not machine-checked (inequalities, see proofs/theorem2.md): |zeta (v' + beta1 e1)| <= M1 "
         "|zeta|;"
         " -alpha1 zeta fal(zeta) + M1 |zeta| < 0 for |zeta| > zeta0 with fal(zeta0) = M1/alpha1\n";
  std::cout << (proofs::failures() == 0 ? "theorem2_check: all checks passed\n"
                                        : "theorem2_check: FAILED\n");
  return proofs::failures() == 0 ? 0 : 1;
}
