// SPDX-License-Identifier: MIT
#include "quadcert/falsify/search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <random>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/parallel.h"
#include "quadcert/falsify/cmaes.h"
#include "quadcert/falsify/transcription.h"

namespace qc {

namespace {

/// A non-finite evaluation in a multistart trace (never a value).
constexpr double kNotAValue = std::numeric_limits<double>::quiet_NaN();
/// Share of the best value a method must reach to count as "there" in evaluations_to_99.
constexpr double kNinetyNinePercent = 0.99;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Counts evaluations, keeps the best point and the history of improvements.
struct Recorder {
  const FalsifyProblem* problem;
  MethodResult* result;
  long limit;
  double best = -std::numeric_limits<double>::infinity();
  std::string evaluation_error;          ///< an exception an evaluation threw inside NLopt
  std::vector<double>* trace = nullptr;  ///< optional: every evaluation's value, in order
  int interrupt_signal = 0;  ///< a signal that stopped an evaluation inside NLopt (0: none)
  /// Stop at the first value above this (stop_at_counterexample; +infinity: never).
  double stop_above = std::numeric_limits<double>::infinity();
  bool reached = false;  ///< a value above stop_above was offered

  void offer(const std::vector<double>& p, const Evaluation& ev) {
    ++result->evaluations;
    if (ev.finite && ev.value > stop_above) reached = true;
    if (!ev.finite) {  // an overflow or NaN in the simulation: counted, never a value
      ++result->nonfinite_evaluations;
      return;
    }
    result->produced_value = true;
    if (ev.value > best) {
      best = ev.value;
      result->best_value = ev.value;
      result->best_parameters = p;
      result->best = ev;
      result->history.push_back({result->evaluations, ev.value});
    }
  }
  const SearchObjective* objective = nullptr;  ///< replaces evaluate() when set
  double evaluate_and_offer(const std::vector<double>& p) {
    throw_if_interrupted();  // every evaluation is a safe point
    const Evaluation ev =
        objective != nullptr && *objective ? (*objective)(*problem, p) : evaluate(*problem, p);
    offer(p, ev);
    if (trace != nullptr) trace->push_back(ev.finite ? ev.value : kNotAValue);
    return ev.value;
  }
};

std::string nlopt_result_name(nlopt::result r) {
  switch (r) {
    case nlopt::FAILURE:
      return "NLOPT_FAILURE";
    case nlopt::INVALID_ARGS:
      return "NLOPT_INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY:
      return "NLOPT_OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED:
      return "NLOPT_ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP:
      return "NLOPT_FORCED_STOP";
    case nlopt::SUCCESS:
      return "NLOPT_SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "NLOPT_STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "NLOPT_FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "NLOPT_XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "NLOPT_MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "NLOPT_MAXTIME_REACHED";
    default:
      return "NLOPT_RESULT_" + std::to_string(int(r));
  }
}

nlopt::algorithm global_algorithm(FalsifyMethod m) {
  switch (m) {
    case FalsifyMethod::kIsres:
      return nlopt::GN_ISRES;
    case FalsifyMethod::kCrs2:
      return nlopt::GN_CRS2_LM;
    case FalsifyMethod::kDirectL:
      return nlopt::GN_DIRECT_L;
    default:
      return nlopt::GN_MLSL_LDS;
  }
}

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free methods only
  auto* rec = static_cast<Recorder*>(data);
  if (rec->result->evaluations >= rec->limit || rec->reached) throw nlopt::forced_stop();
  try {
    return rec->evaluate_and_offer(std::vector<double>(x, x + n));
  } catch (const Interrupted& e) {
    // NLopt's wrapper turns every exception into a forced stop: remember the signal, so that
    // run_nlopt rethrows it instead of reporting a finished search.
    rec->interrupt_signal = e.signal_number();
    throw nlopt::forced_stop();
  } catch (const std::exception& e) {
    // NLopt's wrapper would keep only a result code: keep the message, stop the run.
    rec->evaluation_error = e.what();
    throw nlopt::forced_stop();
  }
}

/// Runs one NLopt algorithm with at most `evals` evaluations from `x`; returns its status.
std::string run_nlopt(nlopt::algorithm algorithm, Recorder& rec, std::vector<double> x, long evals,
                      const std::vector<double>& lo, const std::vector<double>& hi,
                      std::string* error) {
  if (evals <= 0) return "skipped (no budget left)";
  nlopt::opt opt(algorithm, unsigned(lo.size()));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_max_objective(nlopt_objective, &rec);
  opt.set_maxeval(int(evals));
  rec.limit = rec.result->evaluations + evals;
  if (algorithm == nlopt::LN_BOBYQA) {
    // The polish starts with a trust region of this share of the box (NLopt's default
    // heuristic starts from the distance to the nearest bound, which is tiny for a best point
    // near a vertex, where worst cases of bounded disturbances sit).
    constexpr double kPolishInitialShare = 0.25;
    std::vector<double> step(lo.size());
    for (std::size_t i = 0; i < lo.size(); ++i) step[i] = kPolishInitialShare * (hi[i] - lo[i]);
    opt.set_initial_step(step);
  }
  if (algorithm == nlopt::GN_MLSL_LDS) {
    nlopt::opt local(nlopt::LN_BOBYQA, unsigned(lo.size()));
    // MLSL's local searches stop at this relative change of the objective, so that the
    // budget goes to several starts rather than one over-converged local search.
    constexpr double kLocalFtol = 1e-6;
    local.set_ftol_rel(kLocalFtol);
    opt.set_local_optimizer(local);
  }
  double f = 0.0;
  try {
    return nlopt_result_name(opt.optimize(x, f));
  } catch (const nlopt::forced_stop&) {
    if (rec.interrupt_signal != 0) throw Interrupted(rec.interrupt_signal);
    if (!rec.evaluation_error.empty()) {
      *error = rec.evaluation_error;
      return "NLOPT_FORCED_STOP (an evaluation threw)";
    }
    if (rec.reached) return "NLOPT_FORCED_STOP (stopped at the first counterexample)";
    return "NLOPT_MAXEVAL_REACHED (forced stop at the budget)";
  } catch (const nlopt::roundoff_limited&) {
    return "NLOPT_ROUNDOFF_LIMITED";
  } catch (const std::exception& e) {
    *error = e.what();
    return "NLOPT_FAILURE (exception)";
  }
}

MethodResult run_random(const FalsifyProblem& pr, const SearchOptions& o) {
  MethodResult r;
  r.method = FalsifyMethod::kRandom;
  const auto lo = pr.lower(), hi = pr.upper();
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<std::vector<double>> samples(std::size_t(o.budget), std::vector<double>(lo.size()));
  for (auto& s : samples) {
    for (std::size_t i = 0; i < lo.size(); ++i) s[i] = lo[i] + (hi[i] - lo[i]) * u01(rng);
  }
  std::vector<Evaluation> evals(samples.size());
  ParallelOptions po;
  po.threads = o.threads;
  po.stop_requested = [] { return interrupt_requested(); };
  Recorder rec{&pr, &r, o.budget, -std::numeric_limits<double>::infinity(), {}};
  if (o.stop_at_counterexample) rec.stop_above = pr.claim_threshold();
  // Without a stop, one batch of the whole budget; with one, batches of random_batch samples
  // (drawn above in one sequence, so the samples do not depend on the batch size).
  const long batch = o.stop_at_counterexample ? o.random_batch : o.budget;
  for (long first = 0; first < o.budget && !rec.reached; first += batch) {
    const long count = std::min(batch, o.budget - first);
    parallel_for(
        count,
        [&](long j) {
          const auto& x = samples[std::size_t(first + j)];
          evals[std::size_t(first + j)] = o.objective ? o.objective(pr, x) : evaluate(pr, x);
        },
        po);
    throw_if_interrupted();  // the pool stopped handing out samples: the result would be partial
    for (long i = first; i < first + count && !rec.reached; ++i)
      rec.offer(samples[std::size_t(i)], evals[std::size_t(i)]);
  }
  r.optimizer_status = rec.reached ? "stopped at the first counterexample" : "budget exhausted";
  return r;
}

MethodResult run_nlopt_method(const FalsifyProblem& pr, FalsifyMethod m, const SearchOptions& o) {
  MethodResult r;
  r.method = m;
  const auto lo = pr.lower(), hi = pr.upper();
  nlopt::srand(o.seed);  // NLopt's stochastic methods draw from its own (global) seeded RNG
  Recorder rec{&pr, &r, 0, -std::numeric_limits<double>::infinity(), {}};
  rec.objective = &o.objective;
  if (o.stop_at_counterexample) rec.stop_above = pr.claim_threshold();
  const long polish = std::lround(double(o.budget) * o.polish_fraction);
  const long global = o.budget - polish;
  std::vector<double> x0(lo.size());
  for (std::size_t i = 0; i < lo.size(); ++i) x0[i] = 0.5 * (lo[i] + hi[i]);
  std::string error;
  const std::string s1 = run_nlopt(global_algorithm(m), rec, x0, global, lo, hi, &error);
  std::string s2 = "skipped";
  if (r.produced_value && error.empty() && !rec.reached) {
    s2 = run_nlopt(nlopt::LN_BOBYQA, rec, r.best_parameters, o.budget - r.evaluations, lo, hi,
                   &error);
  }
  r.optimizer_status = "global: " + s1 + "; polish LN_BOBYQA: " + s2;
  r.error = error;
  return r;
}

/// `multistart`: independent LN_BOBYQA local searches from seeded uniform starts (the first
/// at the box's centre), run in parallel on the one pool. LN_BOBYQA draws no random numbers,
/// so the searches are independent of each other and of the thread count; they are merged
/// in start order as if run one after another (the history counts evaluations that way).
MethodResult run_multistart(const FalsifyProblem& pr, const SearchOptions& o) {
  MethodResult r;
  r.method = FalsifyMethod::kMultistart;
  const auto lo = pr.lower(), hi = pr.upper();  // the whole box (closed-loop: channels, variables)
  const long starts = std::clamp<long>(o.multistart_starts, 1, o.budget);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<std::vector<double>> x0(std::size_t(starts), std::vector<double>(lo.size()));
  for (std::size_t i = 0; i < lo.size(); ++i) x0[0][i] = 0.5 * (lo[i] + hi[i]);
  for (std::size_t k = 1; k < x0.size(); ++k) {
    for (std::size_t i = 0; i < lo.size(); ++i) x0[k][i] = lo[i] + (hi[i] - lo[i]) * u01(rng);
  }
  struct Local {
    MethodResult part;
    std::vector<double> trace;  ///< every evaluation's value, in order
    std::string status, error;
  };
  std::vector<Local> local(static_cast<std::size_t>(starts));
  ParallelOptions po;
  po.threads = o.threads;
  po.stop_requested = [] { return interrupt_requested(); };
  parallel_for(
      starts,
      [&](long k) {
        Local& l = local[std::size_t(k)];
        // The budget split evenly, the remainder to the first starts.
        const long evals = o.budget / starts + (k < o.budget % starts ? 1 : 0);
        Recorder rec{&pr, &l.part, 0, -std::numeric_limits<double>::infinity(), {}};
        rec.trace = &l.trace;
        rec.objective = &o.objective;
        l.status = run_nlopt(nlopt::LN_BOBYQA, rec, x0[std::size_t(k)], evals, lo, hi, &l.error);
      },
      po);
  throw_if_interrupted();
  double best = -std::numeric_limits<double>::infinity();
  std::string statuses;
  for (std::size_t k = 0; k < local.size(); ++k) {
    const Local& l = local[k];
    for (double v : l.trace) {
      ++r.evaluations;
      if (!std::isnan(v) && v > best) {  // as Recorder::offer: finite evaluations only
        best = v;
        r.history.push_back({r.evaluations, v});
      }
    }
    r.nonfinite_evaluations += l.part.nonfinite_evaluations;
    if (l.part.produced_value && (!r.produced_value || l.part.best_value > r.best_value)) {
      r.produced_value = true;
      r.best_value = l.part.best_value;
      r.best_parameters = l.part.best_parameters;
      r.best = l.part.best;
    }
    if (!l.error.empty() && r.error.empty())
      r.error = "start " + std::to_string(k) + ": " + l.error;
    if (statuses.find(l.status) == std::string::npos)
      statuses += (statuses.empty() ? "" : ", ") + l.status;
  }
  r.optimizer_status = std::to_string(starts) + " LN_BOBYQA starts: " + statuses;
  return r;
}

/// `cmaes`: CMA-ES (falsify/cmaes.h) minimising -value; each generation evaluated in
/// parallel, offered in order.
MethodResult run_cmaes_method(const FalsifyProblem& pr, const SearchOptions& o) {
  MethodResult r;
  r.method = FalsifyMethod::kCmaes;
  const auto lo = pr.lower(), hi = pr.upper();
  Recorder rec{&pr, &r, o.budget, -std::numeric_limits<double>::infinity(), {}};
  if (o.stop_at_counterexample) rec.stop_above = pr.claim_threshold();
  ParallelOptions po;
  po.threads = o.threads;
  po.stop_requested = [] { return interrupt_requested(); };
  const CmaesBatchObjective batch = [&](const std::vector<std::vector<double>>& xs) {
    std::vector<Evaluation> evals(xs.size());
    parallel_for(
        long(xs.size()),
        [&](long k) {
          const auto& x = xs[std::size_t(k)];
          evals[std::size_t(k)] = o.objective ? o.objective(pr, x) : evaluate(pr, x);
        },
        po);
    throw_if_interrupted();
    std::vector<double> values;
    for (std::size_t k = 0; k < xs.size() && !rec.reached; ++k) {
      rec.offer(xs[k], evals[k]);
      values.push_back(evals[k].finite ? -evals[k].value : kNotAValue);
    }
    return values;
  };
  CmaesOptions co;
  co.max_evaluations = o.budget;
  co.seed = o.seed;
  co.initial_sigma = o.cmaes_initial_sigma;
  co.population = o.cmaes_population;
  const CmaesResult cr = cmaes_minimize(batch, lo, hi, co);
  r.iterations = cr.generations;
  r.optimizer_status =
      (rec.reached ? std::string("stopped at the first counterexample") : cr.stop_reason) +
      " after " + std::to_string(cr.generations) + " generations, " + std::to_string(cr.restarts) +
      " restarts";
  return r;
}

MethodResult run_ipopt_method(const FalsifyProblem& pr, const SearchOptions& o) {
  MethodResult r;
  r.method = FalsifyMethod::kIpopt;
  TranscriptionOptions to;
  to.max_iterations = o.ipopt_max_iterations;
  const TranscriptionResult t = transcribe_worst_case(pr, to);
  r.optimizer_status = t.status;
  r.error = t.error;
  r.iterations = t.iterations;
  if (!t.solved && r.error.empty()) {
    r.error = "Ipopt did not solve the transcription: " + t.status +
              (t.status.find("Invalid_Number_Detected") != std::string::npos
                   ? " (a NaN or infinity in the model functions)"
                   : "");
  }
  if (t.parameters.empty()) return r;
  // The transcribed solution re-simulated with the project's integrator: THAT is the value.
  Recorder rec{&pr, &r, 1, -std::numeric_limits<double>::infinity(), {}};
  rec.evaluate_and_offer(t.parameters);
  if (!r.produced_value) return r;  // the re-simulation was not finite: no value
  r.best.extras.push_back({"transcribed_value", t.transcribed_value});
  r.best.extras.push_back({"ipopt_function_evaluations", double(t.function_evaluations)});
  r.best.extras.push_back({"ipopt_sign", t.sign});
  return r;
}

}  // namespace

