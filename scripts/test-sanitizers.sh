#!/usr/bin/env bash
# Builds the asan preset (address + undefined-behaviour sanitizers, without the GUI) and runs
# the core, integration and cli tests under it. Leak reports of system libraries may be
# suppressed in tests/sanitizers/lsan.supp; nothing of KinFrame's is.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/build.sh" asan
cd "$here/build/asan"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$here/tests/sanitizers/lsan.supp"
ctest --output-on-failure -j "$(nproc)" -L 'core|integration|cli' "$@"
