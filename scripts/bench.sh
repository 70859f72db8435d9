#!/usr/bin/env bash
# Benchmarks that print figures: geometry, signal and reader micro-benchmarks, then the seed's
# cohort (28 subjects × 51 trials × 3 streams), generated once into the build folder, processed
# by kinframe-cli (wall seconds, input MB/s, trials/s, peak RSS) and recomputed in process; the
# peak memory of a 140-subject cohort (KINFRAME_BENCH_BIG_SUBJECTS, 0 to skip); the window's
# figures on the demo and on the cohort; the real cohort (UI-PRMD, scripts/real_cohort.sh).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/build.sh" release
build="$here/build/release"
subjects="${KINFRAME_BENCH_SUBJECTS:-28}"
cohort="$build/bench/cohort_${subjects}"

echo "== kill -9 during autosave"
"$build/tests/bench/autosave_kill" "$build/bench/autosave_kill" "${KINFRAME_AUTOSAVE_ROUNDS:-1000}"
echo "== geometry"; "$build/tests/bench/bench_geometry" --benchmark_min_time=0.2
echo "== signal"; "$build/tests/bench/bench_signal" --benchmark_min_time=0.2
echo "== readers"
(cd "$build" && KINFRAME_REAL_SAMPLES_DIR="$here/../shared/real_samples" \
  "$build/tests/bench/bench_io" --benchmark_filter='Throughput' --benchmark_repetitions=3 --benchmark_report_aggregates_only=true)
# Twice: the first run writes the 1 GB file (a separate process, so its memory does not count).
(cd "$build" && "$build/tests/bench/bench_io" --benchmark_filter='LargeTsv' >/dev/null 2>&1 || true)
(cd "$build" && "$build/tests/bench/bench_io" --benchmark_filter='LargeTsv')

if [ ! -f "$cohort/session.json" ]; then
  echo "== generating a $subjects-subject cohort into $cohort (once)"
  "$build/app/kinframe-cli" simulate --preset demo --subjects "$subjects" --seed 28 --out "$cohort" --quiet
fi
echo "== process the cohort against cat of the same files (page cache warm: one untimed read first)"
cat_all() { find "$cohort" -path "$cohort/.kinframe-cache" -prune -o -type f -print0 | xargs -0 cat > /dev/null; }
cat_all
cat_runs=""
for _ in 1 2 3; do
  start=$(date +%s.%N); cat_all; end=$(date +%s.%N)
  cat_runs="$cat_runs$(echo "$end - $start" | bc -l)"$'\n'
done
cat_s=$(printf '%s' "$cat_runs" | sort -n | sed -n 2p)
bytes=$(find "$cohort" -path "$cohort/.kinframe-cache" -prune -o -type f -printf '%s\n' | awk '{s += $1} END {printf "%.0f", s}')
printf 'cat of every file under the session: %.2f s, median of three (%.2f GB)\n' "$cat_s" "$(echo "$bytes / 1000000000" | bc -l)"
export KINFRAME_CACHE_DIR="$build/bench/cache"
rm -rf "$KINFRAME_CACHE_DIR"
# Three runs of each, the median reported; each run timed from the command's start to its exit
# (what a user waits for, loading the executable's libraries included), with the command's own
# breakdown beside it.
run_timed() { # OUT: runs process once, appends "whole S" and the --timing line to OUT
  local s e
  s=$(date +%s.%N)
  "$build/app/kinframe-cli" process "$cohort" --out "$build/bench/cohort_out" --quiet --timing > "$1.line"
  e=$(date +%s.%N)
  printf 'whole %.2f s; %s\n' "$(echo "$e - $s" | bc -l)" "$(cat "$1.line")" | tee -a "$1"
}
median_whole() { sed -n 's/^whole \([0-9.]*\) s.*/\1/p' "$1" | sort -n | sed -n 2p; }
echo "-- cold (no cache; the cache is written), three runs"
rm -f "$build/bench/cold.txt" "$build/bench/warm.txt"
for _ in 1 2 3; do rm -rf "$KINFRAME_CACHE_DIR"; run_timed "$build/bench/cold.txt"; done
echo "-- warm (every trial from the cache), three runs"
for _ in 1 2 3; do run_timed "$build/bench/warm.txt"; done
cold_s=$(median_whole "$build/bench/cold.txt")
warm_s=$(median_whole "$build/bench/warm.txt")
printf 'process cold: %.2f s = %.1f x cat (aim <= 3 x); warm: %.2f s = %.1f x cat (aim <= 1 x); medians of three, start to exit\n' \
  "$cold_s" "$(echo "$cold_s / $cat_s" | bc -l)" "$warm_s" "$(echo "$warm_s / $cat_s" | bc -l)"
