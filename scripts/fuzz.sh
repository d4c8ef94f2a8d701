#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer harnesses of the input readers (fuzz/, QUADCERT_FUZZ=ON, clang-14 with
# ASan + UBSan) in build-fuzz/ and runs each for SECONDS (default 60) on a temporary corpus
# seeded with the committed inputs (fuzz/seed-corpora.sh). Prints libFuzzer's final stats
# (executions, corpus) per harness and exits 1 on any finding (crash, hang, sanitizer report,
# an exception other than the documented InvalidInput), with the inputs left in the work folder
# it names. Usage: scripts/fuzz.sh [SECONDS]
#   QUADCERT_FUZZ_JOBS=N   harnesses run at once (default: the number of cores)
#   QUADCERT_FUZZ_KEEP=1   keep the work folder (corpora, logs) even when nothing was found
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
case "$seconds" in '' | *[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number" >&2; exit 2 ;; esac
jobs="${QUADCERT_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}"
build="build-fuzz"
readers="scenario gain_region_config falsify_problem estimator_bench_config disturbance_csv checkpoint reach_spec"

start=$(date +%s)
launcher=""
if command -v ccache > /dev/null; then launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"; fi
# -O1 with line tables: fast enough to fuzz, symbolized reports, a short build.
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DQUADCERT_FUZZ=ON \
  -DQUADCERT_BUILD_TESTS=OFF -DQUADCERT_BUILD_BENCHMARKS=OFF $launcher > /dev/null
cmake --build "$build" -j "$jobs" --target fuzz_all
built=$(date +%s)
echo "fuzz: harnesses built in $((built - start)) s"

work="$(mktemp -d "${TMPDIR:-/tmp}/quadcert-fuzz.XXXXXX")"
./fuzz/seed-corpora.sh "$work/corpus" > /dev/null
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$(pwd)/scripts/lsan-suppressions.txt}"

max_len() {
  case "$1" in
    checkpoint) echo 16384 ;;  # the seed checkpoints are up to about 10 kB
    disturbance_csv) echo 4096 ;;
    *) echo 8192 ;;  # TOML: scenarios/paper-sim.toml, the largest seed, is about 7 kB
  esac
}

run_one() {
  local r="$1" dict=()
  mkdir -p "$work/findings/$r"
  [ -f "fuzz/$r.dict" ] && dict=("-dict=fuzz/$r.dict")
  # -timeout: an input that takes 10 s is a hang; -rss_limit_mb: one that needs 2 GB a finding.
  # -seed: the same mutations on every run (QUADCERT_FUZZ_SEED=0 lets libFuzzer pick), so that a
  # CI run repeats what was run here; a longer local run explores with other seeds.
  "$build/fuzz/fuzz_$r" "$work/corpus/$r" "${dict[@]}" -seed="${QUADCERT_FUZZ_SEED:-1}" \
    -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len="$(max_len "$r")" -print_final_stats=1 \
    -artifact_prefix="$work/findings/$r/" > "$work/$r.log" 2>&1
}

declare -A status
pids=()
names=()
for r in $readers; do
  run_one "$r" &
  pids+=($!)
  names+=("$r")
  if [ "${#pids[@]}" -ge "$jobs" ]; then
    wait "${pids[0]}" && status[${names[0]}]=0 || status[${names[0]}]=$?
    pids=("${pids[@]:1}")
    names=("${names[@]:1}")
  fi
done
for i in "${!pids[@]}"; do
  wait "${pids[$i]}" && status[${names[$i]}]=0 || status[${names[$i]}]=$?
done

failed=0
printf '%-24s %12s %10s %8s  %s\n' harness executions exec/s corpus result
for r in $readers; do
  log="$work/$r.log"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  corpus=$(find "$work/corpus/$r" -type f | wc -l)
  found=$(find "$work/findings/$r" -type f | wc -l)
  result=ok
  if [ "${status[$r]}" != 0 ] || [ "$found" != 0 ]; then
    result="FINDING (exit ${status[$r]}, $found input(s) in $work/findings/$r, log $log)"
    failed=1
  fi
  printf '%-24s %12s %10s %8s  %s\n' "$r" "${execs:-?}" "${rate:-?}" "$corpus" "$result"
done
echo "fuzz: ${seconds} s per harness, $jobs at once; $(($(date +%s) - start)) s in all (build included)"
if [ "$failed" != 0 ]; then
  for r in $readers; do
    [ "${status[$r]}" = 0 ] || grep -m1 -B2 -A25 -E 'ERROR|runtime error|quadcert fuzz finding|deadly|timeout' "$work/$r.log" || true
  done
  echo "fuzz: FINDINGS: inputs and logs kept in $work"
  exit 1
fi
if [ "${QUADCERT_FUZZ_KEEP:-0}" = 1 ]; then echo "fuzz: corpora and logs in $work"; else rm -rf "$work"; fi
echo "fuzz: no finding"
