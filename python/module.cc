// SPDX-License-Identifier: MIT
/// @file
/// The Python module quadcert._quadcert (pybind11): the library's analyses, called as the
/// subcommands of src/cli call them, returning the JSON documents the subcommands write
/// (summary.json, lyapunov.json, estimators.json), built by the same report code
/// (report/summary_json.h, report/lyapunov_report.h, report/estimator_bench_report.h) and
/// converted to Python objects by Python's json module (so they equal the files key for key).
/// The keyword arguments (python/quadcert/__init__.py passes them as a dict) are applied to the
/// library's default options; an unknown keyword or a value of the wrong type raises ValueError
/// naming it. qc::InvalidInput becomes ValueError with the same message.
///
/// During a computation the GIL is released and SIGINT (in the main thread) records an interrupt
/// in the library's flag (core/interrupt.h), which its loops poll at their safe points; the
/// resulting qc::Interrupted becomes KeyboardInterrupt. Python's own SIGINT handler is restored
/// afterwards. A progress callback (stage, fraction) is called with the GIL held; an exception
/// it raises stops the computation at the next safe point and is re-raised.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadcert/core/data_dir.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/estimators/bench.h"
#include "quadcert/lyapunov/lyapunov_check.h"
#include "quadcert/lyapunov/sampling.h"
#include "quadcert/report/compare_report.h"
#include "quadcert/report/estimator_bench_report.h"
#include "quadcert/report/falsify_run.h"
#include "quadcert/report/gain_region_checkpoint.h"
#include "quadcert/report/gain_region_report.h"
#include "quadcert/report/lyapunov_report.h"
#include "quadcert/report/reach_run.h"
#include "quadcert/report/summary_json.h"
#include "quadcert/report/trajectory_csv.h"
#include "quadcert/scenario/disturbance_csv.h"
#include "quadcert/scenario/estimator_bench_toml.h"
#include "quadcert/scenario/gain_region_toml.h"
#include "quadcert/scenario/scenario_toml.h"
#include "quadcert/sim/claims.h"
#include "quadcert/sim/closed_loop.h"

namespace py = pybind11;

namespace {

/// Thrown (inside the computation) when the progress callback raised: the computation stops at
/// its next safe point and the Python exception is restored.
struct CallbackFailed {};

/// A Python progress callable shared by the computation's threads.
class Progress {
 public:
  explicit Progress(py::object callable) : callable_(std::move(callable)) {}
  bool enabled() const { return !callable_.is_none(); }
  void operator()(const std::string& stage, double fraction) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (failed_) return;
    py::gil_scoped_acquire gil;
    try {
      callable_(stage, fraction);
    } catch (py::error_already_set& e) {
      error_ = std::move(e);
      failed_ = true;
      qc::set_interrupt_for_testing(SIGINT);  // stops the library at its next safe point
    }
  }
  bool failed() const { return failed_; }
  void rethrow() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
  }
  ~Progress() {
    if (error_) {
      py::gil_scoped_acquire gil;
      error_.reset();
    }
  }

 private:
  py::object callable_;
  std::mutex mutex_;
  bool failed_ = false;
  std::optional<py::error_already_set> error_;
};

extern "C" void record_sigint(int signal_number) {
  // core/interrupt.cc's flag: a lock-free atomic store (async-signal-safe).
  qc::set_interrupt_for_testing(signal_number);
}

/// Runs `compute` with the GIL released and SIGINT recorded in the library's interrupt flag;
/// qc::Interrupted becomes KeyboardInterrupt, a failed progress callback its own exception.
template <class F>
auto run_interruptible(Progress& progress, F&& compute) -> decltype(compute()) {
  qc::set_interrupt_for_testing(0);
  const bool main_thread = py::module_::import("threading")
                               .attr("current_thread")()
                               .is(py::module_::import("threading").attr("main_thread")());
  struct sigaction python_handler {};
  if (main_thread) {
    struct sigaction ours {};
    ours.sa_handler = record_sigint;
    sigemptyset(&ours.sa_mask);
    ::sigaction(SIGINT, &ours, &python_handler);
  }
  auto restore = [&] {
    if (main_thread) ::sigaction(SIGINT, &python_handler, nullptr);
  };
  try {
    std::optional<decltype(compute())> result;
    {
      py::gil_scoped_release release;
      result.emplace(compute());
    }
    restore();
    qc::set_interrupt_for_testing(0);  // a signal after the last safe point: the run is complete
    progress.rethrow();
    return std::move(*result);
  } catch (const qc::Interrupted&) {
    restore();
    qc::set_interrupt_for_testing(0);
    if (progress.failed()) progress.rethrow();
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  } catch (...) {
    restore();
    qc::set_interrupt_for_testing(0);
    throw;
  }
}

/// Python's json.loads of the document's text: the same objects as reading the file.
py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

[[noreturn]] void bad_keyword(const std::string& function, const std::string& key,
                              const std::string& allowed) {
  throw qc::InvalidInput(function + ": unknown keyword argument '" + key +
                         "' (allowed: " + allowed + ")");
}

