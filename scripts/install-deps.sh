#!/bin/sh
# SPDX-License-Identifier: MIT
# Installs the Debian 12 packages quadcert needs, if any is missing. Run as root (or with sudo).
# fonts-dejavu-core: a font for gnuplot's pngcairo terminal (a minimal image may have none).
# chromium: the headless browser the gain-region report test opens index.html in (optional: the
# test is skipped without it).
# libopenmpi-dev, openmpi-bin: MPI for `mpirun -n K quadcert gain-region` and its test (optional
# in CMake: a build without them runs gain-region in one process).
# liblapack-dev, libblas-dev: Ipopt's pkg-config file links -llapack -lblas, but
# coinor-libipopt-dev does not depend on their development packages.
# clang-14, libclang-rt-14-dev: the fuzz stage (scripts/fuzz.sh): libFuzzer and the sanitizer
# runtimes of clang are in libclang-rt-14-dev, which clang-14 only recommends.
# pybind11-dev, python3-dev, python3-numpy: the Python module quadcert (python/, pybind11 and
# the headers of Python and NumPy); python3-pytest runs its tests from ctest (python.pytest);
# python3-matplotlib draws the figure of examples/python/check_and_plot.py (python.example_*).
# doxygen: the API reference from the headers' comments (docs/Doxyfile, ctest docs.api_reference_builds).
set -eu
PACKAGES="build-essential cmake ninja-build pkg-config libeigen3-dev libboost-dev \
libnlopt-cxx-dev coinor-libipopt-dev liblapack-dev libblas-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev \
libtomlplusplus-dev nlohmann-json3-dev libginac-dev libmpfi-dev gnuplot-nox fonts-dejavu-core chromium \
libopenmpi-dev openmpi-bin clang-14 libclang-rt-14-dev \
pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib doxygen"
missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "quadcert: installing:$missing"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi
