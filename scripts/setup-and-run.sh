#!/bin/sh
# SPDX-License-Identifier: MIT
# Installs what is missing, builds quadcert, and runs the main job on the built-in default: the
# paper's section 5.1 simulation with the Table 1 and Table 2 gains.
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build --target quadcert
./build/quadcert simulate --out out/simulate || status=$?
echo "quadcert: results of the paper-sim run are in $(pwd)/out/simulate"
exit "${status:-0}"
