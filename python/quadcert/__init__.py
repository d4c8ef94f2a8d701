# SPDX-License-Identifier: MIT
"""quadcert from Python: the analyses of the ``quadcert`` program, returning what it writes.

Every function takes keyword arguments only (the subcommand's options, named as in
``quadcert SUBCOMMAND --help`` with ``-`` written ``_``); an unknown keyword or a value of the
wrong type raises ValueError naming it, and bad input the library refuses raises ValueError with
the program's message. The GIL is released while the library computes; Ctrl-C raises
KeyboardInterrupt at the library's next safe point. ``progress=callable(stage, fraction)`` is
called as the computation advances (an exception it raises stops the computation).

- ``simulate(scenario="paper-sim", set={...}, duration_s=None, disturbance_file=None,
  controller=None)`` -> Simulation (``trajectory``: a numpy structured array whose fields are
  trajectory.csv's columns, unrounded; ``summary``: the dict of summary.json);
  ``simulate(..., compare=True)`` -> Comparison (``adrc``, ``pid``: Simulations; ``report``: the
  dict of compare.json)
- ``lyapunov_check(...)`` -> the dict of lyapunov.json
- ``estimator_bench(config=None, quick=False)`` -> the dict of estimators.json
- ``falsify(system=..., axis=..., objective=..., disturbance_class=..., set={...}, method=...,
  budget=..., seed=..., scenario=..., problem=FILE, out="out/falsify")`` -> the dict of
  falsify.json (``out`` only names the folder in its replay commands, nothing is written)
- ``reach(system="arch-quad", spec=None, delta=[...], step_s=..., max_pieces=..., simulations=...,
  seed=..., threads=..., out="out/reach")`` -> the dict of reach.json (its command line says
  --no-plots: the module renders none)
- ``gain_region(preset=NAME or config=FILE, set={...}, threads=0, recheck=False,
  out="out/gain-region", checkpoint_dir=None, checkpoint_interval_s=5, restart=False)`` -> the
  dict of region.json (of a --no-maps run; no MPI: use ``mpirun quadcert gain-region``)
- ``controller=`` (simulate, and falsify with system="closed-loop"): a controller written in
  Python in place of the scenario's attitude controller. Called once per sample with
  ``((target_rad, angle_rad, rate_rad_s) of roll, pitch, yaw)``; returns three torques [N.m]
  or three ``(torque_Nm, rate_ref_rad_s, z1, z2)`` (telemetry for the trajectory, not checked
  against the observer bounds; NaN when only torques are returned). ``controller.reset(sample_period_s)``, if it has one, is called
  before every simulation. The GIL is held while it runs (the library releases it between
  samples); falsify then runs its simulations one at a time (threads=1). A result of another
  shape raises ValueError; an exception it raises stops the run and is re-raised.
- ``data_dir()`` -> the data folder found at run time (QUADCERT_DATA_DIR, then share/quadcert
  near the module)
"""
from dataclasses import dataclass

import numpy as np

from . import _quadcert

__version__ = _quadcert.__version__
__all__ = ["Simulation", "Comparison", "simulate", "lyapunov_check", "estimator_bench", "falsify", "reach", "gain_region",
           "data_dir",
           "VERDICTS"]

# The verdict vocabulary of every JSON document (core/verdict.h).
VERDICTS = ("holds", "violated", "holds-approximately", "vacuous", "not-judged", "certified",
            "falsified", "undecided", "holds-on-samples")


@dataclass(frozen=True)
class Simulation:
    """One closed-loop run: ``trajectory[name]`` is a column of trajectory.csv (one entry per
    logged sample), ``summary`` equals summary.json (but ``command_line`` and ``plots``: the
    module renders no plots, so ``plots`` is absent)."""
    trajectory: np.ndarray
    summary: dict

    @property
    def columns(self):
        return self.trajectory.dtype.names

    @property
    def diverged(self):
        return bool(self.summary["diverged"])


