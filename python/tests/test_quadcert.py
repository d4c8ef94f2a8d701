# SPDX-License-Identifier: MIT
"""The Python module against the program: for the same inputs, the module's results equal the
files `quadcert` writes in the same test run (every key), bad keywords raise ValueError naming
them, InvalidInput keeps the program's message, Ctrl-C raises KeyboardInterrupt, progress is
reported. ctest (python.pytest) sets PYTHONPATH to <build>/python and QUADCERT_BINARY."""
import json
import math
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import quadcert

QUADCERT = os.environ.get("QUADCERT_BINARY", "quadcert")

# Keys whose values differ between two runs by nature: measured times, and summary.json's record
# of how the run was made (the command line; the module renders no plots, so "plots" is absent).
MEASURED = {"wall_time_s", "seconds"}  # seconds: region.json's time per condition


def run_cli(args, cwd):
    return subprocess.run([QUADCERT, *args], cwd=cwd, capture_output=True, text=True)


def assert_same(cli, py, path="", skip=frozenset()):
    """Every key of both documents, recursively; floats equal exactly (the same computation,
    written by the same serializer), but measured times (MEASURED: only presence and type)."""
    if isinstance(cli, dict):
        assert isinstance(py, dict), path
        assert sorted(set(cli) - skip) == sorted(set(py) - skip), path
        for k in cli:
            if k in skip:
                continue
            if k in MEASURED:
                assert type(cli[k]) is type(py[k]), path + "/" + k
                continue
            assert_same(cli[k], py[k], path + "/" + k)
    elif isinstance(cli, list):
        assert isinstance(py, list) and len(cli) == len(py), path
        for i, (a, b) in enumerate(zip(cli, py)):
            assert_same(a, b, f"{path}[{i}]")
    else:
        assert cli == py, f"{path}: program {cli!r}, module {py!r}"


def test_simulate_equals_the_program(tmp_path):
    sets = {"attitude.roll.beta1": 1200, "disturbance.seed": 7}
    out = tmp_path / "sim"
    r = run_cli(["simulate", "--scenario", "paper-sim", "--set", "attitude.roll.beta1=1200",
                 "--set", "disturbance.seed=7", "--duration", "2", "--no-plots",
                 "--out", str(out)], tmp_path)
    assert r.returncode in (0, 1), r.stderr
    cli_summary = json.loads((out / "summary.json").read_text())
    sim = quadcert.simulate(scenario="paper-sim", set=sets, duration_s=2)
    assert "plots" in cli_summary and "plots" not in sim.summary
    assert sim.summary["command_line"].startswith("quadcert.simulate(")
    assert_same(cli_summary, sim.summary, skip={"plots", "command_line"})
    assert sim.diverged == cli_summary["diverged"]
    # trajectory.csv holds 10 significant digits ("%.10g"): |csv - exact| <= 5e-10 |exact|.
    csv = np.genfromtxt(out / "trajectory.csv", delimiter=",", names=True)
    assert csv.dtype.names == sim.columns
    assert len(csv) == len(sim.trajectory) > 0
    for name in sim.columns:
        np.testing.assert_allclose(csv[name], sim.trajectory[name], rtol=5e-10 * (1 + 1e-6),
                                   atol=0, equal_nan=True, err_msg=name)


def test_lyapunov_check_equals_the_program(tmp_path):
    # The replay commands inside lyapunov.json name --out: the program is given the module's.
    r = run_cli(["lyapunov-check", "--samples", "8", "--closed-loop-samples", "1",
                 "--no-invariant", "--no-plots", "--threads", "2", "--seed", "3",
                 "--out", "out/lyapunov-check"], tmp_path)
    assert r.returncode in (0, 1), r.stderr
    cli = json.loads((tmp_path / "out/lyapunov-check/lyapunov.json").read_text())
    py = quadcert.lyapunov_check(samples=8, closed_loop_samples=1, invariant=False, threads=2,
                                 seed=3)
    assert_same(cli, py)
    assert len(py["claims"]) > 0
    for claim in py["claims"]:
        assert claim["verdict"] in quadcert.VERDICTS
    # The comparison can fail: another seed samples other trajectories.
    other = quadcert.lyapunov_check(samples=8, closed_loop_samples=1, invariant=False,
                                    threads=2, seed=4)
    with pytest.raises(AssertionError):
        assert_same(cli, other)


def test_estimator_bench_equals_the_program(tmp_path):
    out = tmp_path / "bench"
    r = run_cli(["estimator-bench", "--quick", "--no-plots", "--out", str(out)], tmp_path)
    assert r.returncode in (0, 1), r.stderr
    cli = json.loads((out / "estimators.json").read_text())
    py = quadcert.estimator_bench(quick=True)
    assert_same(cli, py)


