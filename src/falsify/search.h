// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The worst-case search: maximises a falsify/problem.h objective over the class's box with
/// one method and a budget of simulations, or with every method on the same budget and seed.
/// Methods:
///  - random:    uniform samples of the box (the baseline), evaluated in parallel with
///               qc::parallel_for; the samples are drawn in sequence from the seeded RNG, so
///               the result does not depend on the thread count;
///  - isres, crs2, direct-l, mlsl: NLopt's GN_ISRES, GN_CRS2_LM, GN_DIRECT_L and GN_MLSL_LDS
///               (with LN_BOBYQA as its local method) on (1 - polish_fraction) of the budget,
///               then an LN_BOBYQA polish from the best point on the rest;
///  - multistart: `multistart_starts` LN_BOBYQA local searches from seeded uniform starts
///               (the first at the box's centre), the budget split evenly, run in parallel;
///               merged in start order, so the result does not depend on the thread count.
///               NLopt's global methods run one after another: GN_ISRES, GN_CRS2_LM and
///               GN_MLSL_LDS draw from NLopt's one global RNG (nlopt::srand), and NLopt calls
///               the objective serially, so neither they nor MLSL's local searches run in
///               parallel;
///  - cmaes:     CMA-ES (falsify/cmaes.h, Hansen's 2016 tutorial) on the box normalised to
///               [0, 1]^n, from a seeded uniform random mean, with restarts until the budget is
///               spent; each generation is evaluated in parallel (results independent of the
///               thread count);
///  - ipopt:     direct transcription (falsify/transcription.h, multiple shooting over the
///               pieces) of error-system / peak-position-error and inner-loop /
///               peak-eso-error, m1, zeta-peak, with piecewise-constant or piecewise-linear d;
///               its solution is re-simulated by evaluate() and that value is the one reported.
/// A search never proves: the verdict is counterexample (qc::Verdict::kFalsified) when the
/// best value exceeds the claim's threshold, else none-found-within-budget (kUndecided);
/// vacuous (kVacuous) when no evaluation had a sample in the claim's domain, and not-judged
/// (kNotJudged) when the objective has no claim (no threshold set) or no method produced a
/// value.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "quadcert/core/verdict.h"
#include "quadcert/falsify/problem.h"

