#!/bin/sh
# SPDX-License-Identifier: MIT
# Builds the API reference (docs/Doxyfile) into a temporary folder and checks it:
#   test-api-docs.sh SOURCE_DIR
# the index and the page of qc::UserAttitudeController (with its step() and clone()) exist, and
# doxygen reported no warning about the headers of the user-controller extension point
# (control/user_attitude.h, control/axis_io.h, certify/performance.h). Other headers' markup
# warnings are listed, not failed on (README "API reference").
set -eu
src=$(cd "$1" && pwd)
work=$(mktemp -d /tmp/quadcert-api.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$src"
{ cat docs/Doxyfile; echo "OUTPUT_DIRECTORY = $work/api"; echo "WARN_LOGFILE = $work/warnings.log"; } |
  doxygen - > "$work/doxygen.log" 2>&1 || { cat "$work/doxygen.log"; exit 1; }
html="$work/api/html"
test -f "$html/index.html" || { echo "api: no index.html" >&2; exit 1; }
page="$html/classqc_1_1UserAttitudeController.html"
test -f "$page" || { echo "api: no page of qc::UserAttitudeController" >&2; exit 1; }
for member in step clone has_observer reset; do
  grep -q ">$member<" "$page" || { echo "api: qc::UserAttitudeController has no $member" >&2; exit 1; }
done
if grep -e 'user_attitude\.h' -e 'axis_io\.h' -e 'performance\.h' "$work/warnings.log"; then
  echo "api: doxygen warned about the extension point's headers (above)" >&2
  exit 1
fi
echo "api: $(ls "$html" | wc -l) pages, $(grep -c warning "$work/warnings.log" || true) warnings in other headers"