def test_falsify_equals_the_program(tmp_path):
    args = ["--system", "error-system", "--axis", "x", "--objective", "peak-position-error",
            "--class", "piecewise-constant", "--method", "random", "--budget", "20",
            "--set", "bound=1.5"]
    r = run_cli(["falsify", *args, "--no-plots"], tmp_path)  # --out: the default out/falsify
    assert r.returncode in (0, 1), r.stderr
    cli = json.loads((tmp_path / "out/falsify/falsify.json").read_text())
    py = quadcert.falsify(system="error-system", axis="x", objective="peak-position-error",
                          disturbance_class="piecewise-constant", method="random", budget=20,
                          set={"bound": 1.5})
    assert_same(cli, py)


def test_closed_loop_falsify_of_a_problem_file_equals_the_program(tmp_path):
    # An installed example problem (share/quadcert/falsify-problems), its budget overridden; the
    # replay commands name the --out folder, given to both.
    problem = os.path.join(quadcert.data_dir(), "falsify-problems", "closed-loop.toml")
    out = str(tmp_path / "f")
    r = run_cli(["falsify", "--problem", problem, "--budget", "4", "--no-plots", "--out", out],
                tmp_path)
    assert r.returncode in (0, 1), r.stderr
    cli = json.loads((tmp_path / "f" / "falsify.json").read_text())
    py = quadcert.falsify(problem=problem, budget=4, out=out)
    assert_same(cli, py)
    assert py["verdict"]["verdict"] in quadcert.VERDICTS


def test_reach_equals_the_program(tmp_path):
    # reach.json records the command line: the module's says --no-plots and --out out/reach.
    r = run_cli(["reach", "--system", "arch-quad", "--delta", "0.1", "--simulations", "20",
                 "--threads", "2", "--no-plots"], tmp_path)
    assert r.returncode in (0, 1), r.stderr
    cli = json.loads((tmp_path / "out/reach/reach.json").read_text())
    py = quadcert.reach(delta=0.1, simulations=20, threads=2)
    assert_same(cli, py)


def test_gain_region_equals_the_program(tmp_path):
    # The module's report is the one of --no-maps into the default out/gain-region.
    r = run_cli(["gain-region", "--preset", "eso-gains", "--threads", "2", "--no-maps"], tmp_path)
    assert r.returncode in (0, 1), r.stderr
    cli = json.loads((tmp_path / "out/gain-region/region.json").read_text())
    seen = []
    py = quadcert.gain_region(preset="eso-gains", threads=2,
                              progress=lambda stage, f: seen.append((stage, f)))
    assert_same(cli, py)
    assert seen and all(0.0 <= f <= 1.0 for _, f in seen)
    with pytest.raises(ValueError, match="exactly one of config=FILE or preset=NAME"):
        quadcert.gain_region()


def test_bad_keywords_raise_value_error_naming_them():
    with pytest.raises(ValueError, match="'durration_s'"):
        quadcert.simulate(durration_s=1.0)
    with pytest.raises(ValueError, match="samples = '8'"):
        quadcert.lyapunov_check(samples="8")
    with pytest.raises(ValueError, match="invariant = 1"):
        quadcert.lyapunov_check(invariant=1)
    with pytest.raises(ValueError, match="'class_'"):
        quadcert.falsify(class_="sinusoids")
    with pytest.raises(ValueError, match="budget = 2.5"):
        quadcert.falsify(budget=2.5)
    with pytest.raises(ValueError, match="^step_s = "):
        quadcert.reach(step_s=5.0)  # the library's message, naming the keyword
    with pytest.raises(ValueError, match="delta = 'wide'"):
        quadcert.reach(delta="wide")
    with pytest.raises(ValueError, match="'quik'"):
        quadcert.estimator_bench(quik=True)
    with pytest.raises(ValueError, match="duration_s"):
        quadcert.simulate(duration_s=-1.0)


def test_invalid_input_keeps_the_programs_message(tmp_path):
    r = run_cli(["simulate", "--set", "attitude.roll.beta1=-5", "--out", str(tmp_path / "s")],
                tmp_path)
    assert r.returncode == 2
    prefix = "quadcert: error: "
    message = r.stderr.strip().splitlines()[-1]
    assert message.startswith(prefix)
    with pytest.raises(ValueError) as e:
        quadcert.simulate(set={"attitude.roll.beta1": -5})
    assert str(e.value) == message[len(prefix):]


def test_progress_is_reported_and_its_exception_stops_the_run():
    seen = []
    quadcert.simulate(duration_s=1.0, progress=lambda stage, f: seen.append((stage, f)))
    assert seen and seen[-1][1] == 1.0 and all(0.0 <= f <= 1.0 for _, f in seen)

    def fail(stage, fraction):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        quadcert.simulate(duration_s=1.0, progress=fail)


