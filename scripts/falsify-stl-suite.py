#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The STL requirements suite of `quadcert falsify` on the paper's loop (issue 19).

Runs every requirement of REQUIREMENTS with every method of METHODS over SEEDS seeds
(deterministic methods once), with --stop-at-counterexample so that a run's evaluations are the
simulations it needed to falsify, and writes reports/falsify/stl-suite.json (every run, with
its rerun command) and reports/falsify/stl-suite.md (the tables).

    scripts/falsify-stl-suite.py [--quadcert build/quadcert] [--threads 2] [--seeds 10]
                                 [--out reports/falsify]
"""
import argparse
import json
import os
import shlex
import statistics
import subprocess
import sys
import tempfile
import time

BASE = ["--system", "closed-loop", "--objective", "spec", "--class", "piecewise-constant"]
HORIZON = ["--set", "horizon_s=10.01"]  # the 10 s formulas need samples up to t = 10 s

# name, formula, extra arguments (channels, class bounds), why falsifiable / believed to hold
REQUIREMENTS = [
    ("settle-band", "G[8,10] (position_error_m <= 0.03)",
     HORIZON + ["--set", "channels=force.x", "--set", "bound=0.05", "--set", "pieces=5"],
     "falsifiable, by the corner: the nominal error on [8, 10] s is 0.029 m (the slow "
     "convergence of the position law); any push along x late enough adds to it. The easy "
     "baseline of the suite."),
    ("release-recovery", "G[4,10] (abs(ext_fy_N) <= 0.001 -> abs(y_err_m) <= 0.03)",
     HORIZON + ["--set", "channels=force.y", "--set", "bound=1", "--set", "pieces=5"],
     "falsifiable only by an interior disturbance: whenever the y force is (almost) off the "
     "y error must be within 3 cm. Every vertex of the box (|d| = 1 N on every piece) "
     "satisfies it vacuously; a counterexample pushes on one piece and releases to |d| <= "
     "0.001 N (0.1 % of the bound) on a later one while the error is still large."),
    ("joint-xy", "G[8,10] (abs(x_err_m) <= 0.03 or abs(y_err_m) <= 0.006)",
     HORIZON + ["--set", "channels=force.x,force.y", "--set", "bound=0.05", "--set",
                "pieces=5"],
     "falsifiable only by two channels acting together: the x error must exceed 3 cm AND the "
     "y error 6 mm at the same instant of [8, 10] s; neither force alone does it."),
    ("torque-pulse", "G[3,10] (abs(ext_roll_torque_Nm) <= 0.0002 -> tilt_deg <= 2)",
     HORIZON + ["--set", "channels=torque.roll", "--set", "bound=0.2", "--set", "pieces=10"],
     "a torque pulse timed against the ESO's transient: once the roll torque is off (|tau| <= "
     "0.2 mN m, 0.1 % of the bound), the tilt must be within 2 deg (nominal after 3 s: about 1.2 deg). Needs a "
     "pulse followed by a release: time-structured and interior."),
    ("tilt-bound", "G[0,10] (tilt_deg <= 30)",
     HORIZON + ["--set", "channels=force.x,force.y", "--set", "bound=0.2", "--set", "pieces=5"],
     "believed to hold: the nominal peak tilt is 17 deg (the take-off transient) and forces of "
     "0.2 N (0.4 m/s^2 on 0.5 kg) tilt the thrust by a few degrees."),
    ("rotor-headroom", "G[0,10] (rotor_speed_max_rad_s <= 1900)",
     HORIZON + ["--set", "channels=force.z", "--set", "bound=0.5", "--set", "pieces=5"],
     "believed to hold: hover needs about 1011 rad/s per rotor; 0.5 N of vertical force "
     "changes the thrust of 4.9 N by 10 %, far from the 2000 rad/s limit."),
    ("windy-circle (user file)", "G[4,10] (horizontal_error_m <= 0.09)",
     ["--problem", "reports/falsify/windy-circle-problem.toml"],
     "a user-style scenario file (reports/falsify/windy-circle.toml) with a [requirement] "
     "table: a 1 s gust of at most 0.3 N per axis starting anywhere in [0, 9] s; only a gust "
     "arriving inside [4, 10] s and in the direction that adds to the transient's error "
     "violates it (time-structured)."),
]

# method, budget, deterministic (one run stands for every seed)
METHODS = [
    ("random", 1000, False),
    ("cmaes", 150, False),
    ("isres", 150, False),
    ("direct-l", 150, True),
    ("multistart", 150, False),
]


def run_one(quadcert, args, out, threads):
    cmd = [quadcert, "falsify"] + args + ["--threads", str(threads), "--stop-at-counterexample",
                                         "--no-plots", "--out", out]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in (0, 1):
        sys.exit("failed (exit %d): %s\n%s" % (p.returncode, shlex.join(cmd), p.stderr))
    with open(os.path.join(out, "falsify.json")) as f:
        j = json.load(f)
    return j


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quadcert", default="build/quadcert")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--out", default="reports/falsify")
    a = ap.parse_args()
    t0 = time.time()
    results = []
    sims_total = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, formula, extra, why in REQUIREMENTS:
            req = {"name": name, "formula": formula, "why": why, "methods": []}
            for method, budget, deterministic in METHODS:
                seeds = [1] if deterministic else list(range(1, a.seeds + 1))
                runs = []
                for seed in seeds:
                    args = list(BASE) + list(extra)
                    if "--problem" in extra:
                        args = list(extra)
                    else:
                        args += ["--set", "spec=" + formula]
                    args += ["--method", method, "--budget", str(budget), "--seed", str(seed)]
                    out = os.path.join(tmp, "run")
                    j = run_one(a.quadcert, args, out, a.threads)
                    sims_total += j["evaluations"]
                    falsified = j["verdict"]["word"] == "counterexample"
                    # The simulations up to the first value above 0 (= the run's count when
                    # the method stopped there; multistart runs to the end of its budget).
                    to_falsify = next((h[0] for h in j["history"] if h[1] > 0.0), None)
                    rerun = "quadcert falsify " + shlex.join(args) + \
                        " --stop-at-counterexample --out out/" + name.split()[0] + "-" + \
                        method + "-" + str(seed)
                    runs.append({
                        "seed": seed,
                        "falsified": falsified,
                        "evaluations": j["evaluations"],
                        "sims_to_falsify": to_falsify,
                        "robustness": -j["best_value"],
                        "rerun": rerun,
                    })
                    print("%-24s %-10s seed %2d: %s %4d sims (%4d run), robustness %.6g" %
                          (name, method, seed, "falsified after" if falsified else
                           "none found in  ", to_falsify or j["evaluations"], j["evaluations"],
                           -j["best_value"]), flush=True)
                fals = [r for r in runs if r["falsified"]]
                entry = {
                    "method": method,
                    "budget": budget,
                    "deterministic": deterministic,
                    "runs": runs,
                    "falsified": len(fals),
                    "of": len(runs),
                    "median_sims_to_falsify":
                        statistics.median([r["sims_to_falsify"] for r in fals]) if fals else None,
                    "best_robustness": min(r["robustness"] for r in runs),
                }
                req["methods"].append(entry)
            results.append(req)
    wall = time.time() - t0
    with open(os.path.join(a.out, "stl-suite.json"), "w") as f:
        json.dump({"command": "scripts/falsify-stl-suite.py --threads %d --seeds %d" %
                   (a.threads, a.seeds), "seeds": a.seeds, "wall_time_s": round(wall, 1),
                   "simulations": sims_total, "requirements": results}, f, indent=1)
        f.write("\n")
    write_markdown(os.path.join(a.out, "stl-suite.md"), results, a, wall, sims_total)
    print("wrote %s/stl-suite.json and stl-suite.md (%d simulations, %.0f s)" %
          (a.out, sims_total, wall))


def fmt_median(m):
    return "-" if m is None else ("%g" % m)


def write_markdown(path, results, a, wall, sims):
    L = []
    L.append("# falsify STL requirements suite (paper-sim and a user-style scenario)\n")
    L.append("Generated by `scripts/falsify-stl-suite.py --threads %d --seeds %d` "
             "(%d closed-loop simulations, %.0f s wall time). Each run uses "
             "`--stop-at-counterexample`, so its simulation count is the number needed to "
             "falsify. Robustness is the STL space robustness at t = 0 (negative: violated); "
             "\"best robustness\" is the lowest over the runs. Deterministic methods "
             "(direct-l) count as one run. Budgets: %s.\n" %
             (a.threads, a.seeds, sims, wall,
              ", ".join("%s %d" % (m, b) for m, b, _ in METHODS)))
    for req in results:
        L.append("## %s\n" % req["name"])
        L.append("`%s`\n" % req["formula"])
        L.append(req["why"] + "\n")
        L.append("| method | falsified | median sims to falsify | best robustness |")
        L.append("|---|---|---|---|")
        for m in req["methods"]:
            L.append("| %s%s | %d/%d | %s | %.6g |" %
                     (m["method"], " (deterministic)" if m["deterministic"] else "",
                      m["falsified"], m["of"], fmt_median(m["median_sims_to_falsify"]),
                      m["best_robustness"]))
        L.append("")
        # Target check: the best method (most falsified, then fewest sims) against random.
        ms = [m for m in req["methods"] if m["method"] != "random"]
        best = max(ms, key=lambda m: (m["falsified"] / m["of"],
                                      -(m["median_sims_to_falsify"] or 1e18)))
        rnd = next(m for m in req["methods"] if m["method"] == "random")
        if best["falsified"] == 0 and rnd["falsified"] == 0:
            L.append("No method found a counterexample: the requirement is believed to hold "
                     "(a search proves nothing).\n")
        else:
            rm = rnd["median_sims_to_falsify"]
            ratio = ("random falsified %d/%d with median %s" %
                     (rnd["falsified"], rnd["of"], fmt_median(rm)))
            if rm is not None and best["median_sims_to_falsify"]:
                ratio += ", %.1fx the best method's" % (rm / best["median_sims_to_falsify"])
            elif rm is None:
                ratio += " (none within its budget of %d)" % rnd["budget"]
            ok10 = best["falsified"] == best["of"]
            ok50 = best["median_sims_to_falsify"] is not None and \
                best["median_sims_to_falsify"] <= 50
            okx = rm is None or (best["median_sims_to_falsify"] and
                                 rm >= 10 * best["median_sims_to_falsify"])
            L.append("Best method: **%s**, %d/%d, median %s; %s. Targets (10/10, median <= 50, "
                     ">= 10x fewer than random): %s, %s, %s.\n" %
                     (best["method"], best["falsified"], best["of"],
                      fmt_median(best["median_sims_to_falsify"]), ratio,
                      "met" if ok10 else "NOT met", "met" if ok50 else "NOT met",
                      "met" if okx else "NOT met"))
        for m in req["methods"]:
            first = next((r for r in m["runs"] if r["falsified"]), None)
            if first is not None:
                L.append("- replay (%s, seed %d): `%s`" % (m["method"], first["seed"],
                                                          first["rerun"]))
        if any(m["falsified"] for m in req["methods"]):
            L.append("\nThe replay writes OUT/scenario.toml and OUT/disturbance.csv; "
                 "`quadcert simulate --scenario OUT/scenario.toml --disturbance-file "
                 "OUT/disturbance.csv` re-simulates the counterexample bit for bit.\n")
        else:
            L.append("")
    with open(path, "w") as f:
        f.write("\n".join(L))


if __name__ == "__main__":
    main()
