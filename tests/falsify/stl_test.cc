// SPDX-License-Identifier: MIT
// STL requirements of quadcert falsify: robustness of every operator and of nestings against
// values derived by hand, against a naive O(n·w) evaluator written here from the definitions
// (random formulas and signals, seeded), the Boolean semantics (ρ > 0 iff satisfied on traces
// where ρ cannot be 0), the duality G φ = not F not φ, Lemire's sliding window against a
// naive one, and the parser's errors naming the column.
#include "quadcert/falsify/stl.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "quadcert/core/error.h"

namespace qc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const std::vector<std::string> kSignals = {"x", "y", "z"};

/// ρ at every sample of `text` on x, y (z unused) with period T.
std::vector<double> rho(const std::string& text, const std::vector<double>& x,
                        const std::vector<double>& y, double T = 1.0) {
  const StlFormula f = parse_stl(text, kSignals);
  StlTrace tr;
  tr.sample_period_s = T;
  for (const auto& s : f.signals) tr.columns.push_back(s == "x" ? x : y);
  return stl_robustness_signal(f, tr, f.root());
}

// The hand-derived cases share x = [1, 3, 2, 5, 0] and y = [-2, 0.5, -1, 1, 3] at T = 1 s:
//   x <= 4:        4 - x          = [ 3,  1,  2, -1,  4]
//   x >= 2:        x - 2          = [-1,  1,  0,  3, -2]
//   abs(y) <= 1.5: 1.5 - |y|      = [-0.5, 1, 0.5, 0.5, -1.5]
const std::vector<double> kX = {1, 3, 2, 5, 0};
const std::vector<double> kY = {-2, 0.5, -1, 1, 3};

TEST(Stl, PredicatesAreTheSignedDistanceToTheBound) {
  EXPECT_EQ(rho("x <= 4", kX, kY), (std::vector<double>{3, 1, 2, -1, 4}));
  EXPECT_EQ(rho("x >= 2", kX, kY), (std::vector<double>{-1, 1, 0, 3, -2}));
  EXPECT_EQ(rho("abs(y) <= 1.5", kX, kY), (std::vector<double>{-0.5, 1, 0.5, 0.5, -1.5}));
  // A constant on the left: 4 >= x is x <= 4; strict comparisons have the same robustness.
  EXPECT_EQ(rho("4 >= x", kX, kY), rho("x <= 4", kX, kY));
  EXPECT_EQ(rho("x < 4", kX, kY), rho("x <= 4", kX, kY));
  // Two signals: x <= y gives y - x = [-3, -2.5, -3, -4, 3].
  EXPECT_EQ(rho("x <= y", kX, kY), (std::vector<double>{-3, -2.5, -3, -4, 3}));
  // A negative constant: y >= -1 gives y + 1 = [-1, 1.5, 0, 2, 4].
  EXPECT_EQ(rho("y >= -1", kX, kY), (std::vector<double>{-1, 1.5, 0, 2, 4}));
}

TEST(Stl, BooleanConnectivesAreNegationMinMax) {
  // not: -(x - 2) = [1, -1, 0, -3, 2].
  EXPECT_EQ(rho("not x >= 2", kX, kY), (std::vector<double>{1, -1, -0.0, -3, 2}));
  // and: min([-1,1,0,3,-2], [-0.5,1,0.5,0.5,-1.5]) = [-1, 1, 0, 0.5, -2].
  EXPECT_EQ(rho("x >= 2 and abs(y) <= 1.5", kX, kY), (std::vector<double>{-1, 1, 0, 0.5, -2}));
  EXPECT_EQ(rho("x >= 2 && abs(y) <= 1.5", kX, kY), rho("x >= 2 and abs(y) <= 1.5", kX, kY));
  // or: max of the same = [-0.5, 1, 0.5, 3, -1.5].
  EXPECT_EQ(rho("x >= 2 or abs(y) <= 1.5", kX, kY), (std::vector<double>{-0.5, 1, 0.5, 3, -1.5}));
  // implies: max(-(x - 2), 1.5 - |y|) = max([1,-1,0,-3,2], [-0.5,1,0.5,0.5,-1.5])
  //        = [1, 1, 0.5, 0.5, 2].
  EXPECT_EQ(rho("x >= 2 -> abs(y) <= 1.5", kX, kY), (std::vector<double>{1, 1, 0.5, 0.5, 2}));
  EXPECT_EQ(rho("x >= 2 implies abs(y) <= 1.5", kX, kY), rho("x >= 2 -> abs(y) <= 1.5", kX, kY));
}