const char* to_string(FalsifyMethod m) {
  switch (m) {
    case FalsifyMethod::kRandom:
      return "random";
    case FalsifyMethod::kIsres:
      return "isres";
    case FalsifyMethod::kCrs2:
      return "crs2";
    case FalsifyMethod::kDirectL:
      return "direct-l";
    case FalsifyMethod::kMlsl:
      return "mlsl";
    case FalsifyMethod::kMultistart:
      return "multistart";
    case FalsifyMethod::kIpopt:
      return "ipopt";
    case FalsifyMethod::kCmaes:
      return "cmaes";
  }
  return "?";
}

std::vector<FalsifyMethod> all_falsify_methods() {
  return {FalsifyMethod::kRandom,  FalsifyMethod::kIsres, FalsifyMethod::kCrs2,
          FalsifyMethod::kDirectL, FalsifyMethod::kMlsl,  FalsifyMethod::kMultistart,
          FalsifyMethod::kIpopt,   FalsifyMethod::kCmaes};
}

void require_one_falsify_method(const std::string& key, const std::string& method) {
  std::string list;
  for (FalsifyMethod m : all_falsify_methods()) {
    if (method == to_string(m)) return;
    list += (list.empty() ? "" : ", ") + std::string(to_string(m));
  }
  throw InvalidInput(key + " = " + method + ": must be one of " + list +
                     " (one method per search)");
}

