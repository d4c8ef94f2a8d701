#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Copies the committed inputs of each reader into DIR/<reader>/, the seed corpora of the
# harnesses (scripts/fuzz.sh): the scenarios, the gain-region configs (reports/ and the
# presets' texts in fuzz/seeds/), the estimator-bench config, the hand-written falsify problems,
# disturbance CSVs and small checkpoints of fuzz/seeds/, the reach specifications of scenarios/reach/, and every regression input of
# tests/data/fuzz-regressions/<reader>/. With QUADCERT_BIN (default build/quadcert, when it
# exists) it adds checkpoints of short gain-region runs stopped by SIGINT (README: long runs).
# Usage: fuzz/seed-corpora.sh DIR
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: fuzz/seed-corpora.sh DIR}"
readers="scenario gain_region_config falsify_problem estimator_bench_config disturbance_csv checkpoint reach_spec"
for r in $readers; do mkdir -p "$out/$r"; done
copy() {  # copy READER FILE...
  local r="$1"
  shift
  for f in "$@"; do [ -f "$f" ] && cp "$f" "$out/$r/$(echo "$f" | tr '/' '_')"; done
  return 0
}
shopt -s nullglob
copy scenario scenarios/*.toml
copy gain_region_config reports/gain-region/configs/*.toml
copy estimator_bench_config reports/estimator-bench/default-config.toml
copy reach_spec scenarios/reach/*.toml
for r in $readers; do
  copy "$r" fuzz/seeds/"$r"/* tests/data/fuzz-regressions/"$r"/*
done

bin="${QUADCERT_BIN:-build/quadcert}"
if [ -x "$bin" ]; then
  # Stopped after these delays (s) the run leaves checkpoints of a few hundred bytes to tens of
  # kB; the harness knows the two configurations (fuzz/checkpoint_fuzz.cc).
  tmp="$(mktemp -d)"
  for delay in 0.05 0.1 0.2; do
    for run in "eso-gains --set resolution=4096 --set max_depth=30" "v1-ultimate-bound"; do
      dir="$tmp/run"
      rm -rf "$dir"
      # shellcheck disable=SC2086
      timeout -s INT "$delay" "$bin" gain-region --preset $run --checkpoint-interval-s 0 \
        --threads 1 --no-maps --out "$dir" > /dev/null 2>&1 || true
      ck="$dir/gain-region.checkpoint"
      if [ -f "$ck" ] && [ "$(stat -c %s "$ck")" -le 16384 ]; then
        cp "$ck" "$out/checkpoint/run-${run%% *}-$delay.checkpoint"
      fi
    done
  done
  rm -rf "$tmp"
fi
for r in $readers; do echo "$r: $(find "$out/$r" -type f | wc -l) seeds"; done
