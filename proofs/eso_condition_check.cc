// SPDX-License-Identifier: MIT
/// @file
/// Machine check for the ESO stability condition (proofs/eso_condition.md) with GiNaC.
/// Error system (18)-(19) with ω = 0 and fal(e, ½, δ1):
///   e1' = e2 - β1 e1,  e2' = -β2 fal(e1).
/// Candidate V = β2·∫_0^{e1} fal(s) ds + ½ e2². Checked on each branch of fal:
///   e1 > δ1 (δ1 = 0: e1 > 0):  fal = e1^½,        ∫ = (2/3) e1^{3/2}
///   e1 < -δ1:                  fal = -(-e1)^½,    ∫ = (2/3) (-e1)^{3/2}
///   |e1| <= δ1:                fal = e1/δ1^½,     ∫ = e1²/(2 δ1^½)
/// that V' = -β1 β2 e1 fal(e1) <= 0 for every β1, β2 > 0 (no relation between them needed),
/// and that ∫ is an antiderivative of fal on each branch. Self-test: a wrong V' is rejected.

#include <ginac/ginac.h>

#include <iostream>
#include <string>

#include "identity_check.h"

using namespace GiNaC;

using proofs::expect;

int main() {
  const possymbol p("p"), beta1("beta1"), beta2("beta2"), delta("delta1");
  const realsymbol e1("e1"), e2("e2");

  // Branch e1 = p > 0.
  {
    const ex fal = sqrt(p), integral = numeric(2, 3) * pow(p, numeric(3, 2));
    expect("branch e1 > 0: d/de1 (2/3) e1^(3/2) = e1^(1/2)", diff(integral, p), fal, true);
    const ex V = beta2 * integral + numeric(1, 2) * pow(e2, 2);
    const ex e1dot = e2 - beta1 * p, e2dot = -beta2 * fal;
    const ex Vdot = diff(V, p) * e1dot + diff(V, e2) * e2dot;
    expect("branch e1 > 0: V' = -beta1 beta2 e1 fal(e1)", Vdot, -beta1 * beta2 * p * fal, true);
    expect("self-test: V' = -beta1 beta2 e1 fal(e1) + beta2 e2 fal(e1)", Vdot,
           -beta1 * beta2 * p * fal + beta2 * e2 * fal, false);
  }
  // Branch e1 = -p < 0: fal(e1) = -sqrt(p); d/dt p = -e1'.
  {
    const ex fal = -sqrt(p), integral = numeric(2, 3) * pow(p, numeric(3, 2));
    // d/de1 = -d/dp
    expect("branch e1 < 0: d/de1 (2/3)(-e1)^(3/2) = fal(e1)", -diff(integral, p), fal, true);
    const ex V = beta2 * integral + numeric(1, 2) * pow(e2, 2);
    const ex e1dot = e2 - beta1 * (-p), e2dot = -beta2 * fal;
    const ex Vdot = diff(V, p) * (-e1dot) + diff(V, e2) * e2dot;
    expect("branch e1 < 0: V' = -beta1 beta2 e1 fal(e1)", Vdot, -beta1 * beta2 * (-p) * fal, true);
  }
  // Linear branch |e1| <= delta1.
  {
    const ex fal = e1 / sqrt(delta), integral = pow(e1, 2) / (2 * sqrt(delta));
    expect("branch |e1| <= delta1: d/de1 e1^2/(2 sqrt(delta1)) = e1/sqrt(delta1)",
           diff(integral, e1), fal, true);
    const ex V = beta2 * integral + numeric(1, 2) * pow(e2, 2);
    const ex Vdot = diff(V, e1) * (e2 - beta1 * e1) + diff(V, e2) * (-beta2 * fal);
    expect("branch |e1| <= delta1: V' = -beta1 beta2 e1 fal(e1)", Vdot, -beta1 * beta2 * e1 * fal,
           true);
  }
  std::cout
      << "stated, not machine-checked: e1 fal(e1) > 0 for e1 != 0 (fal is odd and increasing), so "
         "V' <= 0 with V' = 0 only on e1 = 0, where e1' = e2 forces e2 = 0 (LaSalle): the origin "
         "of (18)-(19) with omega = 0 is globally asymptotically stable for ALL beta1, beta2 > 0; "
         "beta2 > (3/4) beta1^2 is therefore not necessary.\n";
  std::cout << (proofs::failures() == 0 ? "eso_condition_check: all checks passed\n"
                                        : "eso_condition_check: FAILED\n");
  return proofs::failures() == 0 ? 0 : 1;
}