FalsifyMethod parse_falsify_method(const std::string& w) {
  for (auto m : all_falsify_methods()) {
    if (w == to_string(m)) return m;
  }
  throw InvalidInput("method = " + w +
                     ": unknown method (allowed: random, isres, crs2, direct-l, mlsl, multistart, "
                     "ipopt, cmaes, all)");
}

std::string method_unsupported_reason(FalsifyMethod m, const FalsifyProblem& pr) {
  return m == FalsifyMethod::kIpopt ? ipopt_unsupported_reason(pr) : std::string();
}

bool method_applies(FalsifyMethod m, const FalsifyProblem& pr) {
  return method_unsupported_reason(m, pr).empty();
}

void SearchOptions::validate() const {
  require(budget > 0 && budget <= kMaxSearchBudget, "budget", budget,
          "in [1, " + std::to_string(kMaxSearchBudget) +
              "] simulations per method (random keeps every sample and its evaluation)");
  require(polish_fraction >= 0.0 && polish_fraction < 1.0, "polish_fraction", polish_fraction,
          "in [0, 1)");
  require(threads >= 0, "threads", threads, ">= 0");
  require(multistart_starts > 0, "multistart_starts", multistart_starts, "> 0");
  require(ipopt_max_iterations > 0, "ipopt_max_iterations", ipopt_max_iterations, "> 0");
  require(
      std::isfinite(cmaes_initial_sigma) && cmaes_initial_sigma > 0.0 && cmaes_initial_sigma <= 1.0,
      "cmaes_initial_sigma", cmaes_initial_sigma, "in (0, 1] (a share of the box's width)");
  require(cmaes_population == 0 || cmaes_population >= 2, "cmaes_population", cmaes_population,
          "0 (the default 4 + floor(3 ln n)) or >= 2");
  require(random_batch > 0, "random_batch", random_batch, "> 0");
}

