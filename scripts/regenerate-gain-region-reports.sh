#!/bin/sh
# SPDX-License-Identifier: MIT
# Regenerates reports/gain-region/ (the presets' reports and the Findings runs of proofs/errata.md)
# with the quadcert built in ./build. Usage: scripts/regenerate-gain-region-reports.sh [BUILD_DIR]
# Exit status 1 of quadcert (the paper's point is falsified under a condition) is a finding, not
# a failure; 2 or 3 stop the script.
set -eu
build=${1:-build}
out=reports/gain-region
run() {
  dir=$1
  shift
  set +e
  "$build/quadcert" gain-region "$@" --recheck --out "$out/$dir" > "$out/$dir.txt.tmp"
  code=$?
  set -e
  if [ "$code" -ge 2 ]; then
    cat "$out/$dir.txt.tmp" >&2
    exit "$code"
  fi
  mv "$out/$dir.txt.tmp" "$out/$dir.txt"
}
run eso-gains-1ms --preset eso-gains
run eso-gains-2ms --preset eso-gains --set values.scenario.sample_period_s=0.002
run eso-delta-T --preset eso-delta-T
run eso-roa-1ms --preset eso-roa
run eso-roa-2ms --preset eso-roa --set values.scenario.sample_period_s=0.002 --set resolution=64
run alpha1-m1 --preset alpha1-m1
run position-gains --preset position-gains
for axis in roll pitch yaw; do
  run eso-delta1-2ms-$axis --config $out/configs/eso-delta1-2ms-$axis.toml
done
run performance-x-kl --config $out/configs/performance-x-kl.toml
run v1-ultimate-bound --preset v1-ultimate-bound
for axis in x y z; do
  run v1-table1-$axis --config $out/configs/v1-table1-$axis.toml
done
for d in 0.1 0.5 0.8; do
  run v1-table1-x-D$d --config $out/configs/v1-table1-x.toml --set values.v1_decrease.d_bound_m_s2=$d
done
