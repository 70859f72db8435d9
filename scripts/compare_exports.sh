#!/usr/bin/env bash
# Exports before and after a change, byte for byte: the demo session, KERAAL ELK and the shared
# UI-PRMD subjects, each processed without a cache.
#   scripts/compare_exports.sh record DIR [CLI]   # make the sessions (once) and record the exports
#   scripts/compare_exports.sh check DIR [CLI]    # process the same sessions again and compare
# CLI defaults to this tree's release build; record with an older build (a worktree of the
# commit before the change) to compare the change against it. Exit 1 when any file differs.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="${1:?record or check}"
dir="${2:?a folder for the sessions and exports}"
cli="${3:-$here/build/release/app/kinframe-cli}"
shared="$here/../shared/real_samples"
[ -x "$cli" ] || { echo "compare_exports.sh: no $cli (scripts/build.sh release)" >&2; exit 2; }
mkdir -p "$dir/sessions"
sessions="$dir/sessions"
if [ ! -f "$sessions/demo/session.json" ]; then
  "$cli" simulate --preset demo --out "$sessions/demo" --quiet
fi
if [ ! -f "$sessions/elk/session.json" ] && [ -d "$shared/keraal" ]; then
  "$cli" import keraal "$shared/keraal" --out "$sessions/elk" > /dev/null
  "$cli" events auto "$sessions/elk" > /dev/null
fi
if [ ! -f "$sessions/uiprmd/session.json" ] && [ -d "$shared/ui_prmd" ]; then
  "$cli" import uiprmd "$shared/ui_prmd" --out "$sessions/uiprmd" > /dev/null
  "$cli" events auto "$sessions/uiprmd" > /dev/null
fi
case "$mode" in
  record) out="$dir/recorded" ;;
  check) out="$dir/checked" ;;
  *) echo "compare_exports.sh: record or check, not $mode" >&2; exit 2 ;;
esac
rm -rf "$out"
for s in demo elk uiprmd; do
  [ -f "$sessions/$s/session.json" ] || continue
  "$cli" process "$sessions/$s" --out "$out/$s" --quiet --no-cache
done
[ "$mode" = record ] && { echo "recorded: $out"; exit 0; }
differ=0
for f in $(cd "$dir/recorded" && find . -type f | sort); do
  if ! cmp -s "$dir/recorded/$f" "$out/$f"; then
    echo "differs: ${f#./}"
    differ=1
  fi
done
for f in $(cd "$out" && find . -type f | sort); do
  [ -f "$dir/recorded/$f" ] || { echo "new: ${f#./}"; differ=1; }
done
[ "$differ" = 0 ] && echo "every export byte for byte the same ($(cd "$out" && find . -type f | wc -l) files)"
exit "$differ"