def test_ctrl_c_raises_keyboard_interrupt():
    # 2000 s of simulated time take about 3 s here (1000 s: 1.6 s); SIGINT arrives after 0.3 s.
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            quadcert.simulate(duration_s=2000.0)
    finally:
        timer.cancel()
    # Python's own handler is back, and the library's flag is clear: the next run completes.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert not quadcert.simulate(duration_s=0.5).diverged


def test_data_dir_is_found_without_a_source_path():
    d = quadcert.data_dir()
    assert os.path.isfile(os.path.join(d, "scenarios", "paper-sim.toml"))
    assert math.isfinite(quadcert.simulate(duration_s=0.1).summary["duration_s"])


def cli_error(r):
    """The message of a refused `quadcert` run (exit status 2), without its prefix."""
    assert r.returncode == 2, r.stdout + r.stderr
    prefix = "quadcert: error: "
    message = r.stderr.strip().splitlines()[-1]
    assert message.startswith(prefix), r.stderr
    return message[len(prefix):]


# lyapunov-check's bounds on the work (lyapunov_options.h) and its worst-case method
# (falsify/search.h require_one_falsify_method): the program's message, naming the keyword
# instead of the option, before any work is done.
@pytest.mark.parametrize("args,kwargs,option,keyword", [
    (["--samples", "100001"], dict(samples=100001), "--samples", "samples"),
    (["--closed-loop-samples", "10001"], dict(closed_loop_samples=10001),
     "--closed-loop-samples", "closed_loop_samples"),
    (["--horizon", "1000.5"], dict(horizon_s=1000.5), "--horizon", "horizon_s"),
    # Each within its own bound; together 6e11 RK4 steps (T = 1 ms) of at most 1e10.
    (["--samples", "100000", "--horizon", "1000"], dict(samples=100000, horizon_s=1000),
     "--samples x --horizon", "samples x horizon_s"),
    # The worst case's method: one method of falsify ("all" is not one).
    (["--worst-case", "--worst-case-method", "all"], dict(worst_case=True, worst_case_method="all"),
     "--worst-case-method", "worst_case_method"),
])
def test_lyapunov_check_bounds_the_work_as_the_program(tmp_path, args, kwargs, option, keyword):
    message = cli_error(run_cli(["lyapunov-check", *args, "--no-plots",
                                 "--out", str(tmp_path / "l")], tmp_path))
    assert message.startswith(option + " = "), message
    with pytest.raises(ValueError) as e:
        quadcert.lyapunov_check(**kwargs)
    assert str(e.value) == keyword + message[len(option):]
    assert not (tmp_path / "l").exists()


def strip_run_record(summary):
    """A summary without how its run was made (command_line; plots: the module renders none)."""
    return {k: v for k, v in summary.items() if k not in ("command_line", "plots")}


def assert_trajectory_equals_csv(csv_path, sim):
    csv = np.genfromtxt(csv_path, delimiter=",", names=True)
    assert csv.dtype.names == sim.columns
    assert len(csv) == len(sim.trajectory) > 0
    for name in sim.columns:
        np.testing.assert_allclose(csv[name], sim.trajectory[name], rtol=5e-10 * (1 + 1e-6),
                                   atol=0, equal_nan=True, err_msg=name)


def test_simulate_compare_equals_the_program(tmp_path):
    out = tmp_path / "cmp"
    r = run_cli(["simulate", "--compare", "--set", "disturbance.seed=5", "--duration", "1.5",
                 "--no-plots", "--out", str(out)], tmp_path)
    assert r.returncode in (0, 1), r.stderr
    cli = json.loads((out / "compare.json").read_text())
    py = quadcert.simulate(compare=True, set={"disturbance.seed": 5}, duration_s=1.5)
    assert isinstance(py, quadcert.Comparison)
    assert sorted(cli) == sorted(py.report)
    assert_same({k: v for k, v in cli.items() if k not in ("adrc", "pid")},
                {k: v for k, v in py.report.items() if k not in ("adrc", "pid")})
    for run in ("adrc", "pid"):
        cli_summary = json.loads((out / run / "summary.json").read_text())
        assert strip_run_record(cli[run]) == strip_run_record(cli_summary)
        assert_same(strip_run_record(cli[run]), strip_run_record(py.report[run]))
        assert py.report[run] == getattr(py, run).summary
        assert_trajectory_equals_csv(out / run / "trajectory.csv", getattr(py, run))
    assert py.adrc.summary["controller"] != py.pid.summary["controller"]
    with pytest.raises(ValueError, match="compare"):
        quadcert.simulate(compare=True, controller=lambda x: (0.0, 0.0, 0.0), duration_s=0.1)


