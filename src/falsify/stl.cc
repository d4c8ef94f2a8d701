// SPDX-License-Identifier: MIT
#include "quadcert/falsify/stl.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <deque>
#include <limits>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"

namespace qc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// An interval end within this share of a sample of a sample instant counts as on it.
constexpr double kSampleTolerance = 1e-9;

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_ident_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}
bool is_number_start(char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '.'; }

struct Token {
  enum class Kind { kIdent, kNumber, kSymbol, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;
  double number = 0.0;
  int column = 0;  ///< 1-based
};

class Parser {
 public:
  Parser(const std::string& text, const std::vector<std::string>& allowed, const StlParseOptions& o)
      : text_(text), allowed_(allowed), o_(o) {
    f_.text = text;
    tokenize();
  }

  StlFormula parse() {
    if (tokens_.size() == 1) fail(1, "empty formula (expected a predicate such as x_err_m <= 0.1)");
    parse_formula(0);
    if (peek().kind != Token::Kind::kEnd) {
      fail(peek().column, "unexpected '" + peek().text + "' after a complete formula");
    }
    return std::move(f_);
  }

 private:
  [[noreturn]] void fail(int column, const std::string& what) const {
    throw InvalidInput(o_.key + " = " + text_ + ": column " + std::to_string(column) + ": " + what);
  }

  void tokenize() {
    std::size_t i = 0;
    const std::size_t n = text_.size();
    while (i < n) {
      const char c = text_[i];
      const int col = int(i) + 1;
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        ++i;
        continue;
      }
      Token t;
      t.column = col;
      if (is_ident_start(c)) {
        std::size_t j = i;
        while (j < n && is_ident_char(text_[j])) ++j;
        t.kind = Token::Kind::kIdent;
        t.text = text_.substr(i, j - i);
        i = j;
      } else if (is_number_start(c)) {
        std::size_t j = i;
        while (j < n && (std::isdigit(static_cast<unsigned char>(text_[j])) || text_[j] == '.' ||
                         text_[j] == 'e' || text_[j] == 'E' ||
                         ((text_[j] == '+' || text_[j] == '-') && j > i &&
                          (text_[j - 1] == 'e' || text_[j - 1] == 'E'))))
          ++j;
        t.kind = Token::Kind::kNumber;
        t.text = text_.substr(i, j - i);
        const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), t.number);
        if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size() ||
            !std::isfinite(t.number)) {
          fail(col, "'" + t.text + "' is not a finite number");
        }
        i = j;
      } else {
        static const char* const kTwo[] = {"<=", ">=", "->", "&&", "||"};
        t.kind = Token::Kind::kSymbol;
        for (const char* s : kTwo) {
          if (text_.compare(i, 2, s) == 0) t.text = s;
        }
        if (t.text.empty()) {
          if (std::string("<>()[],!-").find(c) == std::string::npos) {
            fail(col, std::string("unexpected character '") + c +
                          "' (operators: not ! and && or || -> implies G F U <= < >= >, "
                          "brackets ( ) [ ])");
          }
          t.text = std::string(1, c);
        }
        i += t.text.size();
      }
      tokens_.push_back(t);
    }
    Token end;
    end.column = int(n) + 1;
    end.text = "end of formula";
    tokens_.push_back(end);
  }

  const Token& peek() const { return tokens_[pos_]; }
  const Token& next() { return tokens_[pos_++]; }
  bool at_symbol(const char* s) const {
    return peek().kind == Token::Kind::kSymbol && peek().text == s;
  }
  bool at_word(const char* s) const {
    return peek().kind == Token::Kind::kIdent && peek().text == s;
  }
  std::string found() const {
    return peek().kind == Token::Kind::kEnd ? "the end of the formula" : "'" + peek().text + "'";
  }
  void expect_symbol(const char* s, const std::string& context) {
    if (!at_symbol(s))
      fail(peek().column, "expected '" + std::string(s) + "' " + context + ", found " + found());
    ++pos_;
  }

  int add(StlNode node) {
    if (int(f_.nodes.size()) >= o_.max_nodes) {
      fail(node.column, "more than " + std::to_string(o_.max_nodes) + " operators and predicates");
    }
    f_.nodes.push_back(node);
    return int(f_.nodes.size()) - 1;
  }
  /// The node `left KIND right` of a binary connective read at `column`.
  int add_binary(StlNode::Kind kind, int left, int right, int column) {
    StlNode n;
    n.kind = kind;
    n.left = left;
    n.right = right;
    n.column = column;
    return add(n);
  }
  void enter(int depth) const {
    if (depth > o_.max_depth) {
      fail(peek().column, "nested deeper than " + std::to_string(o_.max_depth) + " levels");
    }
  }

  int parse_formula(int depth) {
    enter(depth);
    const int l = parse_disj(depth + 1);
    if (at_symbol("->") || at_word("implies")) {
      const int col = next().column;
      const int r = parse_formula(depth + 1);
      return add_binary(StlNode::Kind::kImplies, l, r, col);
    }
    return l;
  }
  int parse_disj(int depth) {
    int l = parse_conj(depth + 1);
    while (at_symbol("||") || at_word("or")) {
      const int col = next().column;
      const int r = parse_conj(depth + 1);
      l = add_binary(StlNode::Kind::kOr, l, r, col);
    }
    return l;
  }
  int parse_conj(int depth) {
    int l = parse_until(depth + 1);
    while (at_symbol("&&") || at_word("and")) {
      const int col = next().column;
      const int r = parse_until(depth + 1);
      l = add_binary(StlNode::Kind::kAnd, l, r, col);
    }
    return l;
  }
  int parse_until(int depth) {
    const int l = parse_unary(depth + 1);
    if (at_word("U")) {
      StlNode n;
      n.kind = StlNode::Kind::kUntil;
      n.column = next().column;
      parse_interval(n, "U");
      n.left = l;
      n.right = parse_unary(depth + 1);
      if (at_word("U")) {
        fail(peek().column,
             "U is not associative: parenthesise (a U[..] b) U[..] c or "
             "a U[..] (b U[..] c)");
      }
      return add(n);
    }
    return l;
  }
  void parse_interval(StlNode& n, const std::string& op) {
    expect_symbol("[", "after " + op + " (an interval [a,b] in seconds)");
    const double a = parse_number("the interval's lower bound");
    expect_symbol(",", "between the interval's bounds");
    const int hi_col = peek().column;
    const double b = parse_number("the interval's upper bound");
    expect_symbol("]", "after the interval's upper bound");
    if (a < 0.0)
      fail(n.column, op + "[" + format_number(a) + ", ...]: the lower bound must be >= 0");
    if (b < a) {
      fail(hi_col, op + "[" + format_number(a) + ", " + format_number(b) +
                       "]: the upper bound must be >= the lower bound");
    }
    n.lo_s = a;
    n.hi_s = b;
  }
  double parse_number(const std::string& what) {
    bool negative = false;
    if (at_symbol("-")) {
      negative = true;
      ++pos_;
    }
    if (peek().kind != Token::Kind::kNumber) {
      fail(peek().column, "expected a number (" + what + "), found " + found());
    }
    const double v = next().number;
    return negative ? -v : v;
  }
  int parse_unary(int depth) {
    enter(depth);
    if (at_symbol("!") || at_word("not")) {
      StlNode n;
      n.kind = StlNode::Kind::kNot;
      n.column = next().column;
      n.left = parse_unary(depth + 1);
      return add(n);
    }
    if (at_word("G") || at_word("F")) {
      StlNode n;
      n.kind = peek().text == "G" ? StlNode::Kind::kAlways : StlNode::Kind::kEventually;
      const std::string op = peek().text;
      n.column = next().column;
      parse_interval(n, op);
      n.left = parse_unary(depth + 1);
      return add(n);
    }
    if (at_symbol("(")) {
      const int col = next().column;
      const int inner = parse_formula(depth + 1);
      if (!at_symbol(")")) {
        fail(peek().column, "expected ')' closing the '(' of column " + std::to_string(col) +
                                ", found " + found());
      }
      ++pos_;
      return inner;
    }
    return parse_predicate();
  }
  StlTerm parse_term() {
    StlTerm t;
    if (peek().kind == Token::Kind::kNumber || at_symbol("-")) {
      t.kind = StlTerm::Kind::kConstant;
      t.value = parse_number("a constant");
      return t;
    }
    if (at_word("abs")) {
      ++pos_;
      expect_symbol("(", "after abs");
      t.kind = StlTerm::Kind::kAbsSignal;
      t.signal = parse_signal();
      expect_symbol(")", "closing abs(");
      return t;
    }
    t.kind = StlTerm::Kind::kSignal;
    t.signal = parse_signal();
    return t;
  }
  int parse_signal() {
    if (peek().kind != Token::Kind::kIdent || is_keyword(peek().text)) {
      fail(peek().column,
           "expected a predicate (a signal, abs(signal) or a number, compared with <=, <, >= or "
           ">), found " +
               found());
    }
    const Token& t = next();
    if (std::find(allowed_.begin(), allowed_.end(), t.text) == allowed_.end()) {
      std::string list;
      for (const auto& s : allowed_) list += (list.empty() ? "" : ", ") + s;
      fail(t.column, "unknown signal '" + t.text + "' (allowed: " + list + ")");
    }
    const auto it = std::find(f_.signals.begin(), f_.signals.end(), t.text);
    if (it != f_.signals.end()) return int(it - f_.signals.begin());
    f_.signals.push_back(t.text);
    return int(f_.signals.size()) - 1;
  }
  static bool is_keyword(const std::string& w) {
    return w == "G" || w == "F" || w == "U" || w == "not" || w == "and" || w == "or" ||
           w == "implies" || w == "abs";
  }
  int parse_predicate() {
    StlNode n;
    n.kind = StlNode::Kind::kPredicate;
    n.column = peek().column;
    n.lhs = parse_term();
    const int rel_col = peek().column;
    if (at_symbol("<=") || at_symbol("<")) {
      n.at_most = true;
    } else if (at_symbol(">=") || at_symbol(">")) {
      n.at_most = false;
    } else {
      fail(rel_col, "expected a comparison (<=, <, >=, >) after the term, found " + found());
    }
    n.strict = next().text.size() == 1;
    n.rhs = parse_term();
    if (n.lhs.kind == StlTerm::Kind::kConstant && n.rhs.kind == StlTerm::Kind::kConstant) {
      fail(n.column, "the predicate compares two numbers (one side must be a signal)");
    }
    return add(n);
  }

  const std::string& text_;
  const std::vector<std::string>& allowed_;
  const StlParseOptions& o_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  StlFormula f_;
};

