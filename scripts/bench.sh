#!/usr/bin/env bash
# Benchmarks that print figures: geometry, signal and reader micro-benchmarks, then the seed's
# cohort (28 subjects × 51 trials × 3 streams), generated once into the build folder, processed
# by kinframe-cli (wall seconds, input MB/s, trials/s, peak RSS) and recomputed in process.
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
echo "== process the cohort (warm page cache: one untimed read first)"
cat "$cohort"/*/*/*/* "$cohort"/*/static/* > /dev/null
"$build/app/kinframe-cli" process "$cohort" --out "$build/bench/cohort_out" --quiet --timing
echo "== recompute after one method change"
KINFRAME_BENCH_SESSION="$cohort" "$build/tests/bench/bench_pipeline"
echo "== GUI on the demo session (open, method change, offscreen playback)"
demo="$build/bench/demo"
if [ ! -f "$demo/session.json" ]; then
  "$build/app/kinframe-cli" simulate --preset demo --out "$demo" --quiet
fi
rm -f "$demo/kinframe.json"
xvfb-run -a -s "-screen 0 1920x1200x24" "$build/app/kinframe" --benchmark "$demo"