MethodResult run_method(const FalsifyProblem& problem, FalsifyMethod method,
                        const SearchOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  MethodResult r;
  try {
    switch (method) {
      case FalsifyMethod::kRandom:
        r = run_random(problem, options);
        break;
      case FalsifyMethod::kIpopt:
        r = run_ipopt_method(problem, options);
        break;
      case FalsifyMethod::kMultistart:
        r = run_multistart(problem, options);
        break;
      case FalsifyMethod::kCmaes:
        r = run_cmaes_method(problem, options);
        break;
      default:
        r = run_nlopt_method(problem, method, options);
        break;
    }
  } catch (const InvalidInput&) {
    throw;
  } catch (const Interrupted&) {
    throw;  // a signal stops the whole run (main() cleans up and exits 130 / 143)
  } catch (const std::exception& e) {
    r.method = method;
    r.error = e.what();
    if (r.optimizer_status.empty()) r.optimizer_status = "exception";
  }
  r.wall_time_s = seconds_since(t0);
  return r;
}

const char* search_verdict_word(Verdict v) {
  switch (v) {
    case Verdict::kFalsified:
      return "counterexample";
    case Verdict::kUndecided:
      return "none-found-within-budget";
    default:
      return to_string(v);
  }
}

Verdict method_verdict(const MethodResult& r, double threshold, std::string* reason) {
  const auto say = [reason](Verdict v, const char* why) {
    if (reason != nullptr) *reason = why;
    return v;
  };
  if (!r.produced_value) return say(Verdict::kNotJudged, "no method produced a value");
  if (!r.best.in_domain) {
    return say(Verdict::kVacuous,
               "no evaluation had a sample in the claim's domain: nothing was shown");
  }
  if (!std::isfinite(threshold)) {
    return say(Verdict::kNotJudged,
               "no threshold set: this objective makes no claim by default (set one with --set "
               "threshold=...)");
  }
  if (reason != nullptr) reason->clear();
  return r.best_value > threshold ? Verdict::kFalsified : Verdict::kUndecided;
}

