#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (windows under xvfb-run).
# Ends with ctest's summary line; exits non-zero when a test fails.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${KINFRAME_PRESET:-release}"
bash "$here/scripts/build.sh" "$preset"
cd "$here/build/$preset"
# A test that fails is run once more (ctest --repeat until-pass:2) and counts as failed only if it
# fails again: the X server of xvfb-run has refused a connection once in a few thousand test
# runs here ("could not connect to display"); a deterministic failure still fails.
xvfb-run -a -s "-screen 0 1920x1200x24 -nolisten tcp" \
  ctest --output-on-failure -j "$(nproc)" --repeat until-pass:2 "$@"
