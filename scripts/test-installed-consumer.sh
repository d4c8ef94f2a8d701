#!/bin/sh
# SPDX-License-Identifier: MIT
# Builds examples/consumer against the INSTALLED quadcert, not the build tree:
#   test-installed-consumer.sh BUILD_DIR SOURCE_DIR [CXX]
# 1. cmake --install BUILD_DIR into a temporary prefix;
# 2. copies examples/consumer alone into a clean folder and configures it with only that prefix
#    (CMAKE_PREFIX_PATH), builds it and fails if its build files name the source or build tree;
# 3. installs check_gains into the prefix and runs it from an empty folder with
#    QUADCERT_DATA_DIR unset (the data folder is found next to the program, PREFIX/share/quadcert):
#    gains that meet beta2 > 3/4 beta1^2 on every axis must pass (exit 0), Table 2's gains, which
#    do not, must not (exit 1), an unknown scenario is bad input (exit 2) naming the installed
#    data folder; ladrc_circle (a user's own attitude controller) runs simulate, falsify and
#    gain-region's performance condition with it; then the installed quadcert program runs a
#    short simulation.
set -eu
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
cxx=${3:-c++}
work=$(mktemp -d /tmp/quadcert-consumer.XXXXXX)
trap 'rm -rf "$work"' EXIT
unset QUADCERT_DATA_DIR
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
test -f "$prefix/lib/cmake/quadcert/quadcertConfig.cmake"
test -f "$prefix/include/quadcert/sim/closed_loop.h"
test -f "$prefix/share/quadcert/scenarios/paper-sim.toml"
test -x "$prefix/bin/quadcert"
cp -r "$src/examples/consumer" "$work/consumer-src"
cmake -S "$work/consumer-src" -B "$work/consumer-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer-build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
if grep -q -e "$src/" -e "$build/" "$work/consumer-build/build.ninja"; then
  echo "consumer: its build files name the source or build tree of quadcert:" >&2
  grep -o -e "$src/[^ ]*" -e "$build/[^ ]*" "$work/consumer-build/build.ninja" | sort -u >&2
  exit 1
fi
cmake --install "$work/consumer-build" --prefix "$prefix" > /dev/null
mkdir "$work/empty"
cd "$work/empty"
# Modified gains that meet beta2 > 3/4 beta1^2 on every axis (3/4 100^2 = 7500 < 29000, 30000).
"$prefix/bin/check_gains" paper-sim attitude.roll.beta1=100 attitude.pitch.beta1=100 \
  attitude.yaw.beta1=100 attitude.yaw.beta2=29000
# The paper's Table 2 gains do not (3/4 1400^2 = 1470000 > 29000): exit 1.
status=0
"$prefix/bin/check_gains" paper-sim || status=$?
if [ "$status" != 1 ]; then
  echo "consumer: Table 2's gains break beta2 > 3/4 beta1^2 and should exit 1, exited $status" >&2
  exit 1
fi
status=0
"$prefix/bin/check_gains" no-such-scenario 2> "$work/unknown.err" || status=$?
if [ "$status" != 2 ] || ! grep -q "$prefix/share/quadcert/scenarios/no-such-scenario.toml" \
    "$work/unknown.err"; then
  echo "consumer: an unknown scenario should exit 2 naming the installed data folder:" >&2
  cat "$work/unknown.err" >&2
  exit 1
fi
# The user's own controller (linear_adrc.h): its paper-sim run does not diverge (exit 0), and
# the three analyses report it by name.
"$prefix/bin/ladrc_circle" paper-sim > "$work/ladrc.log" || { cat "$work/ladrc.log"; exit 1; }
for line in "linear-adrc  diverged no" "falsify max_tilt_deg<=1:" "performance rms_position_error_after_10s_m"; do
  grep -q -F -e "$line" "$work/ladrc.log" || {
    echo "consumer: ladrc_circle's output lacks '$line':" >&2; cat "$work/ladrc.log" >&2; exit 1; }
done
"$prefix/bin/quadcert" simulate --scenario paper-sim --duration 0.5 --no-plots --out "$work/sim" \
  > "$work/sim.log"
echo "consumer: the installed package works ($prefix)"