void check_falsify_work(const FalsifyProblem& problem, const SearchOptions& options,
                        const std::vector<FalsifyMethod>& methods) {
  const double parameters = double(problem.lower().size());
  const bool random =
      std::find(methods.begin(), methods.end(), FalsifyMethod::kRandom) != methods.end();
  if (random) {
    const double stored = double(options.budget) * parameters;
    require(stored <= kMaxSearchStoredValues, "budget", options.budget,
            "at most " + format_significant(kMaxSearchStoredValues / parameters, 3) + " for " +
                format_number(parameters) +
                " parameters (random keeps every sample: "
                "budget x parameters at most " +
                format_significant(kMaxSearchStoredValues, 3) + " values, 200 MB)");
  }
  // Every method counts as `budget` simulations (ipopt's work is bounded by its iterations
  // instead: counting it so over-estimates, on the safe side).
  const double runs = double(methods.size()) * double(options.budget);
  const bool closed = problem.system == FalsifySystem::kClosedLoop;
  const double samples =
      closed ? problem.closed.scenario.duration_s / problem.closed.scenario.sample_period_s
      : problem.system == FalsifySystem::kErrorSystem
          ? problem.error.horizon_s / problem.error.step_s
          : problem.inner.horizon_s / problem.inner.sample_period_s;
  const double limit = closed ? kMaxSearchClosedLoopSamples : kMaxSearchSteps;
  require(runs * samples <= limit, "budget", options.budget,
          "at most " + format_significant(limit / (double(methods.size()) * samples), 3) +
              " here: methods x budget x samples per evaluation (" +
              std::to_string(methods.size()) + " x " + std::to_string(options.budget) + " x " +
              format_significant(samples, 3) + ") must stay within " +
              format_significant(limit, 3) +
              (closed ? " closed-loop samples (about 6 minutes at 1.3e6 samples/s)"
                      : " integration steps (1-2 minutes at 0.8-1.6e7 steps/s)"));
}

