#!/usr/bin/env bash
# The real cohort end to end: import uiprmd, events auto and process on a UI-PRMD folder (by
# default the shared subjects, ../shared/real_samples/ui_prmd), timed, then the tables of
# README "A real cohort" written to docs/real_cohort.md from the exports.
#   scripts/real_cohort.sh [UI-PRMD-DIR] [WORK-DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${1:-$here/../shared/real_samples/ui_prmd}"
work="${2:-$here/build/release/real_cohort}"
cli="$here/build/release/app/kinframe-cli"
[ -x "$cli" ] || bash "$here/scripts/build.sh" release
rm -rf "$work"
mkdir -p "$work"
start=$(date +%s.%N)
"$cli" import uiprmd "$dir" --out "$work/session" | tail -n 3
"$cli" events auto "$work/session" | tail -n 1
"$cli" process "$work/session" --out "$work/out" --quiet --no-cache --timing
end=$(date +%s.%N)
printf 'import + events auto + process: %.1f s\n' "$(echo "$end - $start" | bc -l)"
/usr/bin/python3 "$here/scripts/real_cohort_tables.py" "$work/out" "$here/docs/real_cohort.md"
echo "tables: $here/docs/real_cohort.md"
