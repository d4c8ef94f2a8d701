#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Checks a modified roll ESO with quadcert and draws the roll rate against its reference.

  PYTHONPATH=build/python python3 examples/python/check_and_plot.py --out out/python-example

Runs the closed loop with the roll ESO's beta1 lowered (set), reads the summary's claims, and
writes OUT/roll_rate.png (matplotlib, Agg backend: no display needed)."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import quadcert  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="out/python-example")
    parser.add_argument("--beta1", type=float, default=1000.0)
    args = parser.parse_args()

    sim = quadcert.simulate(scenario="paper-sim", set={"attitude.roll.beta1": args.beta1},
                            duration_s=5.0)
    print(f"paper-sim, roll beta1 = {args.beta1:g}: "
          f"{'diverged' if sim.diverged else 'did not diverge'}")
    for claim in sim.summary["claims"]:
        print(f"  {claim['id']}: {claim['verdict']}")

    t = sim.trajectory
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t["t_s"], t["roll_rate_ref_rad_s"], label="reference")
    ax.plot(t["t_s"], t["roll_rate_rad_s"], label="roll rate")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("[rad/s]")
    ax.set_title(f"roll rate, beta1 = {args.beta1:g}")
    ax.legend()
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "roll_rate.png")
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
