#!/bin/sh
# SPDX-License-Identifier: MIT
# Installs what is missing, builds everything with warnings as errors, runs the whole test
# suite with ctest, then builds again with AddressSanitizer + UndefinedBehaviorSanitizer and
# runs the suite a second time, then fuzzes every reader of a user's input for a bounded time
# (scripts/fuzz.sh, libFuzzer with clang-14). Set QUADCERT_SKIP_SANITIZERS=1 to skip the second
# pass, QUADCERT_SKIP_FUZZ=1 to skip the fuzz stage (QUADCERT_FUZZ_SECONDS: seconds per harness).
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
jobs="$(nproc 2>/dev/null || echo 2)"

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DQUADCERT_WERROR=ON > /dev/null
cmake --build build -j "$jobs"
ctest --test-dir build -j "$jobs" --output-on-failure

if [ "${QUADCERT_SKIP_SANITIZERS:-0}" != "1" ]; then
  # -O1 keeps the sanitizer build and run short; benchmarks are not needed for the suite.
  cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DQUADCERT_WERROR=ON -DQUADCERT_SANITIZE=ON \
    -DQUADCERT_BUILD_BENCHMARKS=OFF > /dev/null
  cmake --build build-sanitize -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    LSAN_OPTIONS="suppressions=$(pwd)/scripts/lsan-suppressions.txt" \
    ctest --test-dir build-sanitize -j "$jobs" --output-on-failure
fi

if [ "${QUADCERT_SKIP_FUZZ:-0}" != "1" ]; then
  # Six harnesses, two at a time: 6 min 21 s from an empty build-fuzz on 2 cores (build 191 s)
  # (README, Fuzzing), within the 10 minutes this stage may take.
  ./scripts/fuzz.sh "${QUADCERT_FUZZ_SECONDS:-60}"
fi
echo "quadcert: all tests passed"
