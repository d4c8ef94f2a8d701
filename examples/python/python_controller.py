#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The paper's ADRC written in plain Python as a quadcert controller, and what a Python
controller costs per sample.

  PYTHONPATH=build/python python3 examples/python/python_controller.py [--duration 2] [--repeat 3]

PaperAdrc re-implements, per attitude axis, the PD outer loop (24), the NLSEF (20) and the ESO
(16)-(17) (forward Euler, fal with alpha = 1/2 through sqrt) with Table 2's gains. The script
runs paper-sim with the built-in ADRC and with PaperAdrc (``quadcert.simulate(controller=...)``),
checks that the trajectories are equal to the last bit, and prints the best of --repeat wall
times of each and the Python controller's cost per sample (the difference over the samples).
python/tests/test_python_controller.py imports PaperAdrc from here."""
import argparse
import math
import time

import numpy as np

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



def best_time(repeat, **kwargs):
    best, sim = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        sim = quadcert.simulate(**kwargs)
        best = min(best, time.perf_counter() - t0)
    return best, sim


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=2.0)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    t_builtin, builtin = best_time(args.repeat, scenario="paper-sim", duration_s=args.duration)
    t_python, python = best_time(args.repeat, scenario="paper-sim", duration_s=args.duration,
                                 controller=PaperAdrc())
    samples = python.summary["samples"]
    same = all(np.array_equal(python.trajectory[n], builtin.trajectory[n], equal_nan=True)
               for n in builtin.columns)
    print(f"paper-sim over {args.duration:g} s ({samples} samples), best of {args.repeat}:")
    print(f"  built-in ADRC      {t_builtin * 1e3:8.2f} ms  ({t_builtin / samples * 1e6:.2f} us/sample)")
    print(f"  Python PaperAdrc   {t_python * 1e3:8.2f} ms  ({t_python / samples * 1e6:.2f} us/sample)")
    print(f"  the Python controller costs {(t_python - t_builtin) / samples * 1e6:.1f} us per sample")
    print(f"  trajectories equal to the last bit: {'yes' if same else 'NO'}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
