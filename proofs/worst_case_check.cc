// SPDX-License-Identifier: MIT
/// @file
/// Machine check for the worst cases of proofs/worst_case.md with GiNaC.
/// Part A, the ESO error system (18)-(19) in fal's linear region (β2' = β2·δ1^(α-1)):
///  - continuous: E1/Ω = -1/(s² + β1 s + β2'), E2/Ω = -(s + β1)/(s² + β1 s + β2'); the
///    impulse response of (s + β1)/((s-λ1)(s-λ2)) is A e^{λ1 t} + B e^{λ2 t} with
///    A = (λ1 + β1)/(λ1 - λ2), B = (λ2 + β1)/(λ2 - λ1): A + B = 1 and A - (-B) = 1, and both
///    transfer functions at s = 0 give the L1 norms of sign-constant impulse responses;
///  - discrete (the ESO as the controller runs it, forward Euler at T, the plant exact with ω
///    constant over the step): the fixed point of e ← M e + g W is e1 = -W/β2',
///    e2 = -W (β1/β2' - T/2).
/// Part B, the error system (7)-(9) with constant d = D: (x̃1, x̃2) = (tan(D/m)/k, 0) is an
/// equilibrium, and its linearisation has trace < 0 and determinant > 0 (written as sums of
/// positive terms). Self-tests: wrong identities are rejected.

#include <ginac/ginac.h>

#include <iostream>

#include "identity_check.h"

using namespace GiNaC;
using proofs::expect;

int main() {
  const possymbol beta1("beta1"), b2("beta2p"), T("T"), W("W"), t("t");
  const realsymbol s("s");
  // ---- Part A, continuous -------------------------------------------------------------------
  {
    const ex root = sqrt(beta1 * beta1 - 4 * b2);
    const ex l1 = (-beta1 + root) / 2, l2 = (-beta1 - root) / 2;
    const ex A = (l1 + beta1) / (l1 - l2), B = (l2 + beta1) / (l2 - l1);
    expect("poles: (s - l1)(s - l2) = s^2 + beta1 s + beta2'", expand((s - l1) * (s - l2)),
           s * s + beta1 * s + b2, true);
    expect("partial fractions: A/(s-l1) + B/(s-l2) = (s + beta1)/((s-l1)(s-l2))",
           A / (s - l1) + B / (s - l2), (s + beta1) / ((s - l1) * (s - l2)), true);
    expect("A + B = 1 (impulse response of e2 is 1 at t = 0)", A + B, 1, true);
    // B < 0 < A for real poles (root < beta1), and A - |B| = A + B = 1 > 0 with l1 > l2:
    // A e^{l1 t} >= A e^{l2 t} > |B| e^{l2 t}, so the e2 response never changes sign.
    expect("A = (beta1 + root)/(2 root) > 0", A, (beta1 + root) / (2 * root), true);
    expect("B = -(beta1 - root)/(2 root) < 0", B, -(beta1 - root) / (2 * root), true);
    const ex H1 = -1 / (s * s + beta1 * s + b2), H2 = -(s + beta1) / (s * s + beta1 * s + b2);
    expect("H1(0) = -1/beta2'", H1.subs(s == 0), -1 / b2, true);
    expect("H2(0) = -beta1/beta2'", H2.subs(s == 0), -beta1 / b2, true);
    expect("self-test: H2(0) = -1/beta2'", H2.subs(s == 0), -1 / b2, false);
  }
  // ---- Part A, discrete ---------------------------------------------------------------------
  {
    // e1[k+1] = (1 - T beta1) e1 + T e2 - W T²/2,  e2[k+1] = -T beta2' e1 + e2 - W T.
    const realsymbol e1("e1"), e2("e2");
    const ex e1f = -W / b2, e2f = -W * (beta1 / b2 - T / 2);
    const ex n1 = (1 - T * beta1) * e1 + T * e2 - W * T * T / 2;
    const ex n2 = -T * b2 * e1 + e2 - W * T;
    expect("discrete fixed point, e1", n1.subs(lst{e1 == e1f, e2 == e2f}), e1f, true);
    expect("discrete fixed point, e2", n2.subs(lst{e1 == e1f, e2 == e2f}), e2f, true);
    expect("self-test: continuous e2 in the e1 update is not a fixed point",
           n1.subs(lst{e1 == e1f, e2 == -W * beta1 / b2}), e1f, false);
  }
  // ---- Part B -------------------------------------------------------------------------------
  {
    const possymbol m("m"), n("n"), k("k"), l("l"), D("D");
    const realsymbol x1("x1"), x2("x2");
    const ex accel = -m * atan(k * x1 + l * x2) - n * atan(l * x2) + D;  // (9) + d
    const ex X = tan(D / m) / k;
    // atan(tan θ) = θ needs |θ| < π/2, i.e. |D| < m π/2: the hypothesis of part B.
    const auto principal = [](const ex& e) { return e.subs(atan(tan(wild(0))) == wild(0)); };
    expect("x2' = 0 at (tan(D/m)/k, 0) for D < m pi/2",
           principal(accel.subs(lst{x1 == X, x2 == 0})), 0, true);
    expect("self-test: x2' != 0 at (tan(D/(m+n))/k, 0)",
           principal(accel.subs(lst{x1 == tan(D / (m + n)) / k, x2 == 0})), 0, false);
    // Jacobian [[0, 1], [a21, a22]] at the equilibrium, q = 1 + tan(D/m)².
    const ex a21 = diff(accel, x1).subs(lst{x1 == X, x2 == 0});
    const ex a22 = diff(accel, x2).subs(lst{x1 == X, x2 == 0});
    const ex q = 1 + pow(tan(D / m), 2);
    expect("det = -a21 = m k / q > 0", -a21, m * k / q, true);
    expect("trace = a22 = -(m l / q + n l) < 0", a22, -(m * l / q + n * l), true);
  }
  std::cout << (proofs::failures() == 0 ? "all checks passed\n" : "CHECKS FAILED\n");
  return proofs::failures() == 0 ? 0 : 1;
}