TEST(Stl, AlwaysAndEventuallyAreWindowMinMaxCutAtTheTraceEnd) {
  // G[1,2] (x <= 4) on [3, 1, 2, -1, 4]: k=0 min(1, 2) = 1; k=1 min(2, -1) = -1;
  // k=2 min(-1, 4) = -1; k=3 window {4} = 4; k=4 window empty = +inf.
  EXPECT_EQ(rho("G[1,2] x <= 4", kX, kY), (std::vector<double>{1, -1, -1, 4, kInf}));
  // F[0,1] (x >= 2) on [-1, 1, 0, 3, -2]: max(-1,1)=1, max(1,0)=1, max(0,3)=3, max(3,-2)=3, -2.
  EXPECT_EQ(rho("F[0,1] x >= 2", kX, kY), (std::vector<double>{1, 1, 3, 3, -2}));
  // F[4,9] (x >= 2): only k = 0 has a sample (j = 4): -2; the others -inf.
  EXPECT_EQ(rho("F[4,9] x >= 2", kX, kY), (std::vector<double>{-2, -kInf, -kInf, -kInf, -kInf}));
  // Seconds map to samples: at T = 0.5 s, [0.4, 1.1] is samples ceil(0.8) = 1 .. floor(2.2) = 2,
  // the same window as G[1,2] at T = 1 s.
  EXPECT_EQ(rho("G[0.4,1.1] x <= 4", kX, kY, 0.5), rho("G[1,2] x <= 4", kX, kY, 1.0));
  // An end on a sample instant counts although a / T is not exact in binary: [0, 0.3] at
  // T = 0.1 is 4 samples (0.3 / 0.1 = 2.9999999999999996).
  EXPECT_EQ(rho("G[0,0.3] x <= 4", kX, kY, 0.1), (std::vector<double>{-1, -1, -1, -1, 4}));
}

TEST(Stl, BoundedUntilFollowsTheDefinition) {
  // φ = x <= 4: [3, 1, 2, -1, 4]; ψ = x >= 2: [-1, 1, 0, 3, -2]. φ U[1,3] ψ at k is
  // max over j in [k+1, k+3] of min(ψ_j, min φ_k..φ_j):
  //   k=0: j=1 min(1, min(3,1)) = 1; j=2 min(0, 1) = 0; j=3 min(3, -1) = -1  -> 1
  //   k=1: j=2 min(0, min(1,2)) = 0; j=3 min(3, -1) = -1; j=4 min(-2, -1) = -2 -> 0
  //   k=2: j=3 min(3, min(2,-1)) = -1; j=4 min(-2, -1) = -2                     -> -1
  //   k=3: j=4 min(-2, min(-1, 4)) = -2                                          -> -2
  //   k=4: no j                                                                  -> -inf
  EXPECT_EQ(rho("x <= 4 U[1,3] x >= 2", kX, kY), (std::vector<double>{1, 0, -1, -2, -kInf}));
  // U[0,0] is ψ and φ now: min(ψ_k, φ_k) = [-1, 1, 0, -1, -2].
  EXPECT_EQ(rho("x <= 4 U[0,0] x >= 2", kX, kY), (std::vector<double>{-1, 1, 0, -1, -2}));
}

TEST(Stl, NestedOperatorsComposeAsDerived) {
  // F[0,1] (x >= 2) = [1, 1, 3, 3, -2] (above); G[0,2] of it: min(1,1,3)=1, min(1,3,3)=1,
  // min(3,3,-2)=-2, min(3,-2)=-2, -2.
  EXPECT_EQ(rho("G[0,2] F[0,1] x >= 2", kX, kY), (std::vector<double>{1, 1, -2, -2, -2}));
  // F[0,4] (x >= 2 and abs(y) <= 1.5) at 0: max of [-1, 1, 0, 0.5, -2] = 1.
  EXPECT_EQ(rho("F[0,4] (x >= 2 and abs(y) <= 1.5)", kX, kY)[0], 1.0);
  // G[0,4] (x >= 2 -> F[0,1] abs(y) <= 1.5): F[0,1] of [-0.5,1,0.5,0.5,-1.5] =
  // [1, 1, 0.5, 0.5, -1.5]; implies: max(-[-1,1,0,3,-2], that) = max([1,-1,0,-3,2], that) =
  // [1, 1, 0.5, 0.5, 2]; G over all = 0.5.
  EXPECT_EQ(rho("G[0,4] (x >= 2 -> F[0,1] abs(y) <= 1.5)", kX, kY)[0], 0.5);
  // not G[0,1] (x <= 4) at 0: -min(3, 1) = -1.
  EXPECT_EQ(rho("not G[0,1] (x <= 4)", kX, kY)[0], -1.0);
  // (G[0,1] x <= 4) U[2,3] (y >= 0): φ' = G[0,1] (x <= 4) = [1, 1, -1, -1, 4]; ψ' = y =
  // [-2, 0.5, -1, 1, 3]; at 0: j=2 min(-1, min(1,1,-1)) = -1; j=3 min(1, -1) = -1 -> -1.
  EXPECT_EQ(rho("(G[0,1] x <= 4) U[2,3] (y >= 0)", kX, kY)[0], -1.0);
}

TEST(Stl, RobustnessZeroLeavesTheBooleanVerdictOpen) {
  // x = 1: x <= 1 holds with ρ = 0; x < 1 fails with the same ρ = 0; so does not (x <= 1)
  // (ρ = -0). The semantics promises only ρ > 0 => satisfied and ρ < 0 => violated.
  const std::vector<double> one = {1.0};
  EXPECT_EQ(rho("x <= 1", one, one)[0], 0.0);
  EXPECT_EQ(rho("x < 1", one, one)[0], 0.0);
  EXPECT_EQ(rho("not x <= 1", one, one)[0], 0.0);
}

// ---- a naive evaluator and random formulas --------------------------------------------------

/// The definitions of stl.h evaluated literally, window by window: O(n·w) per node.
double naive(const StlFormula& f, const StlTrace& tr, int i, long k) {
  const StlNode& nd = f.nodes[std::size_t(i)];
  const long n = long(tr.columns[0].size());
  const double T = tr.sample_period_s;
  const auto term = [&](const StlTerm& t) {
    if (t.kind == StlTerm::Kind::kConstant) return t.value;
    const double v = tr.columns[std::size_t(t.signal)][std::size_t(k)];
    return t.kind == StlTerm::Kind::kAbsSignal ? std::abs(v) : v;
  };
  const long ka = long(std::ceil(nd.lo_s / T - 1e-9)), kb = long(std::floor(nd.hi_s / T + 1e-9));
  switch (nd.kind) {
    case StlNode::Kind::kPredicate:
      return nd.at_most ? term(nd.rhs) - term(nd.lhs) : term(nd.lhs) - term(nd.rhs);
    case StlNode::Kind::kNot:
      return -naive(f, tr, nd.left, k);
    case StlNode::Kind::kAnd:
      return std::min(naive(f, tr, nd.left, k), naive(f, tr, nd.right, k));
    case StlNode::Kind::kOr:
      return std::max(naive(f, tr, nd.left, k), naive(f, tr, nd.right, k));
    case StlNode::Kind::kImplies:
      return std::max(-naive(f, tr, nd.left, k), naive(f, tr, nd.right, k));
    case StlNode::Kind::kAlways: {
      double r = kInf;
      for (long j = k + ka; j <= std::min(k + kb, n - 1); ++j)
        r = std::min(r, naive(f, tr, nd.left, j));
      return r;
    }
    case StlNode::Kind::kEventually: {
      double r = -kInf;
      for (long j = k + ka; j <= std::min(k + kb, n - 1); ++j)
        r = std::max(r, naive(f, tr, nd.left, j));
      return r;
    }
    case StlNode::Kind::kUntil: {
      double r = -kInf;
      for (long j = k + ka; j <= std::min(k + kb, n - 1); ++j) {
        double m = naive(f, tr, nd.right, j);
        for (long l = k; l <= j; ++l) m = std::min(m, naive(f, tr, nd.left, l));
        r = std::max(r, m);
      }
      return r;
    }
  }
  return 0.0;
}

