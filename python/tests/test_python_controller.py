# SPDX-License-Identifier: MIT
"""A controller written in Python (``controller=`` of simulate and closed-loop falsify): the
paper's ADRC re-implemented here in plain Python from the paper's equations gives the built-in
ADRC's trajectory bit for bit; bad keywords and results of the wrong shape raise ValueError
naming them; an exception of the controller reaches the caller."""
import math

import numpy as np
import pytest

import quadcert

# Table 2 (roll, pitch, yaw) and shared/paper-notes.md's defaults (the scenario paper-sim's).
TABLE2 = [
    dict(beta1=1400.0, beta2=29000.0, alpha1=15.0, kp=1.0, td=0.1),
    dict(beta1=1400.0, beta2=30000.0, alpha1=15.0, kp=1.0, td=0.1),
    dict(beta1=1300.0, beta2=5000.0, alpha1=3.0, kp=10.0, td=0.1),
]
B0 = 500.0
ESO_ALPHA, DELTA1 = 0.5, 0.01  # fal of (17)
SIGMA1, DELTA2 = 0.5, 0.01     # fal of (20)


def fal(e, alpha, delta):
    """Han's fal (the paper's Notations); alpha = 1/2 through sqrt, as the library evaluates it
    (sqrt is correctly rounded in C and in Python, so both give the same double)."""
    assert alpha == 0.5
    if abs(e) <= delta:
        return e / math.sqrt(delta)
    return math.sqrt(abs(e)) * (1.0 if e > 0.0 else (-1.0 if e < 0.0 else 0.0))


def wrap_to_pi(a):
    """(-pi, pi], as core/angles.h: IEEE remainder (math.remainder is C's remainder)."""
    if -math.pi < a <= math.pi:
        return a
    a = math.remainder(a, 2.0 * math.pi)
    if a <= -math.pi:
        a += 2.0 * math.pi
    return a


class PaperAdrc:
    """Per axis the PD outer loop (24), the NLSEF (20) and the ESO (16)-(17) by forward Euler,
    in the order of the paper-notes' sampled-data timing: the command from z[k], then z[k+1]."""

    def reset(self, sample_period_s):
        self.T = sample_period_s
        self.z = [[0.0, 0.0] for _ in range(3)]
        self.previous_target = [None] * 3

    def __call__(self, measurements):
        out = []
        for i, (target, angle, rate) in enumerate(measurements):
            g = TABLE2[i]
            error = target - angle
            prev = self.previous_target[i]
            increment = 0.0 if prev is None else target - prev
            if i == 2:  # yaw: wrapped
                error = wrap_to_pi(error)
                increment = wrap_to_pi(increment)
            self.previous_target[i] = target
            v = g["kp"] * (error + g["td"] * (increment / self.T - rate))  # (24)
            z1, z2 = self.z[i]
            u = (g["alpha1"] * fal(v - z1, SIGMA1, DELTA2) - z2) / B0  # (20)
            e1 = z1 - rate  # (16)-(17)
            dz1 = z2 - g["beta1"] * e1 + B0 * u
            dz2 = -g["beta2"] * fal(e1, ESO_ALPHA, DELTA1)
            self.z[i] = [z1 + self.T * dz1, z2 + self.T * dz2]
            out.append((u, v, z1, z2))
        return out


def test_python_adrc_equals_the_built_in_adrc_bit_for_bit():
    builtin = quadcert.simulate(scenario="paper-sim", duration_s=2.0)
    python = quadcert.simulate(scenario="paper-sim", duration_s=2.0, controller=PaperAdrc())
    assert python.summary["controller"] == "user"
    assert python.summary["user_controller"] == "python:PaperAdrc"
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