@dataclass(frozen=True)
class Comparison:
    """``simulate(compare=True)`` (``quadcert simulate --compare``): the ADRC run and the PID
    baseline's run on the same scenario and disturbances (each as DIR/adrc and DIR/pid hold it),
    and ``report``, the dict of compare.json (both summaries and the comparison claim)."""
    adrc: Simulation
    pid: Simulation
    report: dict


def _simulation(names, rows, summary):
    trajectory = np.empty(rows.shape[0], dtype=[(n, np.float64) for n in names])
    for j, n in enumerate(names):
        trajectory[n] = rows[:, j]
    return Simulation(trajectory=trajectory, summary=summary)


def simulate(**kwargs):
    """Runs the closed-loop simulator (``quadcert simulate``): keywords scenario, set,
    duration_s, disturbance_file (--disturbance-file: a CSV of an added force/torque series),
    compare (--compare: returns a Comparison of ADRC and the PID baseline instead of a
    Simulation), controller (a Python attitude controller, see the module's doc; not with
    compare), progress."""
    r = _quadcert.simulate(kwargs)
    if len(r) == 3:
        return _simulation(*r)
    names, adrc_rows, adrc_summary, pid_rows, pid_summary, report = r
    return Comparison(adrc=_simulation(names, adrc_rows, adrc_summary),
                      pid=_simulation(names, pid_rows, pid_summary), report=report)


def lyapunov_check(**kwargs):
    """Checks Theorems 1 and 2 and the ESO condition (``quadcert lyapunov-check``): keywords
    scenario, set, samples, closed_loop_samples, seed, trajectory, horizon_s, sampler,
    box={NAME: (LO, HI)}, zeta0, accel_perturbation, ideal_attitude_tolerance, threads,
    worst_case, worst_case_method, worst_case_budget, invariant (False: --no-invariant),
    progress. Returns the dict of lyapunov.json."""
    return _quadcert.lyapunov_check(kwargs)


def estimator_bench(**kwargs):
    """The estimator benchmark (``quadcert estimator-bench``): keywords config, quick, progress.
    Returns the dict of estimators.json."""
    return _quadcert.estimator_bench(kwargs)


def falsify(**kwargs):
    """The worst-case search (``quadcert falsify``): keywords system, axis, objective,
    disturbance_class (--class), set, method, budget, seed, scenario, problem (--problem FILE),
    out (the folder the replay commands name; nothing is written), threads,
    stop_at_counterexample, controller (closed-loop only: a Python attitude controller, see the
    module's doc; the replay commands in falsify.json rerun the scenario's own controller),
    progress. Returns the dict of falsify.json."""
    return _quadcert.falsify(kwargs)


def reach(**kwargs):
    """Validated flowpipes of the ARCH-COMP quadrotor (``quadcert reach``): keywords system,
    spec, delta (a number or a list), step_s (--step), max_pieces, simulations, seed, threads,
    out (named by the command line reach.json records), progress. Returns the dict of
    reach.json."""
    return _quadcert.reach(kwargs)


def gain_region(**kwargs):
    """The gain-region certifier (``quadcert gain-region``): keywords preset or config, set,
    threads, recheck, out (named by the report's command lines), progress (stage: the
    condition; fraction: the volume decided), checkpoint_dir (None: no checkpoints; a folder:
    checkpoints as ``quadcert gain-region --out DIR`` keeps DIR/gain-region.checkpoint: resumed
    from, one of another configuration refused, written after a chunk at most every
    checkpoint_interval_s (default 5) and when the run stops, removed once it is complete),
    checkpoint_interval_s, restart (--restart: ignore the checkpoint). No MPI: a Python call runs
    in one process; use ``mpirun quadcert gain-region`` to share the boxes between ranks.
    Returns the dict of region.json of a --no-maps run."""
    return _quadcert.gain_region(kwargs)


def data_dir():
    """The data folder the library reads scenarios from ('' when none is found)."""
    return _quadcert.data_dir()