/// Sample offsets beyond this are clamped to it (an interval of 10^15 samples is beyond every
/// trace; the clamp keeps the conversion to long defined for any finite bound).
constexpr double kMaxSampleOffset = 1e15;

long to_offset(double k) { return long(std::min(k, kMaxSampleOffset)); }
long lo_samples(double a, double T) { return to_offset(std::ceil(a / T - kSampleTolerance)); }
long hi_samples(double b, double T) { return to_offset(std::floor(b / T + kSampleTolerance)); }

std::string interval_text(const StlNode& n) {
  return "[" + format_number(n.lo_s) + ", " + format_number(n.hi_s) + "]";
}

std::string term_text(const StlFormula& f, const StlTerm& t) {
  switch (t.kind) {
    case StlTerm::Kind::kSignal:
      return f.signals[std::size_t(t.signal)];
    case StlTerm::Kind::kAbsSignal:
      return "abs(" + f.signals[std::size_t(t.signal)] + ")";
    default:
      return format_number(t.value);
  }
}

std::string node_text(const StlFormula& f, int i) {
  const StlNode& n = f.nodes[std::size_t(i)];
  switch (n.kind) {
    case StlNode::Kind::kPredicate:
      return term_text(f, n.lhs) +
             (n.at_most ? (n.strict ? " < " : " <= ") : (n.strict ? " > " : " >= ")) +
             term_text(f, n.rhs);
    case StlNode::Kind::kNot:
      return "not (" + node_text(f, n.left) + ")";
    case StlNode::Kind::kAnd:
      return "(" + node_text(f, n.left) + ") and (" + node_text(f, n.right) + ")";
    case StlNode::Kind::kOr:
      return "(" + node_text(f, n.left) + ") or (" + node_text(f, n.right) + ")";
    case StlNode::Kind::kImplies:
      return "(" + node_text(f, n.left) + ") -> (" + node_text(f, n.right) + ")";
    case StlNode::Kind::kAlways:
      return "G" + interval_text(n) + " (" + node_text(f, n.left) + ")";
    case StlNode::Kind::kEventually:
      return "F" + interval_text(n) + " (" + node_text(f, n.left) + ")";
    case StlNode::Kind::kUntil:
      return "(" + node_text(f, n.left) + ") U" + interval_text(n) + " (" + node_text(f, n.right) +
             ")";
  }
  return "";
}

