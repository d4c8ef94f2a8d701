# SPDX-License-Identifier: MIT
"""A controller written in Python (``controller=`` of simulate and closed-loop falsify): the
paper's ADRC re-implemented in plain Python from the paper's equations (PaperAdrc of
examples/python/python_controller.py) gives the built-in ADRC's trajectory bit for bit; bad
keywords and results of the wrong shape raise ValueError
naming them; an exception of the controller reaches the caller."""
import os
import sys

import numpy as np
import pytest

import quadcert

# The paper's ADRC in plain Python (examples/python/python_controller.py, the example script).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples",
                                "python"))
from python_controller import TABLE2, PaperAdrc  # noqa: E402


def test_python_adrc_equals_the_built_in_adrc_bit_for_bit():
    builtin = quadcert.simulate(scenario="paper-sim", duration_s=2.0)
    python = quadcert.simulate(scenario="paper-sim", duration_s=2.0, controller=PaperAdrc())
    assert python.summary["controller"] == "user"
    assert python.summary["user_controller"] == "python:PaperAdrc"
    assert python.summary["command_line"] == \
        "quadcert.simulate(scenario=paper-sim, controller=python:PaperAdrc)"
    assert builtin.trajectory.shape == python.trajectory.shape == (200,)
    for name in builtin.columns:
        np.testing.assert_array_equal(python.trajectory[name], builtin.trajectory[name], err_msg=name)
    # summary.json: every key equal but the measured time and what names the controller.
    differ = {"wall_time_s", "controller", "user_controller", "scenario_toml", "command_line"}
    assert set(python.summary) - differ == set(builtin.summary) - {"wall_time_s"} - differ
    for key in set(builtin.summary) - differ:
        assert python.summary[key] == builtin.summary[key], key


def test_a_changed_gain_changes_the_trajectory():
    # The comparison above can fail: the same controller with roll alpha1 = 16 differs.
    class Changed(PaperAdrc):
        def __call__(self, m):
            TABLE2[0]["alpha1"] = 16.0
            try:
                return super().__call__(m)
            finally:
                TABLE2[0]["alpha1"] = 15.0

    builtin = quadcert.simulate(scenario="paper-sim", duration_s=0.5)
    changed = quadcert.simulate(scenario="paper-sim", duration_s=0.5, controller=Changed())
    assert not np.array_equal(changed.trajectory["roll_torque_cmd_Nm"],
                              builtin.trajectory["roll_torque_cmd_Nm"])


def test_torques_alone_are_accepted_and_their_telemetry_is_nan():
    sim = quadcert.simulate(scenario="paper-sim", duration_s=0.1,
                            controller=lambda m: [-0.01 * rate for (_, _, rate) in m])
    assert sim.summary["user_controller"] == "python:<lambda>"
    assert np.all(np.isnan(sim.trajectory["roll_z1"]))
    assert np.all(np.isnan(sim.trajectory["yaw_rate_ref_rad_s"]))
    # The torque is the callable's: -0.01 times the measured rate it was given.
    assert np.array_equal(sim.trajectory["roll_torque_cmd_Nm"],
                          -0.01 * sim.trajectory["roll_rate_meas_rad_s"])


@pytest.mark.parametrize("result", [
    [0.0, 0.0],                 # two axes
    [0.0, 0.0, "x"],            # not a number
    [(0.0, 0.0, 0.0), 0.0, 0.0],  # 3 entries instead of 4
    None,
    0.0,
])
def test_a_result_of_the_wrong_shape_raises_value_error(result):
    with pytest.raises(ValueError, match="controller: returned"):
        quadcert.simulate(scenario="paper-sim", duration_s=0.1, controller=lambda m: result)


def test_an_exception_of_the_controller_reaches_the_caller():
    def broken(m):
        raise ZeroDivisionError("from the controller")

    with pytest.raises(ZeroDivisionError, match="from the controller"):
        quadcert.simulate(scenario="paper-sim", duration_s=0.1, controller=broken)
    with pytest.raises(ZeroDivisionError, match="from the controller"):
        quadcert.falsify(system="closed-loop", objective="spec", disturbance_class="piecewise-constant",
                         set={"horizon_s": 0.2, "pieces": 1}, method="random", budget=2,
                         controller=broken)


def test_bad_keywords_raise_value_error_naming_the_key():
    with pytest.raises(ValueError, match="'controler'"):
        quadcert.simulate(controler=PaperAdrc())
    with pytest.raises(ValueError, match="controller = 3"):
        quadcert.simulate(controller=3)
    with pytest.raises(ValueError, match="controller.reset"):
        class NotAMethod:
            reset = 1

            def __call__(self, m):
                return [0.0, 0.0, 0.0]
        quadcert.simulate(controller=NotAMethod())
    with pytest.raises(ValueError, match="controller: only for system"):
        quadcert.falsify(system="error-system", axis="x", objective="peak-position-error",
                         disturbance_class="piecewise-constant", budget=2, controller=PaperAdrc())


def test_closed_loop_falsify_with_the_python_adrc_equals_the_built_in_search():
    kwargs = dict(system="closed-loop", objective="spec", disturbance_class="piecewise-constant",
                  set={"horizon_s": 0.5, "pieces": 2, "bound": 0.5, "channels": "torque.roll",
                       "spec": "max_tilt_deg<=1"},
                  method="random", budget=4, seed=3)
    builtin = quadcert.falsify(**kwargs)
    python = quadcert.falsify(controller=PaperAdrc(), **kwargs)
    assert python["best_value"] == builtin["best_value"]
    assert python["best_parameters"] == builtin["best_parameters"]
    assert python["history"] == builtin["history"]
    assert python["verdict"] == builtin["verdict"]