def write_disturbance_csv(path, rows, period_s=0.001):
    lines = ["t_s,force_x_N,force_y_N,force_z_N,torque_roll_Nm,torque_pitch_Nm,torque_yaw_Nm"]
    for k in range(rows):
        lines.append(f"{k * period_s:.6f},0.5,0,0,{0.02 if k < rows // 2 else -0.01},0,0.003")
    path.write_text("\n".join(lines) + "\n")


def test_simulate_disturbance_file_equals_the_program(tmp_path):
    f = tmp_path / "disturbance.csv"
    write_disturbance_csv(f, 600)
    out = tmp_path / "sim"
    r = run_cli(["simulate", "--disturbance-file", str(f), "--duration", "1", "--no-plots",
                 "--out", str(out)], tmp_path)
    assert r.returncode in (0, 1), r.stderr
    cli_summary = json.loads((out / "summary.json").read_text())
    py = quadcert.simulate(disturbance_file=str(f), duration_s=1)
    assert_same(strip_run_record(cli_summary), strip_run_record(py.summary))
    assert_trajectory_equals_csv(out / "trajectory.csv", py)
    # The series is applied: the run differs from the one without it.
    plain = quadcert.simulate(duration_s=1)
    assert not np.array_equal(plain.trajectory["roll_rad"], py.trajectory["roll_rad"])


def test_a_bad_disturbance_file_raises_value_error_naming_it(tmp_path):
    bad = tmp_path / "bad.csv"
    write_disturbance_csv(bad, 10, period_s=0.002)  # written for another sample period
    message = cli_error(run_cli(["simulate", "--disturbance-file", str(bad), "--no-plots",
                                 "--out", str(tmp_path / "s")], tmp_path))
    with pytest.raises(ValueError) as e:
        quadcert.simulate(disturbance_file=str(bad), duration_s=0.1)
    assert str(e.value) == message and str(bad) in message
    missing = tmp_path / "missing.csv"
    with pytest.raises(ValueError) as e:
        quadcert.simulate(disturbance_file=str(missing))
    assert str(e.value) == f"disturbance_file = {missing}: cannot be read"


def test_gain_region_resumes_from_its_checkpoint_to_the_programs_region(tmp_path):
    r = run_cli(["gain-region", "--preset", "eso-gains", "--threads", "2", "--no-maps"], tmp_path)
    assert r.returncode in (0, 1), r.stderr
    cli = json.loads((tmp_path / "out/gain-region/region.json").read_text())
    ck = tmp_path / "ck"
    checkpoint = ck / "gain-region.checkpoint"

    calls = []

    def stop(stage, fraction):  # raises at its third call (a run from the start: 0, 0, 0, ...)
        calls.append((stage, fraction))
        if len(calls) >= 3:
            raise RuntimeError("stopped after the first chunk")

    # Stopped by its progress callback: the checkpoint written when the run stops stays.
    with pytest.raises(RuntimeError, match="stopped after the first chunk"):
        quadcert.gain_region(preset="eso-gains", threads=2, checkpoint_dir=str(ck),
                             progress=stop)
    assert checkpoint.is_file()
    seen = []
    resumed = quadcert.gain_region(preset="eso-gains", threads=2, checkpoint_dir=str(ck),
                                   progress=lambda stage, f: seen.append((stage, f)))
    assert_same(cli, resumed)
    assert calls[0][1] == 0.0
    assert not checkpoint.exists()  # the run is complete: nothing to resume
    # A checkpoint of another configuration is refused, naming the file.
    with pytest.raises(RuntimeError):
        quadcert.gain_region(preset="eso-gains", threads=2, checkpoint_dir=str(ck), progress=stop)
    with pytest.raises(ValueError, match="gain-region.checkpoint"):
        quadcert.gain_region(preset="eso-gains", set={"max_depth": 20},
                             checkpoint_dir=str(ck))
    fresh_seen = []
    fresh = quadcert.gain_region(preset="eso-gains", threads=2, checkpoint_dir=str(ck),
                                 restart=True,
                                 progress=lambda stage, f: fresh_seen.append((stage, f)))
    assert_same(cli, fresh)
    # The resumed run went on from the checkpoint: it began with volume decided and had fewer
    # chunks to go than the run from the start (restart=True ignores the checkpoint).
    assert fresh_seen[0] == calls[0]
    assert seen[0][1] > 0.0 and len(seen) < len(fresh_seen), (seen[:3], len(fresh_seen))
    with pytest.raises(ValueError, match="checkpoint_interval_s = -1"):
        quadcert.gain_region(preset="eso-gains", checkpoint_dir=str(ck),
                             checkpoint_interval_s=-1)