/// A keyword's value as T; ValueError naming the keyword, its value and the type asked for.
template <class T>
T as(const std::string& function, const std::string& key, py::handle value, const char* what) {
  // Booleans are ints in Python: refuse them where a number is asked for, and numbers where a
  // bool is asked for.
  const bool is_bool = py::isinstance<py::bool_>(value);
  bool ok = false;
  if constexpr (std::is_same_v<T, bool>) {
    ok = is_bool;
  } else if constexpr (std::is_integral_v<T>) {
    ok = !is_bool && py::isinstance<py::int_>(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    ok = !is_bool && (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value));
  } else {
    ok = py::isinstance<py::str>(value);
  }
  if (ok) {
    try {
      return value.cast<T>();
    } catch (const py::cast_error&) {
      ok = false;
    }
  }
  throw qc::InvalidInput(function + ": " + key + " = " + py::repr(value).cast<std::string>() +
                         ": must be " + what);
}

/// The --set overrides from a dict {KEY: VALUE} (in order) or a list of "KEY=VALUE" strings.
std::vector<std::string> overrides_from(const std::string& function, py::handle value) {
  std::vector<std::string> out;
  if (value.is_none()) return out;
  if (py::isinstance<py::dict>(value)) {
    for (auto item : py::reinterpret_borrow<py::dict>(value)) {
      const std::string key = as<std::string>(function, "set key", item.first, "a string");
      py::handle v = item.second;
      std::string text;
      if (py::isinstance<py::bool_>(v)) {
        text = v.cast<bool>() ? "true" : "false";
      } else if (py::isinstance<py::str>(v)) {
        text = v.cast<std::string>();
      } else if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
        text = py::repr(v).cast<std::string>();  // shortest text that reads back the same
      } else {
        throw qc::InvalidInput(function + ": set['" + key +
                               "'] = " + py::repr(v).cast<std::string>() +
                               ": must be a number, a string or a bool");
      }
      out.push_back(key + "=" + text);
    }
    return out;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    for (auto item : value) out.push_back(as<std::string>(function, "set", item, "\"KEY=VALUE\""));
    return out;
  }
  throw qc::InvalidInput(function + ": set = " + py::repr(value).cast<std::string>() +
                         ": must be a dict {KEY: VALUE} or a list of \"KEY=VALUE\" strings");
}

// ---- a controller written in Python -----------------------------------------------------------

/// What a Python controller shares with its copies (every run's controller, the clones): the
/// callable, and the first failure it had (its exception, or the message of a result of the
/// wrong shape), which stops the computation and is raised once it returns.
struct PythonControllerState {
  py::object callable;
  py::object reset;  ///< callable.reset, or None
  std::string name;
  std::mutex mutex;
  bool failed = false;
  std::optional<py::error_already_set> error;  ///< the callable's exception (GIL held to drop)
  std::string invalid;                         ///< a result of the wrong shape
  ~PythonControllerState() {
    py::gil_scoped_acquire gil;
    error.reset();
    reset = py::object();
    callable = py::object();
  }
};

/// Thrown inside the computation when the Python controller failed (see PythonControllerState).
struct PythonControllerFailed : std::runtime_error {
  PythonControllerFailed() : std::runtime_error("the Python controller failed") {}
};

/// A Python callable as a qc::UserAttitudeController: per sample, with the GIL held, it is
/// called with ((target_rad, angle_rad, rate_rad_s) of roll, pitch, yaw) and returns three
/// torques [N·m], or three (torque_Nm, rate_ref_rad_s, z1, z2). `reset(sample_period_s)`, when
/// the object has it, is called before every run (and by reset()).
class PythonController final : public qc::UserAttitudeController {
 public:
  PythonController(std::shared_ptr<PythonControllerState> state, double sample_period_s)
      : state_(std::move(state)), sample_period_s_(sample_period_s) {}
  void reset() override {
    py::gil_scoped_acquire gil;
    check_not_failed();
    if (state_->reset.is_none()) return;
    try {
      state_->reset(sample_period_s_);
    } catch (py::error_already_set& e) {
      fail(std::move(e));
    }
  }
  std::array<qc::AxisCommand, 3> step(const std::array<qc::AxisMeasurement, 3>& m) override {
    py::gil_scoped_acquire gil;
    check_not_failed();
    std::array<qc::AxisCommand, 3> c{};
    try {
      const py::tuple arg =
          py::make_tuple(py::make_tuple(m[0].target_rad, m[0].angle_rad, m[0].rate_rad_s),
                         py::make_tuple(m[1].target_rad, m[1].angle_rad, m[1].rate_rad_s),
                         py::make_tuple(m[2].target_rad, m[2].angle_rad, m[2].rate_rad_s));
      const py::object r = state_->callable(arg);
      if (!read_command(r, c)) {
        invalid("returned " + short_repr(r) +
                ": must be 3 torques [N.m] (roll, pitch, yaw) or 3 (torque_Nm, rate_ref_rad_s, "
                "z1, z2)");
      }
    } catch (py::error_already_set& e) {
      fail(std::move(e));
    }
    return c;
  }
  std::string name() const override { return state_->name; }
  std::unique_ptr<qc::UserAttitudeController> clone() const override {
    return std::make_unique<PythonController>(*this);  // the same Python object
  }