namespace qc {

enum class FalsifyMethod { kRandom, kIsres, kCrs2, kDirectL, kMlsl, kMultistart, kIpopt, kCmaes };

const char* to_string(FalsifyMethod m);                    ///< "random", "isres", ...
FalsifyMethod parse_falsify_method(const std::string& w);  ///< throws InvalidInput
/// Every method, in the order `--method all` runs them.
std::vector<FalsifyMethod> all_falsify_methods();
/// Throws InvalidInput "KEY = METHOD: must be one of random, isres, ... (one method per
/// search)" unless `method` names one method ("all" is not one): the check of an option or
/// keyword `key` that selects the method of a single search (lyapunov-check's worst case).
void require_one_falsify_method(const std::string& key, const std::string& method);
/// Whether `m` can run on `problem` (ipopt: when ipopt_unsupported_reason() of
/// falsify/transcription.h is empty).
bool method_applies(FalsifyMethod m, const FalsifyProblem& problem);
/// Why `m` cannot run on `problem`, naming the combination ("" when it can).
std::string method_unsupported_reason(FalsifyMethod m, const FalsifyProblem& problem);

/// An objective in place of evaluate(): (problem, p) -> evaluation. For objectives the
/// library does not name (and for tests that need one that fails on part of the box).
using SearchObjective =
    std::function<Evaluation(const FalsifyProblem&, const std::vector<double>&)>;

/// Most simulations per method: random keeps every sample and its evaluation (about 0.2 kB
/// each plus 8 bytes per parameter), and every method runs up to the budget.
inline constexpr long kMaxSearchBudget = 1000000;
/// Most parameter values random keeps at once (budget x parameters): 2.5·10^7 doubles = 200 MB.
inline constexpr double kMaxSearchStoredValues = 2.5e7;
/// Most integration steps of a whole run (methods x budget x samples per evaluation) on the
/// error system and the inner loop: measured 8·10^6 (error system) and 1.6·10^7 (inner loop)
/// steps/s for the README's examples, so 10^9 steps take 1-2 minutes, longer for the methods
/// whose own work grows with the parameters.
inline constexpr double kMaxSearchSteps = 1e9;
/// The same for closed-loop samples (qc::simulate, measured 1.3·10^6 samples/s for the
/// README's mlsl example): 5·10^8 samples take about 6 minutes.
inline constexpr double kMaxSearchClosedLoopSamples = 5e8;

struct SearchOptions {
  long budget = 500;             ///< simulations per method (> 0)
  std::uint64_t seed = 1;        ///< RNG seed (random, NLopt's stochastic methods)
  double polish_fraction = 0.2;  ///< share of an NLopt method's budget for the LN_BOBYQA polish
  int threads = 0;  ///< threads of random's evaluations and multistart's searches (0: all cores)
  /// multistart: independent LN_BOBYQA searches, the budget split evenly between them.
  long multistart_starts = 8;
  int ipopt_max_iterations = 200;
  double cmaes_initial_sigma = 0.3;  ///< cmaes: σ0 as a share of the box's width
  int cmaes_population = 0;          ///< cmaes: λ (0: 4 + ⌊3 ln n⌋)
  /// Stop a method at its first evaluation above the claim's threshold (random: after the
  /// batch holding it, counted up to it; multistart and ipopt run to the end). The history
  /// then shows the simulations needed to falsify. Off by default.
  bool stop_at_counterexample = false;
  long random_batch = 64;  ///< random with stop_at_counterexample: samples evaluated at a time
  /// Replaces evaluate() for random, the NLopt methods and multistart when set (must be
  /// deterministic and safe to call from several threads). Ipopt always transcribes and
  /// re-simulates the problem's own equations.
  SearchObjective objective{};
  void validate() const;  ///< throws InvalidInput naming the key
};

/// One point of the history: the best value after `evaluations` simulations.
struct HistoryPoint {
  long evaluations;
  double best_value;
};

/// What one method found.
struct MethodResult {
  FalsifyMethod method = FalsifyMethod::kRandom;
  bool produced_value = false;     ///< false: no evaluation gave a finite value
  long evaluations = 0;            ///< simulations run (ipopt: the re-simulation only)
  long nonfinite_evaluations = 0;  ///< of those, simulations that overflowed (never a value)
  double best_value = 0.0;
  std::vector<double> best_parameters;
  Evaluation best{};  ///< the re-simulated evaluation at best_parameters
  double wall_time_s = 0.0;
  std::string optimizer_status;       ///< NLopt's result code, Ipopt's ApplicationReturnStatus, ...
  std::string error;                  ///< an exception caught from the optimiser ("" if none)
  std::vector<HistoryPoint> history;  ///< best value against evaluations (at improvements)
  long iterations = 0;                ///< ipopt: iterations; NLopt: not reported (0)
  long evaluations_to_99 = -1;        ///< simulations to reach 99 % of the overall best
};

/// Runs one method. Never throws for an optimiser failure (caught into `error` and
/// `optimizer_status`); throws InvalidInput for a bad problem or options.
MethodResult run_method(const FalsifyProblem& problem, FalsifyMethod method,
                        const SearchOptions& options);

struct FalsifyResult {
  std::vector<MethodResult> methods;      ///< one per method run
  int best_method = -1;                   ///< index into methods of the largest best_value
  double threshold = 0.0;                 ///< the claim's bound
  std::string claim;                      ///< the claim a value above threshold defeats
  Verdict verdict = Verdict::kUndecided;  ///< kFalsified: a counterexample was found
  std::string reason;  ///< why the verdict is vacuous or not-judged ("" otherwise)
  double wall_time_s = 0.0;
};

/// "counterexample" (kFalsified), "none-found-within-budget" (kUndecided), and the
/// vocabulary's own word for the others ("vacuous", "not-judged").
const char* search_verdict_word(Verdict v);

/// The verdict of one method's result against `threshold` (infinite: the objective makes no
/// claim): not-judged without a value or a threshold, vacuous when its best evaluation had no
/// sample in the claim's domain, falsified above the threshold, else undecided. `reason` (when
/// given) receives why it is vacuous or not-judged.
Verdict method_verdict(const MethodResult& r, double threshold, std::string* reason = nullptr);

/// Throws InvalidInput when running `methods` on `problem` with `options` would exceed
/// kMaxSearchStoredValues, kMaxSearchSteps or kMaxSearchClosedLoopSamples (the message names
/// the limit and its reason). Call before the search.
void check_falsify_work(const FalsifyProblem& problem, const SearchOptions& options,
                        const std::vector<FalsifyMethod>& methods);

/// Runs `methods` in order on the same problem, budget and seed and fills evaluations_to_99
/// against the best value any of them found.
FalsifyResult run_falsify(const FalsifyProblem& problem, const std::vector<FalsifyMethod>& methods,
                          const SearchOptions& options);

}  // namespace qc