FalsifyResult run_falsify(const FalsifyProblem& problem, const std::vector<FalsifyMethod>& methods,
                          const SearchOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  FalsifyResult res;
  res.threshold = problem.claim_threshold();
  res.claim = problem.claim();
  for (FalsifyMethod m : methods) {
    res.methods.push_back(run_method(problem, m, options));
    const MethodResult& r = res.methods.back();
    if (r.produced_value && (res.best_method < 0 ||
                             r.best_value > res.methods[std::size_t(res.best_method)].best_value))
      res.best_method = int(res.methods.size() - 1);
  }
  if (res.best_method >= 0) {
    const double best = res.methods[std::size_t(res.best_method)].best_value;
    // 99 % of the best, measured from below whatever the sign of the best value.
    const double target = best - (1.0 - kNinetyNinePercent) * std::abs(best);
    for (auto& r : res.methods) {
      for (const auto& h : r.history) {
        if (h.best_value >= target) {
          r.evaluations_to_99 = h.evaluations;
          break;
        }
      }
    }
  }
  if (res.best_method >= 0) {
    res.verdict =
        method_verdict(res.methods[std::size_t(res.best_method)], res.threshold, &res.reason);
  } else {
    res.verdict = Verdict::kNotJudged;
    res.reason = "no method produced a value";
  }
  res.wall_time_s = seconds_since(t0);
  return res;
}

}  // namespace qc