double node_horizon(const StlFormula& f, int i) {
  const StlNode& n = f.nodes[std::size_t(i)];
  switch (n.kind) {
    case StlNode::Kind::kPredicate:
      return 0.0;
    case StlNode::Kind::kNot:
      return node_horizon(f, n.left);
    case StlNode::Kind::kAlways:
    case StlNode::Kind::kEventually:
      return n.hi_s + node_horizon(f, n.left);
    case StlNode::Kind::kUntil:
      return n.hi_s + std::max(node_horizon(f, n.left), node_horizon(f, n.right));
    default:
      return std::max(node_horizon(f, n.left), node_horizon(f, n.right));
  }
}

}  // namespace

StlFormula parse_stl(const std::string& text, const std::vector<std::string>& allowed,
                     const StlParseOptions& options) {
  return Parser(text, allowed, options).parse();
}

std::string StlFormula::canonical() const { return nodes.empty() ? "" : node_text(*this, root()); }

double StlFormula::horizon_s() const { return nodes.empty() ? 0.0 : node_horizon(*this, root()); }

void StlFormula::check_sampling(double T, const std::string& key) const {
  for (const StlNode& n : nodes) {
    if (n.kind != StlNode::Kind::kAlways && n.kind != StlNode::Kind::kEventually &&
        n.kind != StlNode::Kind::kUntil)
      continue;
    if (hi_samples(n.hi_s, T) < lo_samples(n.lo_s, T)) {
      throw InvalidInput(key + " = " + text + ": column " + std::to_string(n.column) +
                         ": the interval " + interval_text(n) +
                         " holds no sample instant at the sample period " + format_number(T) +
                         " s (widen it to hold a multiple of the period)");
    }
  }
}

std::vector<double> sliding_window_extremum(const std::vector<double>& x, long a, long b,
                                            bool maximum) {
  const long n = long(x.size());
  const double empty = maximum ? -kInf : kInf;
  std::vector<double> y(std::size_t(n), empty);
  if (n == 0 || a >= n) return y;
  const long w = b - a + 1;  // window width from its start s: samples s .. s + w - 1
  // Backwards over the start s: the deque holds indices in increasing order whose values are
  // strictly monotone (decreasing for max), so its front is the window's extremum. Each index
  // is pushed and popped at most once.
  std::deque<long> dq;
  const auto dominated = [&](double back, double v) { return maximum ? back <= v : back >= v; };
  std::vector<double> z(static_cast<std::size_t>(n));
  for (long s = n - 1; s >= 0; --s) {
    const double v = x[std::size_t(s)];
    while (!dq.empty() && dominated(x[std::size_t(dq.back())], v)) dq.pop_back();
    dq.push_back(s);
    while (dq.front() > s + w - 1) dq.pop_front();
    z[std::size_t(s)] = x[std::size_t(dq.front())];
  }
  for (long k = 0; k + a < n; ++k) y[std::size_t(k)] = z[std::size_t(k + a)];
  return y;
}