echo "-- three shards (GNU parallel, --jobs 1 each on this 2-core machine) and merge"
rm -rf "$build/bench/parts"
start=$(date +%s.%N)
parallel "$build/app/kinframe-cli" process "$cohort" --shard {}/3 --out "$build/bench/parts/part{}" --quiet --no-cache --jobs 1 ::: 1 2 3
"$build/app/kinframe-cli" merge "$build/bench/parts"/part* --out "$build/bench/merged" --quiet
end=$(date +%s.%N)
printf 'shards + merge: %.2f s; merged exports equal to the single run: ' "$(echo "$end - $start" | bc -l)"
same=yes
for f in "$build/bench/cohort_out"/*.csv "$build/bench/cohort_out/summary.json"; do
  cmp -s "$f" "$build/bench/merged/$(basename "$f")" || same="no ($(basename "$f") differs)"
done
echo "$same"
unset KINFRAME_CACHE_DIR
echo "== recompute after one method change"
KINFRAME_BENCH_SESSION="$cohort" "$build/tests/bench/bench_pipeline"
echo "== GUI on the demo session (cold open, open from the cache, method change, offscreen playback)"
demo="$build/bench/demo"
if [ ! -f "$demo/session.json" ]; then
  "$build/app/kinframe-cli" simulate --preset demo --out "$demo" --quiet
fi
rm -f "$demo/kinframe.json"
xvfb-run -a -s "-screen 0 1920x1200x24" "$build/app/kinframe" --benchmark "$demo"
echo "== GUI on the $subjects-subject cohort"
rm -f "$cohort/kinframe.json"
xvfb-run -a -s "-screen 0 1920x1200x24" "$build/app/kinframe" --benchmark "$cohort"
# The open a user starts again later: a new process on the cohort's own cache (written by the
# first run), from the command to the window's picture. The smoke test waits a fixed 0.7 s
# after the session has loaded before it takes the picture; that wait is included.
echo "-- a new window process opening the cohort from its cache, start to picture (the first run writes the cache)"
smoke_runs=""
for i in 0 1 2 3; do
  rm -f "$cohort/kinframe.json"
  start=$(date +%s.%N)
  xvfb-run -a -s "-screen 0 1920x1200x24" "$build/app/kinframe" --smoke-test "$build/bench/smoke.png" "$cohort" 2>/dev/null
  end=$(date +%s.%N)
  [ "$i" -gt 0 ] && smoke_runs="$smoke_runs$(echo "$end - $start" | bc -l)"$'\n'
done
printf 'new process, open from the cache to the picture: %.2f s (median of three; %s)\n' \
  "$(printf '%s' "$smoke_runs" | sort -n | sed -n 2p)" "$(printf '%s' "$smoke_runs" | awk '{printf "%s%.2f", (NR > 1 ? " " : ""), $1}')"
# Last: writing and reading this much evicts the cohort from the page cache, which the figures
# above assume warm.
big="${KINFRAME_BENCH_BIG_SUBJECTS:-140}"
echo "== memory: a $big-subject cohort processed without a cache (simulated into a temporary folder, removed after)"
# About 88 MB a subject on disk; its exports take a tenth more. Skipped, and said so, without
# room for both and 4 GB to spare.
tmp_root="${TMPDIR:-/tmp}"
need_mb=$(( big * 88 * 11 / 10 + 4096 ))
free_mb=$(df -Pm "$tmp_root" | awk 'NR == 2 {print $4}')
if [ "$big" -gt 0 ] && [ "$free_mb" -ge "$need_mb" ]; then
  big_dir="$(mktemp -d "$tmp_root/kinframe-bench-XXXXXX")"
  trap 'rm -rf "$big_dir"' EXIT
  start=$(date +%s.%N)
  "$build/app/kinframe-cli" simulate --subjects "$big" --seed "$big" --out "$big_dir/session" --quiet
  end=$(date +%s.%N)
  printf 'simulated %s subjects in %.0f s: %.1f GB\n' "$big" "$(echo "$end - $start" | bc -l)" \
    "$(du -sb "$big_dir/session" | awk '{printf "%.1f", $1 / 1e9}')"
  "$build/app/kinframe-cli" process "$big_dir/session" --out "$big_dir/out" --quiet --no-cache \
    --timing | tee "$build/bench/big.txt"
  big_rss=$(sed -n 's/.*peak RSS \([0-9]*\) MB.*/\1/p' "$build/bench/big.txt")
  printf '%s subjects: peak RSS %s MB (aim < 3000 MB)\n' "$big" "$big_rss"
  rm -rf "$big_dir"
  trap - EXIT
else
  echo "skipped: $free_mb MB free in $tmp_root, $need_mb MB needed"
fi

echo "== the real cohort: UI-PRMD (import uiprmd + events auto + process, no cache)"
uiprmd="${KINFRAME_UIPRMD_DIR:-$here/../shared/real_samples/ui_prmd}"
if [ -d "$uiprmd/Kinect/Positions" ]; then
  bash "$here/scripts/real_cohort.sh" "$uiprmd" "$build/bench/real_cohort" | grep -v '^|'
else
  echo "skipped: no UI-PRMD folder at $uiprmd (KINFRAME_UIPRMD_DIR)"
fi

echo "== LM: training on the real cohort (train, xgboost and ridge; median of three) and the model's size"
if [ -f "$build/bench/real_cohort/session/session.json" ]; then
  for learner in xgboost ridge; do
    runs=""
    for _ in 1 2 3; do
      start=$(date +%s.%N)
      "$build/app/kinframe-cli" train "$build/bench/real_cohort/session" --learner "$learner" \
        --out "$build/bench/lm_$learner.json" > /dev/null
      end=$(date +%s.%N)
      runs="$runs$(echo "$end - $start" | bc -l)"$'\n'
    done
    printf '%s: train %.1f s (median of three, preparation from the cache included), model %.0f kB\n' \
      "$learner" "$(printf '%s' "$runs" | sort -n | sed -n 2p)" \
      "$(stat -c %s "$build/bench/lm_$learner.json" | awk '{print $1 / 1000}')"
  done
else
  echo "skipped: no real cohort session (it needs the UI-PRMD folder above)"
fi
