#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The closed-loop falsification table of README "quadcert falsify" (issue 9), reported the way
# falsification tools are compared: for each method, the runs out of SEEDS seeds that falsify
# the spec within BUDGET simulations, and the median number of simulations to the first
# falsifying one (over the falsified runs).
#
# Problem: paper-sim for 20 s, an added earth-frame force on x, piecewise-constant with
# |F| <= 0.25 N on 8 pieces of 2.5 s; spec rms_position_error_after_10s_m <= 0.045 m.
# Why falsifiable: proofs/worst_case.md B gives the error system's worst case under
# |d| <= D as the constant d = ±D (X* = tan(D/m)/k = 0.0436 m for d = 0.25 N / 0.5 kg); the
# constant force F = -0.25 N on paper-sim gives rms 0.0519 m after 10 s (0.0070 m without it),
# so the spec is violated near the corner F = -D of the box and nowhere near its centre.
#
# Usage: scripts/falsify-table.sh [QUADCERT] [OUT] (defaults build/quadcert, out/falsify-table)
# Needs jq. Prints a Markdown table.
set -euo pipefail
QC=${1:-build/quadcert}
OUT=${2:-out/falsify-table}
SEEDS=${SEEDS:-10}
BUDGET=${BUDGET:-100}
METHODS=${METHODS:-"random isres crs2 direct-l mlsl"}
SPEC=${SPEC:-"rms_position_error_after_10s_m<=0.045"}
mkdir -p "$OUT"
echo "| method | falsified runs (of $SEEDS) | median simulations to falsify | budget |"
echo "|---|---|---|---|"
for m in $METHODS; do
  firsts=()
  for s in $(seq 1 "$SEEDS"); do
    dir="$OUT/$m-$s"
    rc=0
    "$QC" falsify --system closed-loop --objective spec --class piecewise-constant \
      --set bound=0.25 --set pieces=8 --set horizon_s=20 --set "spec=$SPEC" \
      --method "$m" --budget "$BUDGET" --seed "$s" --out "$dir" --no-plots >/dev/null || rc=$?
    if [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ]; then echo "falsify failed (exit $rc) in $dir" >&2; exit 3; fi
    # The first history point above 0 (history: [evaluations, best value] at improvements).
    first=$(jq '[.history[] | select(.[1] > 0) | .[0]] | first // empty' "$dir/falsify.json")
    if [ -n "$first" ]; then firsts+=("$first"); fi
  done
  n=${#firsts[@]}
  if [ "$n" -gt 0 ]; then
    median=$(printf '%s\n' "${firsts[@]}" | sort -n | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}')
  else
    median="-"
  fi
  echo "| $m | $n | $median | $BUDGET |"
done