 private:
  /// A number as double (a Python float or int, a numpy scalar); false for anything else.
  static bool number(PyObject* o, double& out) {
    if (PyUnicode_Check(o) || PySequence_Check(o)) return false;
    out = PyFloat_AsDouble(o);
    if (out == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      return false;
    }
    return true;
  }
  static bool read_command(const py::object& r, std::array<qc::AxisCommand, 3>& c) {
    PyObject* seq = r.ptr();
    if (PyUnicode_Check(seq) || !PySequence_Check(seq) || PySequence_Size(seq) != 3) {
      PyErr_Clear();
      return false;
    }
    for (Py_ssize_t i = 0; i < 3; ++i) {
      const py::object e = py::reinterpret_steal<py::object>(PySequence_GetItem(seq, i));
      if (!e) {
        PyErr_Clear();
        return false;
      }
      qc::AxisCommand& a = c[std::size_t(i)];
      if (number(e.ptr(), a.torque_Nm)) {
        a.rate_ref_rad_s = a.z1 = a.z2 = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (PyUnicode_Check(e.ptr()) || !PySequence_Check(e.ptr()) || PySequence_Size(e.ptr()) != 4) {
        PyErr_Clear();
        return false;
      }
      double v[4];
      for (Py_ssize_t j = 0; j < 4; ++j) {
        const py::object x = py::reinterpret_steal<py::object>(PySequence_GetItem(e.ptr(), j));
        if (!x || !number(x.ptr(), v[j])) {
          PyErr_Clear();
          return false;
        }
      }
      a = {v[0], v[1], v[2], v[3]};
    }
    return true;
  }
  static std::string short_repr(const py::handle& h) {
    std::string text = py::repr(h).cast<std::string>();
    if (text.size() > 80) text = text.substr(0, 77) + "...";
    return text;
  }
  void check_not_failed() const {
    if (state_->failed) throw PythonControllerFailed();
  }
  /// Records the first failure, asks the library to stop at its next safe point (a search
  /// catches an evaluation's exception) and throws.
  [[noreturn]] void fail(py::error_already_set&& e) {
    {
      std::lock_guard<std::mutex> lock(state_->mutex);
      if (!state_->failed) {
        state_->error = std::move(e);
        state_->failed = true;
      }
    }
    qc::set_interrupt_for_testing(SIGINT);
    throw PythonControllerFailed();
  }
  [[noreturn]] void invalid(const std::string& message) {
    {
      std::lock_guard<std::mutex> lock(state_->mutex);
      if (!state_->failed) {
        state_->invalid = "controller: " + message;
        state_->failed = true;
      }
    }
    qc::set_interrupt_for_testing(SIGINT);
    throw PythonControllerFailed();
  }

  std::shared_ptr<PythonControllerState> state_;
  double sample_period_s_;
};

/// The `controller=` keyword: a Python callable (see PythonController).
std::shared_ptr<PythonControllerState> python_controller(const std::string& function,
                                                         py::handle value) {
  if (!PyCallable_Check(value.ptr())) {
    throw qc::InvalidInput(function + ": controller = " + py::repr(value).cast<std::string>() +
                           ": must be a callable (measurements) -> 3 torques");
  }
  auto state = std::make_shared<PythonControllerState>();
  state->callable = py::reinterpret_borrow<py::object>(value);
  state->reset = py::getattr(value, "reset", py::none());
  if (!state->reset.is_none() && !PyCallable_Check(state->reset.ptr())) {
    throw qc::InvalidInput(function +
                           ": controller.reset = " + py::repr(state->reset).cast<std::string>() +
                           ": must be a method reset(sample_period_s)");
  }
  const py::object name = py::getattr(value, "__name__", py::none());
  state->name =
      "python:" + (name.is_none() ? py::str(py::type::of(value).attr("__name__")) : py::str(name))
                      .cast<std::string>();
  return state;
}

/// The factory a set-up takes: a PythonController per run, reset with the run's T.
qc::UserControllerFactory python_controller_factory(std::shared_ptr<PythonControllerState> state) {
  const std::string name = state->name;
  return {name, [state](double sample_period_s) {
            auto c = std::make_unique<PythonController>(state, sample_period_s);
            c->reset();
            return c;
          }};
}

/// Runs `compute` (through run_interruptible) and raises the Python controller's failure when
/// it had one (its exception, or ValueError for a result of the wrong shape), even when the
/// library caught the exception it threw (a search records an evaluation's error).
template <class F>
auto run_with_controller(Progress& progress, PythonControllerState* state, F&& compute)
    -> decltype(compute()) {
  if (state == nullptr) return run_interruptible(progress, std::forward<F>(compute));
  std::optional<decltype(compute())> result;
  try {
    result.emplace(run_interruptible(progress, std::forward<F>(compute)));
  } catch (...) {
    if (!state->failed) throw;
  }
  if (state->failed) {
    qc::set_interrupt_for_testing(0);
    if (state->error) {
      py::error_already_set e = std::move(*state->error);
      state->error.reset();
      throw e;
    }
    throw qc::InvalidInput(state->invalid);
  }
  return std::move(*result);
}

// ---- simulate ---------------------------------------------------------------------------------

/// One run of `scenario` as the module returns it: the result, the rows of trajectory.csv
/// (unrounded; columns qc::trajectory_csv_columns()) and summary.json (made by the report code,
/// without plots). `added`: the --disturbance-file series (nullptr: none).
struct SimulateRun {
  qc::SimulationResult result;
  py::array_t<double> rows;
  nlohmann::json summary;
};

SimulateRun simulate_run(const qc::Scenario& scenario, const qc::DisturbanceSeries* added,
                         PythonControllerState* controller, py::object progress_callable,
                         const std::string& command_line) {
  Progress progress(std::move(progress_callable));
  qc::SimulationOptions options;
  options.added_disturbance = added;
  const std::string stage = "simulating " + scenario.name + " (" +
                            (controller ? controller->name : qc::to_string(scenario.controller)) +
                            ")";
  if (progress.enabled()) options.progress = [&](double f) { progress(stage, f); };
  const qc::SimulationResult result =
      run_with_controller(progress, controller, [&] { return qc::simulate(scenario, options); });
  if (progress.enabled()) progress(stage, 1.0);
  progress.rethrow();

  const auto& names = qc::trajectory_csv_columns();
  py::array_t<double> rows({py::ssize_t(result.log.size()), py::ssize_t(names.size())});
  auto r = rows.mutable_unchecked<2>();
  for (std::size_t i = 0; i < result.log.size(); ++i) {
    const std::vector<double> row = qc::trajectory_row(result.log[i]);
    for (std::size_t j = 0; j < row.size(); ++j) r(py::ssize_t(i), py::ssize_t(j)) = row[j];
  }
  qc::SummaryContext context;
  context.command_line = command_line;
  nlohmann::json summary =
      qc::summary_json(scenario, result, qc::single_run_claims(result), context);
  return SimulateRun{result, rows, std::move(summary)};
}

py::tuple simulate(const py::dict& kwargs) {
  const std::string fn = "simulate";
  std::string scenario_name = "paper-sim";
  std::vector<std::string> overrides;
  std::optional<double> duration_s;
  std::string disturbance_file;  // empty: none
  bool compare = false;
  py::object progress_callable = py::none();
  std::shared_ptr<PythonControllerState> controller;
  for (auto item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    if (key == "scenario") {
      scenario_name = as<std::string>(fn, key, item.second, "a scenario name or a TOML file");
    } else if (key == "set") {
      overrides = overrides_from(fn, item.second);
    } else if (key == "duration_s") {
      if (!item.second.is_none()) duration_s = as<double>(fn, key, item.second, "a number [s]");
    } else if (key == "disturbance_file") {
      if (!item.second.is_none()) {
        disturbance_file = as<std::string>(fn, key, item.second, "a CSV file name");
        if (disturbance_file.empty()) {
          throw qc::InvalidInput(fn + ": disturbance_file = '': must name a CSV file (or None)");
        }
      }
    } else if (key == "compare") {
      compare = as<bool>(fn, key, item.second, "a bool");
    } else if (key == "progress") {
      progress_callable = py::reinterpret_borrow<py::object>(item.second);
    } else if (key == "controller") {
      if (!item.second.is_none()) controller = python_controller(fn, item.second);
    } else {
      bad_keyword(fn, key,
                  "scenario, set, duration_s, disturbance_file, compare, controller, progress");
    }
  }
  if (compare && controller) {
    throw qc::InvalidInput(fn +
                           ": compare = True with a controller: the comparison runs the "
                           "scenario's ADRC and the PID baseline (give one of the two)");
  }
  // As `quadcert simulate` (cli/simulate_command.cc) does with its options.
  qc::Scenario scenario = qc::load_scenario(scenario_name, overrides);
  if (duration_s) {
    qc::require_positive("duration_s", *duration_s);
    scenario.duration_s = *duration_s;
    try {
      scenario.validate();
    } catch (const qc::InvalidInput& e) {
      throw qc::InvalidInput("duration_s = " + qc::format_number(*duration_s) + ": " + e.what());
    }
  }
  if (compare || scenario.controller == qc::AttitudeControllerKind::kPid) {
    scenario.pid = qc::pid_baseline_for(scenario);
  }
  if (controller) qc::set_user_controller(scenario, python_controller_factory(controller));
  scenario.validate();
  std::optional<qc::DisturbanceSeries> added;
  if (!disturbance_file.empty()) {
    try {
      added = qc::load_disturbance_series_csv(disturbance_file, scenario.sample_period_s);
    } catch (const qc::InvalidInput& e) {
      // The loader names the file (its parse errors by FILE:LINE, an unreadable one as
      // "--disturbance-file FILE"): the keyword instead of the program's option.
      const std::string what = e.what();
      const std::string option = "--disturbance-file ";
      if (what.rfind(option, 0) == 0) {
        throw qc::InvalidInput("disturbance_file = " + what.substr(option.size()));
      }
      if (what.find(disturbance_file) != std::string::npos) throw;
      throw qc::InvalidInput("disturbance_file = " + disturbance_file + ": " + what);
    }
  }
  const qc::DisturbanceSeries* added_ptr = added ? &*added : nullptr;
  std::string command_line = "quadcert.simulate(scenario=" + scenario_name;
  if (controller) command_line += ", controller=" + controller->name;
  if (!disturbance_file.empty()) command_line += ", disturbance_file=" + disturbance_file;
  if (compare) command_line += ", compare=True";
  command_line += ")";
  if (!compare) {
    const SimulateRun run =
        simulate_run(scenario, added_ptr, controller.get(), progress_callable, command_line);
    return py::make_tuple(py::cast(qc::trajectory_csv_columns()), run.rows, to_python(run.summary));
  }
  qc::Scenario adrc = scenario;
  adrc.controller = qc::AttitudeControllerKind::kAdrc;
  qc::Scenario pid = scenario;
  pid.controller = qc::AttitudeControllerKind::kPid;
  adrc.validate();
  pid.validate();
  const SimulateRun a = simulate_run(adrc, added_ptr, nullptr, progress_callable, command_line);
  const SimulateRun p = simulate_run(pid, added_ptr, nullptr, progress_callable, command_line);
  const qc::CompareReport cmp =
      qc::make_compare_report(scenario, a.result, p.result, a.summary, p.summary);
  // The tuple of one run, then the PID run's rows and summary and compare.json.
  return py::make_tuple(py::cast(qc::trajectory_csv_columns()), a.rows, to_python(a.summary),
                        p.rows, to_python(p.summary), to_python(cmp.json));
}

// ---- lyapunov_check ---------------------------------------------------------------------------

/// The module's keywords in the messages of lyapunov-check's bounds (lyapunov_options.h).
const qc::LyapunovOptionNames& lyapunov_keyword_names() {
  static const qc::LyapunovOptionNames names{{"samples", "samples"},
                                             {"closed_loop_samples", "closed_loop_samples"},
                                             {"horizon", "horizon_s"},
                                             {"total", "samples x horizon_s"}};
  return names;
}

py::object lyapunov_check(const py::dict& kwargs) {
  const std::string fn = "lyapunov_check";
  const char* allowed =
      "scenario, set, samples, closed_loop_samples, seed, trajectory, horizon_s, sampler, box, "
      "zeta0, accel_perturbation, ideal_attitude_tolerance, threads, worst_case, "
      "worst_case_method, worst_case_budget, invariant, progress";
  qc::LyapunovInvocation inv;
  qc::LyapunovCheckOptions o;
  py::object progress_callable = py::none();
  for (auto item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    const py::handle v = item.second;
    if (key == "scenario") {
      inv.scenario = as<std::string>(fn, key, v, "a scenario name or a TOML file");
    } else if (key == "set") {
      inv.sets = overrides_from(fn, v);
    } else if (key == "samples") {
      o.samples = as<long>(fn, key, v, "an integer");
    } else if (key == "closed_loop_samples") {
      o.closed_loop_samples = as<long>(fn, key, v, "an integer");
    } else if (key == "seed") {
      o.seed = as<std::uint64_t>(fn, key, v, "an integer in [0, 2^64 - 1]");
    } else if (key == "trajectory") {
      o.selection = qc::parse_trajectory_selection(as<std::string>(fn, key, v, "a string"));
    } else if (key == "horizon_s") {
      const double horizon_s = as<double>(fn, key, v, "a number [s]");
      qc::check_lyapunov_horizon(horizon_s, lyapunov_keyword_names());
      o.set_horizon(horizon_s);
    } else if (key == "sampler") {
      o.sampler = qc::parse_sampler_kind(as<std::string>(fn, key, v, "a string"));
    } else if (key == "box") {
      if (!py::isinstance<py::dict>(v)) {
        throw qc::InvalidInput(fn + ": box = " + py::repr(v).cast<std::string>() +
                               ": must be a dict {NAME: (LO, HI)}");
      }
      for (auto b : py::reinterpret_borrow<py::dict>(v)) {
        const std::string name = as<std::string>(fn, "box name", b.first, "a string");
        const auto lohi = py::reinterpret_borrow<py::sequence>(b.second);
        if (!py::isinstance<py::sequence>(b.second) || py::len(lohi) != 2) {
          throw qc::InvalidInput(fn + ": box['" + name + "'] = " +
                                 py::repr(b.second).cast<std::string>() + ": must be (LO, HI)");
        }
        const double lo = as<double>(fn, "box['" + name + "'][0]", lohi[0], "a number");
        const double hi = as<double>(fn, "box['" + name + "'][1]", lohi[1], "a number");
        o.boxes.set_from_spec(name + "=" + py::repr(py::float_(lo)).cast<std::string>() + "," +
                              py::repr(py::float_(hi)).cast<std::string>());
      }
    } else if (key == "zeta0") {
      o.zeta0 = as<double>(fn, key, v, "a number [rad/s]");
    } else if (key == "accel_perturbation") {
      o.accel_perturbation = as<double>(fn, key, v, "a number [m/s^2]");
    } else if (key == "ideal_attitude_tolerance") {
      o.ideal_attitude_tolerance = as<double>(fn, key, v, "a number");
    } else if (key == "threads") {
      o.threads = as<int>(fn, key, v, "an integer (0: all cores)");
    } else if (key == "worst_case") {
      o.worst_case.enabled = as<bool>(fn, key, v, "a bool");
    } else if (key == "worst_case_method") {
      o.worst_case.method = as<std::string>(fn, key, v, "a string");
      qc::require_one_falsify_method(key, o.worst_case.method);
    } else if (key == "worst_case_budget") {
      o.worst_case.budget = as<long>(fn, key, v, "an integer");
    } else if (key == "invariant") {
      o.certify_invariant = as<bool>(fn, key, v, "a bool");
    } else if (key == "progress") {
      progress_callable = py::reinterpret_borrow<py::object>(v);
    } else {
      bad_keyword(fn, key, allowed);
    }
  }
  // The program's bounds on the work, before any (named by the keywords).
  qc::check_lyapunov_sample_counts(o.samples, o.closed_loop_samples, lyapunov_keyword_names());
  o.validate();
  const qc::Scenario scenario = qc::load_scenario(inv.scenario, inv.sets);
  qc::check_lyapunov_total_work(o, scenario.sample_period_s, lyapunov_keyword_names());
  Progress progress(progress_callable);
  qc::LyapunovCheckOptions run_options = o;
  if (progress.enabled()) {
    run_options.progress = [&](long done, long count) {
      progress("trajectories", double(done) / double(count));
    };
  }
  qc::LyapunovCheckResult res =
      run_interruptible(progress, [&] { return qc::run_lyapunov_check(scenario, run_options); });
  qc::attach_replay_commands(res, inv, o);
  return to_python(qc::lyapunov_json(scenario, o, inv, res));
}

// ---- falsify ----------------------------------------------------------------------------------

py::object falsify(const py::dict& kwargs) {
  const std::string fn = "falsify";
  qc::FalsifySpec given;
  qc::SearchOptions base;  // threads and stop_at_counterexample, as the program's options
  std::string problem_file;
  std::string out = "out/falsify";  // the program's default --out: named by the replay commands
  py::object progress_callable = py::none();
  std::shared_ptr<PythonControllerState> controller;
  for (auto item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    const py::handle v = item.second;
    if (key == "system") {
      given.system = as<std::string>(fn, key, v, "a string");
    } else if (key == "axis") {
      given.axis = as<std::string>(fn, key, v, "a string");
    } else if (key == "objective") {
      given.objective = as<std::string>(fn, key, v, "a string");
    } else if (key == "disturbance_class") {
      given.disturbance_class = as<std::string>(fn, key, v, "a string");
    } else if (key == "set") {
      for (const auto& s : overrides_from(fn, v)) {
        given.settings.push_back(qc::split_falsify_setting(s));
      }
    } else if (key == "method") {
      given.method = as<std::string>(fn, key, v, "a string");
    } else if (key == "budget") {
      given.budget = as<long>(fn, key, v, "an integer");
    } else if (key == "seed") {
      given.seed = as<std::uint64_t>(fn, key, v, "an integer in [0, 2^64 - 1]");
    } else if (key == "scenario") {
      given.scenario = as<std::string>(fn, key, v, "a scenario name or a TOML file");
    } else if (key == "problem") {
      problem_file = as<std::string>(fn, key, v, "a TOML problem file");
    } else if (key == "out") {
      out = as<std::string>(fn, key, v, "a folder name (only named by the replay commands)");
    } else if (key == "threads") {
      base.threads = as<int>(fn, key, v, "an integer >= 0 (0: every core)");
    } else if (key == "stop_at_counterexample") {
      base.stop_at_counterexample = as<bool>(fn, key, v, "True or False");
    } else if (key == "progress") {
      progress_callable = py::reinterpret_borrow<py::object>(v);
    } else if (key == "controller") {
      if (!v.is_none()) controller = python_controller(fn, v);
    } else {
      bad_keyword(fn, key,
                  "system, axis, objective, disturbance_class, set, method, budget, seed, "
                  "scenario, problem, threads, stop_at_counterexample, out, controller, progress");
    }
  }
  qc::FalsifyPlan plan = qc::plan_falsify(given, problem_file, base);
  if (controller) {
    if (plan.problem.system != qc::FalsifySystem::kClosedLoop) {
      throw qc::InvalidInput(fn + ": controller: only for system = \"closed-loop\" (the system " +
                             "is \"" + qc::to_string(plan.problem.system) + "\")");
    }
    qc::set_user_controller(plan.problem.closed.scenario, python_controller_factory(controller));
    plan.problem.closed.validate();
    // One Python object serves every simulation: one at a time (the GIL would serialise them
    // anyway, and the object's state must not be shared by two runs at once).
    plan.options.threads = 1;
  }
  Progress progress(progress_callable);
  // The search reports no fraction: the stage's start and end.
  if (progress.enabled()) progress("searching", 0.0);
  const qc::FalsifyResult result = run_with_controller(progress, controller.get(), [&] {
    return qc::run_falsify(plan.problem, plan.methods, plan.options);
  });
  if (progress.enabled()) progress("searching", 1.0);
  progress.rethrow();
  return to_python(qc::falsify_json(qc::falsify_report_input(plan, out), result));
}

// ---- reach ------------------------------------------------------------------------------------

py::object reach(const py::dict& kwargs) {
  const std::string fn = "reach";
  qc::ReachRequest request;
  request.system = "arch-quad";
  request.no_plots = true;  // the module renders no plots: reach.json records --no-plots
  py::object progress_callable = py::none();
  std::shared_ptr<PythonControllerState> controller;
  for (auto item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    const py::handle v = item.second;
    if (key == "system") {
      request.system = as<std::string>(fn, key, v, "a string (arch-quad)");
    } else if (key == "spec") {
      if (!v.is_none()) request.spec = as<std::string>(fn, key, v, "a specification file");
    } else if (key == "delta") {
      if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) {
        request.deltas = {as<double>(fn, key, v, "a number or a list of numbers")};
      } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
        for (auto d : v) request.deltas.push_back(as<double>(fn, key, d, "a number"));
      } else {
        throw qc::InvalidInput(fn + ": delta = " + py::repr(v).cast<std::string>() +
                               ": must be a number or a list of numbers");
      }
    } else if (key == "step_s") {
      request.step_s = as<double>(fn, key, v, "a number [s]");
    } else if (key == "max_pieces") {
      request.max_pieces = as<int>(fn, key, v, "an integer");
    } else if (key == "simulations") {
      request.simulations = as<int>(fn, key, v, "an integer");
    } else if (key == "seed") {
      request.seed = as<std::uint64_t>(fn, key, v, "an integer in [0, 2^64 - 1]");
    } else if (key == "threads") {
      request.threads = as<int>(fn, key, v, "an integer (0: all cores)");
    } else if (key == "out") {
      request.out = as<std::string>(fn, key, v, "a folder name (only named by the command line)");
    } else if (key == "progress") {
      progress_callable = py::reinterpret_borrow<py::object>(v);
    } else {
      bad_keyword(fn, key,
                  "system, spec, delta, step_s, max_pieces, simulations, seed, threads, out, "
                  "progress");
    }
  }
  std::vector<qc::ArchQuadRun> runs =
      qc::plan_reach(request, {{"system", "system"},
                               {"reach.delta", "delta"},
                               {"flowpipe.step_s", "step_s"},
                               {"reach.max_pieces", "max_pieces"},
                               {"reach.simulations", "simulations"},
                               {"reach.simulation_step_s", "step_s"}});
  Progress progress(progress_callable);
  run_interruptible(progress, [&] {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (progress.enabled()) {
        progress("Delta = " + qc::format_number(runs[i].options.delta),
                 double(i) / double(runs.size()));
      }
      runs[i].result = qc::reach_arch_quad(runs[i].options);
      qc::throw_if_interrupted();
    }
    return 0;
  });
  if (progress.enabled()) progress("done", 1.0);
  progress.rethrow();
  return py::module_::import("json").attr("loads")(
      qc::reach_json_text(runs, qc::reach_command_text(request, runs)));
}