/// The Boolean semantics, literally (non-strict predicates hold at equality, strict do not).
bool holds(const StlFormula& f, const StlTrace& tr, int i, long k) {
  const StlNode& nd = f.nodes[std::size_t(i)];
  const long n = long(tr.columns[0].size());
  const double T = tr.sample_period_s;
  const auto term = [&](const StlTerm& t) {
    if (t.kind == StlTerm::Kind::kConstant) return t.value;
    const double v = tr.columns[std::size_t(t.signal)][std::size_t(k)];
    return t.kind == StlTerm::Kind::kAbsSignal ? std::abs(v) : v;
  };
  const long ka = long(std::ceil(nd.lo_s / T - 1e-9)), kb = long(std::floor(nd.hi_s / T + 1e-9));
  const long last = std::min(k + kb, n - 1);
  switch (nd.kind) {
    case StlNode::Kind::kPredicate: {
      const double l = term(nd.lhs), r = term(nd.rhs);
      if (nd.at_most) return nd.strict ? l < r : l <= r;
      return nd.strict ? l > r : l >= r;
    }
    case StlNode::Kind::kNot:
      return !holds(f, tr, nd.left, k);
    case StlNode::Kind::kAnd:
      return holds(f, tr, nd.left, k) && holds(f, tr, nd.right, k);
    case StlNode::Kind::kOr:
      return holds(f, tr, nd.left, k) || holds(f, tr, nd.right, k);
    case StlNode::Kind::kImplies:
      return !holds(f, tr, nd.left, k) || holds(f, tr, nd.right, k);
    case StlNode::Kind::kAlways:
      for (long j = k + ka; j <= last; ++j)
        if (!holds(f, tr, nd.left, j)) return false;
      return true;
    case StlNode::Kind::kEventually:
      for (long j = k + ka; j <= last; ++j)
        if (holds(f, tr, nd.left, j)) return true;
      return false;
    case StlNode::Kind::kUntil:
      for (long j = k + ka; j <= last; ++j) {
        bool ok = holds(f, tr, nd.right, j);
        for (long l = k; l <= j && ok; ++l) ok = holds(f, tr, nd.left, l);
        if (ok) return true;
      }
      return false;
  }
  return false;
}

/// Random formula text, fully parenthesised. Predicates compare a signal (or its abs) with an
/// integer constant, or (when `signal_pairs`) two signals. Intervals are multiples of T.
std::string random_formula(std::mt19937_64& rng, int depth, double T, bool signal_pairs) {
  std::uniform_int_distribution<int> pick(0, 8), sig(0, 2), cst(-3, 3), lo(0, 4), width(0, 5);
  const auto signal = [&] {
    const std::string s = kSignals[std::size_t(sig(rng))];
    return pick(rng) % 3 == 0 ? "abs(" + s + ")" : s;
  };
  const auto interval = [&] {
    const int a = lo(rng), b = a + width(rng);
    return "[" + std::to_string(a * T) + "," + std::to_string(b * T) + "]";
  };
  const int op = depth <= 0 ? 0 : pick(rng);
  const auto sub = [&] { return "(" + random_formula(rng, depth - 1, T, signal_pairs) + ")"; };
  switch (op) {
    case 0: {
      const char* rel[4] = {"<=", "<", ">=", ">"};
      const std::string rhs =
          signal_pairs && pick(rng) % 2 == 0 ? signal() : std::to_string(cst(rng));
      return signal() + " " + rel[std::size_t(pick(rng) % 4)] + " " + rhs;
    }
    case 1:
      return "not " + sub();
    case 2:
      return sub() + " and " + sub();
    case 3:
      return sub() + " or " + sub();
    case 4:
      return sub() + " -> " + sub();
    case 5:
      return "G" + interval() + " " + sub();
    case 6:
      return "F" + interval() + " " + sub();
    default:
      return sub() + " U" + interval() + " " + sub();
  }
}

/// A trace of `n` samples for the formula's signals; values k + 0.5 for integer k in
/// [-4, 3], so that every signal-versus-integer predicate has |ρ| >= 0.5 (never 0).
StlTrace random_trace(std::mt19937_64& rng, const StlFormula& f, long n, double T) {
  std::uniform_int_distribution<int> v(-4, 3);
  StlTrace tr;
  tr.sample_period_s = T;
  for (std::size_t c = 0; c < f.signals.size(); ++c) {
    std::vector<double> col(static_cast<std::size_t>(n));
    for (double& x : col) x = v(rng) + 0.5;
    tr.columns.push_back(col);
  }
  return tr;
}

