// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Signal temporal logic (STL) requirements of `quadcert falsify`: a parser, the formula's
/// syntax tree and its quantitative robustness (the space robustness of Fainekos and Pappas,
/// 2009, in the form of Donzé and Maler, 2010) on uniformly sampled signals.
///
/// Grammar (lowest precedence first; unary operators bind tighter than binary ones):
///   formula   := disj ( ("->" | "implies") formula )?        right-associative
///   disj      := conj ( ("or" | "||") conj )*
///   conj      := until ( ("and" | "&&") until )*
///   until     := unary ( "U" interval unary )?
///   unary     := ("not" | "!") unary | ("G" | "F") interval unary | "(" formula ")" | predicate
///   predicate := term ("<=" | "<" | ">=" | ">") term          (at least one side a signal)
///   term      := signal | "abs" "(" signal ")" | number       (number: an optional '-' first)
///   interval  := "[" number "," number "]"                    seconds, 0 <= a <= b, finite
///
/// Robustness ρ(φ, k) at sample k of a trace of n samples t_k = k·T (k = 0..n-1):
///   ρ(l <= r) = ρ(l < r) = r - l;  ρ(l >= r) = ρ(l > r) = l - r;
///   ρ(not φ) = -ρ(φ);  ρ(φ and ψ) = min;  ρ(φ or ψ) = max;  ρ(φ -> ψ) = max(-ρ(φ), ρ(ψ));
///   ρ(G[a,b] φ, k) = min over j in W(k) of ρ(φ, j);  ρ(F[a,b] φ, k) = max over W(k);
///   ρ(φ U[a,b] ψ, k) = max over j in W(k) of min(ρ(ψ, j), min over i in [k, j] of ρ(φ, i)),
/// with W(k) = { j : k + ka <= j <= k + kb, j <= n - 1 }, ka = ceil(a / T), kb = floor(b / T)
/// (to 1e-9 of a sample, so that [0, 0.02] at T = 1 ms is samples 0..20). The trace end cuts
/// the windows: a window that holds no sample gives G +infinity and F, U -infinity. The
/// requirement's robustness is ρ(φ, 0). Strict and non-strict comparisons have the same
/// robustness (the quantitative semantics cannot tell them apart); ρ > 0 implies the trace
/// satisfies φ and ρ < 0 that it violates φ; at ρ = 0 either may hold.
///
/// Computation, one pass per operator over the whole trace (O(n) per node): predicates
/// elementwise, G and F by Lemire's streaming sliding-window min/max (D. Lemire, "Streaming
/// maximum-minimum filter using no more than three comparisons per element", 2006), run
/// backwards in time, and U[a,b] by the identity of Donzé, Ferrère and Maler (2013)
///   φ U[a,b] ψ = G[0,a] φ  and  F[a,b] ψ  and  (φ U ψ) at k + ka,
/// where the untimed φ U ψ is one backward recursion u(k) = min(ρ(φ, k), max(ρ(ψ, k), u(k+1))),
/// u(n-1) = min(ρ(φ, n-1), ρ(ψ, n-1)). A NaN in a signal makes the robustness NaN.

#include <string>
#include <vector>

namespace qc {

/// A side of a predicate.
struct StlTerm {
  enum class Kind { kSignal, kAbsSignal, kConstant };
  Kind kind = Kind::kConstant;
  int signal = -1;     ///< index into StlFormula::signals (kSignal, kAbsSignal)
  double value = 0.0;  ///< kConstant
};

/// A node of the syntax tree. Children come before their parents in StlFormula::nodes.
struct StlNode {
  enum class Kind { kPredicate, kNot, kAnd, kOr, kImplies, kAlways, kEventually, kUntil };
  Kind kind = Kind::kPredicate;
  int left = -1;         ///< the operand (not, G, F), the left operand (and, or, ->, U)
  int right = -1;        ///< the right operand (and, or, ->, U)
  StlTerm lhs{}, rhs{};  ///< kPredicate
  bool at_most = true;   ///< kPredicate: lhs <= rhs (true) or lhs >= rhs (false)
  bool strict = false;   ///< kPredicate: '<' or '>' (same robustness; Boolean semantics differ)
  double lo_s = 0.0, hi_s = 0.0;  ///< G, F, U: the interval [a, b] [s]
  int column = 0;                 ///< 1-based column of the node's operator in the text
};

/// Options of the parser.
struct StlParseOptions {
  /// The name of the setting in error messages ("spec = TEXT: column C: ...").
  std::string key = "spec";
  /// Most nodes of a formula (bounds the work per evaluation: one pass of the trace each).
  int max_nodes = 256;
  /// Deepest nesting of parentheses and operators (bounds the parser's recursion).
  int max_depth = 64;
};

/// A parsed formula over named signals.
struct StlFormula {
  std::string text;                  ///< as given
  std::vector<std::string> signals;  ///< the signals it reads, in order of first use
  std::vector<StlNode> nodes;        ///< post-order: children first, the root last
  int root() const { return int(nodes.size()) - 1; }

  /// The formula fully parenthesised ("G[0, 20] (abs(x_err_m) <= 0.05)").
  std::string canonical() const;
  /// The trace length the formula reads from sample 0 [s]: 0 for a predicate, b + the
  /// operand's for G[a,b] and F[a,b], b + the larger operand's for U[a,b], the larger for the
  /// Boolean connectives.
  double horizon_s() const;
  /// Throws InvalidInput (naming `key`, the interval and its column) when an interval holds
  /// no sample at period T (for example [0.0004, 0.0006] at T = 1 ms).
  void check_sampling(double sample_period_s, const std::string& key = "spec") const;
};

/// Parses `text` over the signal names `allowed`. Throws InvalidInput
/// "KEY = TEXT: column C: what was expected, what was found" (C 1-based).
StlFormula parse_stl(const std::string& text, const std::vector<std::string>& allowed,
                     const StlParseOptions& options = {});

/// A sampled trace: columns[i] is formula.signals[i] at t_k = k·T, all of one length n >= 1.
struct StlTrace {
  double sample_period_s = 1e-3;
  std::vector<std::vector<double>> columns;
};

/// ρ(node, k) for every k of the trace (one pass per node). Throws InvalidInput when the
/// columns do not match the formula's signals or have different lengths or none.
std::vector<double> stl_robustness_signal(const StlFormula& f, const StlTrace& trace, int node);
/// ρ(φ, 0), the requirement's robustness.
double stl_robustness(const StlFormula& f, const StlTrace& trace);

/// y[k] = max (or min) of x[j] over k + a <= j <= min(k + b, n - 1): Lemire's streaming
/// algorithm (a monotone deque), O(n) whatever b - a. An empty window gives -infinity for max
/// and +infinity for min. Needs 0 <= a <= b.
std::vector<double> sliding_window_extremum(const std::vector<double>& x, long a, long b,
                                            bool maximum);

}  // namespace qc