// ---- gain_region ------------------------------------------------------------------------------

py::object gain_region(const py::dict& kwargs) {
  const std::string fn = "gain_region";
  std::string config, preset;
  std::vector<std::string> sets;
  std::string out = "out/gain-region";  // the program's default --out: named by the report
  int threads = 0;
  bool recheck = false;
  std::string checkpoint_dir;          // empty: no checkpoints
  double checkpoint_interval_s = 5.0;  // the program's default --checkpoint-interval-s
  bool restart = false;
  py::object progress_callable = py::none();
  for (auto item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    const py::handle v = item.second;
    if (key == "checkpoint_dir") {
      if (!v.is_none()) checkpoint_dir = as<std::string>(fn, key, v, "a folder name");
    } else if (key == "checkpoint_interval_s") {
      checkpoint_interval_s = as<double>(fn, key, v, "a number [s]");
    } else if (key == "restart") {
      restart = as<bool>(fn, key, v, "a bool");
    } else if (key == "preset") {
      if (!v.is_none()) preset = as<std::string>(fn, key, v, "a preset name");
    } else if (key == "config") {
      if (!v.is_none()) config = as<std::string>(fn, key, v, "a TOML file");
    } else if (key == "set") {
      sets = overrides_from(fn, v);
    } else if (key == "threads") {
      threads = as<int>(fn, key, v, "an integer (0: all cores)");
    } else if (key == "recheck") {
      recheck = as<bool>(fn, key, v, "a bool");
    } else if (key == "out") {
      out = as<std::string>(fn, key, v, "a folder name (only named by the report)");
    } else if (key == "progress") {
      progress_callable = py::reinterpret_borrow<py::object>(v);
    } else {
      bad_keyword(fn, key,
                  "preset, config, set, threads, recheck, out, checkpoint_dir, "
                  "checkpoint_interval_s, restart, progress");
    }
  }
  if (config.empty() == preset.empty()) {
    std::string known;
    for (const auto& n : qc::gain_region_preset_names()) known += (known.empty() ? "" : ", ") + n;
    throw qc::InvalidInput(
        fn + ": give exactly one of config=FILE or preset=NAME (presets: " + known + ")");
  }
  qc::GainRegionOptions options = config.empty() ? qc::gain_region_preset(preset, sets)
                                                 : qc::load_gain_region_config(config, sets);
  options.threads = threads;
  options.recheck = recheck;
  options.validate();
  qc::require(std::isfinite(checkpoint_interval_s) && checkpoint_interval_s >= 0.0,
              "checkpoint_interval_s", checkpoint_interval_s, ">= 0 (0: after every chunk)");
  // Checkpoints as `quadcert gain-region --out DIR` keeps them (cli/gain_region_command.cc):
  // resumed from unless restart (one of another configuration is refused before any work),
  // written after a chunk at most every checkpoint_interval_s and when the run stops, removed
  // once it is complete.
  const std::string hash = qc::gain_region_config_hash(options);
  std::optional<qc::GainRegionState> resume;
  if (!checkpoint_dir.empty()) {
    if (!restart) resume = qc::read_gain_region_checkpoint(checkpoint_dir, options, hash);
    std::filesystem::create_directories(checkpoint_dir);
    qc::remove_stale_checkpoint_temporaries(checkpoint_dir);
  }
  // The module renders no maps: the report is the one of --no-maps.
  const qc::GainRegionReportContext ctx =
      qc::gain_region_report_context(config, preset, sets, recheck, /*no_maps=*/true, out);
  Progress progress(progress_callable);
  qc::GainRegionRunControl control;
  control.recheck_here = true;
  control.resume = resume ? &*resume : nullptr;
  auto last_checkpoint = std::chrono::steady_clock::now();
  if (progress.enabled() || !checkpoint_dir.empty()) {
    control.after_chunk = [&](std::size_t index, const std::vector<const qc::RegionState*>& states,
                              bool stopping) {
      if (progress.enabled()) {
        const qc::RegionState& s = *states.back();
        progress(options.conditions[index],
                 std::min(1.0, s.certified_volume + s.falsified_volume + s.undecided_volume));
      }
      if (checkpoint_dir.empty()) return;
      const std::chrono::duration<double> since =
          std::chrono::steady_clock::now() - last_checkpoint;
      if (!stopping && since.count() < checkpoint_interval_s) return;
      qc::write_gain_region_checkpoint(checkpoint_dir, hash, states);
      last_checkpoint = std::chrono::steady_clock::now();
    };
  }
  const qc::GainRegionResult result =
      run_interruptible(progress, [&] { return qc::run_gain_region(options, control); });
  if (!checkpoint_dir.empty()) qc::remove_gain_region_checkpoint(checkpoint_dir);
  return py::module_::import("json").attr("loads")(qc::gain_region_json(result, ctx).dump());
}

