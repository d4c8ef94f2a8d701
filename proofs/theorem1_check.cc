// SPDX-License-Identifier: MIT
/// @file
/// Machine check of the algebra of Theorem 1's proof (proofs/theorem1.md) with GiNaC:
///  1. d/dΔ [Δ·atan Δ - ½·ln(1 + Δ²)] = atan Δ (the algebra behind V1 >= 0; the sign argument
///     Φ(Δ) = ∫_0^Δ atan >= 0 is stated in the write-up, not machine-checked);
///  2. the derivative of V1 along (7)-(9) equals the proof's closed form
///     -l·[m·atan(k x̃1 + l x̃2) + n·atan(l x̃2)]² - k·n·x̃2·atan(l x̃2);
///  3. the first line of the printed derivative (with n·l·x̃2·atan(l·x̃2')) is NOT the
///     derivative (erratum), while the corrected line n·l·x̃2'·atan(l·x̃2) is;
///  4. self-test: a deliberately wrong closed form is rejected by the same routine.
/// Exits 0 when every identity expected to hold holds and every one expected to fail fails.

#include <ginac/ginac.h>

#include <iostream>
#include <string>

#include "identity_check.h"

using namespace GiNaC;

using proofs::expect;

int main() {
  const realsymbol d("Delta"), x1("xt1"), x2("xt2"), m("m"), n("n"), k("k"), l("l");
  // 1. Φ' = atan.
  const ex phi = d * atan(d) - numeric(1, 2) * log(1 + pow(d, 2));
  expect("d/dDelta [Delta atan Delta - 1/2 ln(1+Delta^2)] = atan Delta", diff(phi, d), atan(d),
         true);
  expect("self-test: d/dDelta Phi = Delta/(1+Delta^2) (wrong)", diff(phi, d), d / (1 + pow(d, 2)),
         false);

  // 2. V1 and its derivative along (7)-(9).
  const ex s = k * x1 + l * x2, w = l * x2;
  const ex v1 = m * phi.subs(d == s) + n * phi.subs(d == w) + numeric(1, 2) * k * pow(x2, 2);
  const ex tau_minus_ref = -m * atan(s) - n * atan(w);  // (9) in (8): x̃2' = τ - ẍ^d
  const ex x1dot = x2, x2dot = tau_minus_ref;           // (7), (8)
  const ex v1dot = diff(v1, x1) * x1dot + diff(v1, x2) * x2dot;
  const ex closed = -l * pow(m * atan(s) + n * atan(w), 2) - k * n * x2 * atan(w);
  expect("V1' along (7)-(9) = -l[m atan(s) + n atan(l x2)]^2 - k n x2 atan(l x2)", v1dot, closed,
         true);
  // The gradient that src/loops/position_lyapunov.h implements.
  expect("dV1/dx1 = m k atan(s)", diff(v1, x1), m * k * atan(s), true);
  expect("dV1/dx2 = m l atan(s) + n l atan(l x2) + k x2", diff(v1, x2),
         m * l * atan(s) + n * l * atan(w) + k * x2, true);

  // 3. The printed first line, as printed (erratum) and corrected.
  const ex printed =
      m * (k * x1dot + l * x2dot) * atan(s) + n * l * x2 * atan(l * x2dot) + k * x2 * x2dot;
  const ex corrected =
      m * (k * x1dot + l * x2dot) * atan(s) + n * l * x2dot * atan(l * x2) + k * x2 * x2dot;
  expect("printed first line of V1' (n l x2 atan(l x2')) equals V1'", printed, v1dot, false);
  expect("corrected first line (n l x2' atan(l x2)) equals V1'", corrected, v1dot, true);

  // 4. Self-test: wrong sign of the second term must be rejected.
  const ex wrong = -l * pow(m * atan(s) + n * atan(w), 2) + k * n * x2 * atan(w);
  expect("self-test: V1' = -l[..]^2 + k n x2 atan(l x2) (wrong sign)", v1dot, wrong, false);

  // Numerical spot check of 2 at a rational point (independent of normal()).
  const exmap at{{x1, numeric(3, 7)}, {x2, numeric(-5, 11)}, {m, 5},
                 {n, numeric(1, 2)},  {k, numeric(23, 10)},  {l, numeric(15, 2)}};
  const ex num = evalf((v1dot - closed).subs(at));
  std::cout << "     numerical residual of 2 at (3/7, -5/11), Table 1 x gains: " << num << "\n";
  if (abs(ex_to<numeric>(num)) > numeric(1, 1000000000)) ++proofs::failures();

  std::cout << (proofs::failures() == 0 ? "theorem1_check: all checks passed\n"
                                        : "theorem1_check: FAILED\n");
  return proofs::failures() == 0 ? 0 : 1;
}