namespace {

std::vector<double> term_values(const StlTerm& t, const StlTrace& tr, std::size_t n) {
  if (t.kind == StlTerm::Kind::kConstant) return std::vector<double>(n, t.value);
  std::vector<double> v = tr.columns[std::size_t(t.signal)];
  if (t.kind == StlTerm::Kind::kAbsSignal) {
    for (double& x : v) x = std::abs(x);
  }
  return v;
}

std::vector<double> evaluate_node(const StlFormula& f, const StlTrace& tr, int i,
                                  std::vector<std::vector<double>>& memo) {
  std::vector<double>& out = memo[std::size_t(i)];
  if (!out.empty()) return out;
  const StlNode& nd = f.nodes[std::size_t(i)];
  const std::size_t n = tr.columns.empty() ? 0 : tr.columns[0].size();
  const double T = tr.sample_period_s;
  std::vector<double> r(n);
  switch (nd.kind) {
    case StlNode::Kind::kPredicate: {
      const auto l = term_values(nd.lhs, tr, n), rv = term_values(nd.rhs, tr, n);
      for (std::size_t k = 0; k < n; ++k) r[k] = nd.at_most ? rv[k] - l[k] : l[k] - rv[k];
      break;
    }
    case StlNode::Kind::kNot: {
      const auto a = evaluate_node(f, tr, nd.left, memo);
      for (std::size_t k = 0; k < n; ++k) r[k] = -a[k];
      break;
    }
    case StlNode::Kind::kAnd:
    case StlNode::Kind::kOr:
    case StlNode::Kind::kImplies: {
      const auto a = evaluate_node(f, tr, nd.left, memo);
      const auto b = evaluate_node(f, tr, nd.right, memo);
      for (std::size_t k = 0; k < n; ++k) {
        r[k] = nd.kind == StlNode::Kind::kAnd  ? std::min(a[k], b[k])
               : nd.kind == StlNode::Kind::kOr ? std::max(a[k], b[k])
                                               : std::max(-a[k], b[k]);
      }
      break;
    }
    case StlNode::Kind::kAlways:
    case StlNode::Kind::kEventually: {
      const auto a = evaluate_node(f, tr, nd.left, memo);
      r = sliding_window_extremum(a, lo_samples(nd.lo_s, T), hi_samples(nd.hi_s, T),
                                  nd.kind == StlNode::Kind::kEventually);
      break;
    }
    case StlNode::Kind::kUntil: {
      const auto phi = evaluate_node(f, tr, nd.left, memo);
      const auto psi = evaluate_node(f, tr, nd.right, memo);
      const long ka = lo_samples(nd.lo_s, T), kb = hi_samples(nd.hi_s, T);
      // φ U[a,b] ψ = min(G[0,a] φ, F[a,b] ψ, u(k + ka)) with u the untimed until.
      const auto g = sliding_window_extremum(phi, 0, ka, false);
      const auto fe = sliding_window_extremum(psi, ka, kb, true);
      std::vector<double> u(n);
      if (n > 0) {
        u[n - 1] = std::min(phi[n - 1], psi[n - 1]);
        for (std::size_t k = n - 1; k-- > 0;) u[k] = std::min(phi[k], std::max(psi[k], u[k + 1]));
      }
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t j = k + std::size_t(ka);
        r[k] = j < n ? std::min({g[k], fe[k], u[j]}) : -kInf;
      }
      break;
    }
  }
  out = r;
  return r;
}

}  // namespace

std::vector<double> stl_robustness_signal(const StlFormula& f, const StlTrace& tr, int node) {
  require(tr.columns.size() == f.signals.size(), "trace columns", double(tr.columns.size()),
          std::to_string(f.signals.size()) + " (one per signal of the formula)");
  require(!tr.columns.empty() || f.signals.empty(), "trace columns", 0.0, ">= 1");
  const std::size_t n = tr.columns.empty() ? 0 : tr.columns[0].size();
  require(n >= 1, "trace samples", double(n), ">= 1");
  for (const auto& c : tr.columns) {
    require(c.size() == n, "trace column length", double(c.size()), std::to_string(n));
  }
  require(std::isfinite(tr.sample_period_s) && tr.sample_period_s > 0.0, "sample_period_s",
          tr.sample_period_s, "finite and > 0");
  require(node >= 0 && node < int(f.nodes.size()), "node", node, "a node of the formula");
  f.check_sampling(tr.sample_period_s);
  for (const auto& c : tr.columns) {
    for (double v : c) {
      if (std::isnan(v)) return std::vector<double>(n, std::numeric_limits<double>::quiet_NaN());
    }
  }
  std::vector<std::vector<double>> memo(f.nodes.size());
  return evaluate_node(f, tr, node, memo);
}

double stl_robustness(const StlFormula& f, const StlTrace& trace) {
  return stl_robustness_signal(f, trace, f.root())[0];
}

}  // namespace qc