// ---- estimator_bench --------------------------------------------------------------------------

py::object estimator_bench(const py::dict& kwargs) {
  const std::string fn = "estimator_bench";
  std::string config;
  bool quick = false;
  py::object progress_callable = py::none();
  for (auto item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    if (key == "config") {
      if (!item.second.is_none()) config = as<std::string>(fn, key, item.second, "a TOML file");
    } else if (key == "quick") {
      quick = as<bool>(fn, key, item.second, "a bool");
    } else if (key == "progress") {
      progress_callable = py::reinterpret_borrow<py::object>(item.second);
    } else {
      bad_keyword(fn, key, "config, quick, progress");
    }
  }
  qc::EstimatorBenchOptions options =
      config.empty() ? qc::EstimatorBenchOptions{} : qc::load_bench_config(config);
  if (quick) options = qc::quick_options(options);
  options.validate();
  Progress progress(progress_callable);
  if (progress.enabled()) options.progress = [&](double f) { progress("estimator jobs", f); };
  const qc::EstimatorBenchResult result =
      run_interruptible(progress, [&] { return qc::run_estimator_bench(options); });
  return to_python(qc::bench_to_json(result));
}

std::string data_dir() {
  const auto d = qc::find_data_dir();
  return d ? d->string() : std::string();
}

}  // namespace

PYBIND11_MODULE(_quadcert, m) {
  m.doc() = "quadcert's analyses (see python/quadcert/__init__.py)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const qc::InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const qc::Interrupted&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });
  m.def("simulate", &simulate, py::arg("kwargs"));
  m.def("lyapunov_check", &lyapunov_check, py::arg("kwargs"));
  m.def("estimator_bench", &estimator_bench, py::arg("kwargs"));
  m.def("falsify", &falsify, py::arg("kwargs"));
  m.def("reach", &reach, py::arg("kwargs"));
  m.def("gain_region", &gain_region, py::arg("kwargs"));
  m.def("data_dir", &data_dir, "The data folder found at run time ('' when none).");
  m.attr("__version__") = QUADCERT_VERSION;
}