TEST(Stl, OnePassEvaluationEqualsTheNaiveEvaluatorOnRandomFormulasAndSignals) {
  std::mt19937_64 rng(20260419);
  std::uniform_int_distribution<long> len(1, 30);
  const double periods[3] = {1.0, 0.1, 0.25};
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double T = periods[trial % 3];
    const StlFormula f = parse_stl(random_formula(rng, 4, T, true), kSignals);
    const StlTrace tr = random_trace(rng, f, len(rng), T);
    const auto fast = stl_robustness_signal(f, tr, f.root());
    for (long k = 0; k < long(fast.size()); ++k) {
      ASSERT_EQ(fast[std::size_t(k)], naive(f, tr, f.root(), k))
          << f.text << " at k = " << k << " of " << fast.size();
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
}

TEST(Stl, PositiveRobustnessIffTheTraceSatisfiesTheFormula) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<long> len(1, 25);
  int satisfied = 0, violated = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const StlFormula f = parse_stl(random_formula(rng, 4, 1.0, false), kSignals);
    const StlTrace tr = random_trace(rng, f, len(rng), 1.0);
    const double r = stl_robustness(f, tr);
    // Every predicate's robustness is a nonzero half-integer, and min, max and negation keep
    // it so (or +-infinity for empty windows): ρ = 0 cannot occur, and the sign decides.
    ASSERT_NE(r, 0.0) << f.text;
    ASSERT_EQ(r > 0.0, holds(f, tr, f.root(), 0)) << f.text << " rho = " << r;
    (r > 0.0 ? satisfied : violated) += 1;
  }
  // Both sides are exercised.
  EXPECT_GT(satisfied, 100);
  EXPECT_GT(violated, 100);
}

TEST(Stl, AlwaysIsTheDualOfEventually) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> lo(0, 3), width(0, 6);
  std::uniform_int_distribution<long> len(1, 20);
  for (int trial = 0; trial < 200; ++trial) {
    const std::string phi = random_formula(rng, 3, 1.0, true);
    const int a = lo(rng), b = a + width(rng);
    const std::string iv = "[" + std::to_string(a) + "," + std::to_string(b) + "]";
    const StlFormula g = parse_stl("G" + iv + " (" + phi + ")", kSignals);
    const StlFormula nfn = parse_stl("not F" + iv + " not (" + phi + ")", kSignals);
    ASSERT_EQ(g.signals, nfn.signals);
    const StlTrace tr = random_trace(rng, g, len(rng), 1.0);
    const auto x = stl_robustness_signal(g, tr, g.root());
    const auto y = stl_robustness_signal(nfn, tr, nfn.root());
    for (std::size_t k = 0; k < x.size(); ++k) ASSERT_EQ(x[k], y[k] + 0.0) << phi;
  }
}

TEST(Stl, LemireSlidingWindowEqualsTheNaiveWindow) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  std::uniform_int_distribution<long> len(0, 40), off(0, 45);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<double> x(static_cast<std::size_t>(len(rng)));
    for (double& e : x) e = trial % 2 == 0 ? v(rng) : std::round(3.0 * v(rng));  // with ties
    long a = off(rng), b = off(rng);
    if (a > b) std::swap(a, b);
    for (bool mx : {true, false}) {
      const auto y = sliding_window_extremum(x, a, b, mx);
      ASSERT_EQ(y.size(), x.size());
      for (long k = 0; k < long(x.size()); ++k) {
        double e = mx ? -kInf : kInf;
        for (long j = k + a; j <= std::min(k + b, long(x.size()) - 1); ++j)
          e = mx ? std::max(e, x[std::size_t(j)]) : std::min(e, x[std::size_t(j)]);
        ASSERT_EQ(y[std::size_t(k)], e);
      }
    }
  }
}

TEST(Stl, HorizonAndCanonicalText) {
  const StlFormula f = parse_stl("G[0,5](x<=1) and (F[1,2] G[0,3] y>0 U[0.5,4] z < 2)", kSignals);
  // G[0,5]: 5; F[1,2] G[0,3] y>0: 2 + 3 = 5; U[0.5,4] over it and z < 2: 4 + max(5, 0) = 9.
  EXPECT_DOUBLE_EQ(f.horizon_s(), 9.0);
  EXPECT_EQ(f.signals, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(f.canonical(),
            "(G[0, 5] (x <= 1)) and ((F[1, 2] (G[0, 3] (y > 0))) U[0.5, 4] (z < 2))");
  // The canonical text parses to the same formula.
  EXPECT_EQ(parse_stl(f.canonical(), kSignals).canonical(), f.canonical());
}

TEST(Stl, AnIntervalWithoutASampleInstantIsRejected) {
  const StlFormula f = parse_stl("G[0.0004,0.0006] x <= 1", kSignals);
  try {
    f.check_sampling(1e-3);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("column 1: the interval [4e-04, 6e-04] holds no sample"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(f.check_sampling(1e-4));
}

/// The message of parse_stl(text), or "" if it parses.
std::string parse_error(const std::string& text) {
  try {
    parse_stl(text, kSignals);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(Stl, ParseErrorsNameTheColumnAndWhatWasExpected) {
  EXPECT_EQ(parse_error("G[0,1 (x <= 1)"),
            "spec = G[0,1 (x <= 1): column 7: expected ']' after the interval's upper bound, "
            "found '('");
  EXPECT_EQ(parse_error("x <= "),
            "spec = x <= : column 6: expected a predicate (a signal, abs(signal) or a number, "
            "compared with <=, <, >= or >), found the end of the formula");
  EXPECT_EQ(parse_error("G[0,1] (q <= 1)")
                .rfind("spec = G[0,1] (q <= 1): column 9: unknown "
                       "signal 'q' (allowed: x, y, z)",
                       0),
            0u);
  EXPECT_EQ(parse_error("G[2,1] x <= 1"),
            "spec = G[2,1] x <= 1: column 5: G[2, 1]: the upper bound must be >= the lower bound");
  EXPECT_EQ(parse_error("F[-1,1] x <= 1"),
            "spec = F[-1,1] x <= 1: column 1: F[-1, ...]: the lower bound must be >= 0");
  EXPECT_EQ(parse_error("x <= 1 y"),
            "spec = x <= 1 y: column 8: unexpected 'y' after a complete formula");
  EXPECT_EQ(parse_error("1 <= 2"),
            "spec = 1 <= 2: column 1: the predicate compares two numbers (one side must be a "
            "signal)");
  EXPECT_EQ(parse_error("(x <= 1"),
            "spec = (x <= 1: column 8: expected ')' closing the '(' of column 1, found the end "
            "of the formula");
  EXPECT_EQ(parse_error("x = 1"),
            "spec = x = 1: column 3: unexpected character '=' (operators: not ! and && or || -> "
            "implies G F U <= < >= >, brackets ( ) [ ])");
  EXPECT_EQ(parse_error("x 1"),
            "spec = x 1: column 3: expected a comparison (<=, <, >=, >) after the term, found '1'");
  EXPECT_EQ(parse_error("x <= 1e999"),
            "spec = x <= 1e999: column 6: '1e999' is not a finite number");
  EXPECT_EQ(parse_error("G x <= 1"),
            "spec = G x <= 1: column 3: expected '[' after G (an interval [a,b] in seconds), found "
            "'x'");
  EXPECT_EQ(parse_error(""),
            "spec = : column 1: empty formula (expected a predicate such as "
            "x_err_m <= 0.1)");
  EXPECT_NE(parse_error("x <= 1 U[0,1] y <= 1 U[0,1] z <= 1").find("U is not associative"),
            std::string::npos);
  // The key in the message is the caller's.
  StlParseOptions o;
  o.key = "requirement.formula";
  EXPECT_THROW(
      {
        try {
          parse_stl("x <=", kSignals, o);
        } catch (const InvalidInput& e) {
          EXPECT_EQ(std::string(e.what()).rfind("requirement.formula = x <=: column 5", 0), 0u);
          throw;
        }
      },
      InvalidInput);
}

TEST(Stl, DeepNestingAndLongFormulasAreRejectedNotOverflowed) {
  EXPECT_NE(parse_error(std::string(200, '(') + "x <= 1" + std::string(200, ')'))
                .find("nested deeper than 64 levels"),
            std::string::npos);
  std::string many = "x <= 1";
  for (int i = 0; i < 300; ++i) many += " and x <= 1";
  EXPECT_NE(parse_error(many).find("more than 256 operators and predicates"), std::string::npos);
}

TEST(Stl, HugeIntervalBoundsGiveEmptyWindowsNotOverflow) {
  // [1e300, 1e301] lies beyond every trace: G is +inf, F -inf at every sample.
  const auto g = rho("G[1e300,1e301] x <= 4", kX, kY);
  const auto f = rho("F[1e300,1e301] x <= 4", kX, kY);
  for (std::size_t k = 0; k < kX.size(); ++k) {
    EXPECT_EQ(g[k], kInf);
    EXPECT_EQ(f[k], -kInf);
  }
}

TEST(Stl, ANanSampleMakesTheRobustnessNan) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(rho("G[0,2] x <= 1", {0.0, nan, 0.0}, {0.0, 0.0, 0.0})[0]));
}

}  // namespace
}  // namespace qc
