#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz": clang, address + undefined sanitizers, no
# recovery) and runs each one for SECONDS (default 60) or RUNS executions (default unlimited),
# whichever comes first. Seeds: the real recordings in ../shared/real_samples, the simulator's
# files (sample_sessions/mini and files written by kinframe's writers) and the committed
# regressions (tests/fuzz/regressions/<reader>/). A crash is left in build/fuzz/crashes/ and
# makes the script exit 1; the figures of each target go to build/fuzz/report.txt.
#
#   scripts/fuzz.sh [SECONDS] [RUNS] [JOBS]    JOBS targets at a time (default 1)
#   FUZZ_TARGETS="c3d trc" scripts/fuzz.sh …     only these readers
#
# The readers are those of the table of readers (io::getReaders), listed by the target itself.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
runs="${2:--1}"
jobs="${3:-1}"
bash "$here/scripts/install-deps.sh"
cd "$here"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
out="$here/build/fuzz"
samples="$here/../shared/real_samples"
mini="$here/sample_sessions/mini/S01/static"
regressions="$here/tests/fuzz/regressions"
mkdir -p "$out/crashes" "$out/logs"
declare -A seeds=(
  [qtm_tsv]="$samples/qtm_tsv $samples/qtm_6d $mini"
  [trc]="$samples/trc"
  [kinect_csv]="$mini"
  [kinectreader_csv]="$samples/kinect"
  [ntu_skeleton]="$samples/kinect"
  [c3d]="$samples/c3d"
  [keraal_kinect]="$samples/keraal"
  [keraal_vicon]="$samples/keraal"
  [kinect_sdk_text]="$samples/kinect"
  [uiprmd_kinect]="$here/tests/fuzz/regressions/uiprmd_kinect"
  [uiprmd_vicon]="$here/tests/fuzz/regressions/uiprmd_vicon"
  [joint_csv]="$samples/azure_kinect"
  [pose_json]="$samples/pose2sim"
  [opensim_storage]="$samples/opencap"
)
run_one() {
  local reader="$1"
  local target="fuzz_readers ($reader)"
  local corpus="$out/corpus/$reader"
  mkdir -p "$corpus"
  for d in ${seeds[$reader]:-} "$regressions/$reader"; do
    if [ -d "$d" ]; then
      # Large seeds are cut to their first 256 kB (libFuzzer's -max_len).
      find "$d" -maxdepth 1 -type f | while read -r f; do
        head -c 262144 "$f" > "$corpus/seed_$(basename "$f")"
      done
    fi
  done
  local log="$out/logs/$reader.log"
  local rc=0
  KINFRAME_FUZZ_READER="$reader" "$out/tests/fuzz/fuzz_readers" -max_total_time="$seconds" -runs="$runs" -max_len=262144 \
    -rss_limit_mb=4096 -timeout=20 -print_final_stats=1 \
    -artifact_prefix="$out/crashes/$reader-" "$corpus" > "$log" 2>&1 || rc=$?
  local execs features cov
  execs="$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo 0)"
  features="$(grep -oE 'ft: [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+' || echo 0)"
  cov="$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+' || echo 0)"
  local crashes
  crashes="$(find "$out/crashes" -name "$reader-*" -type f | wc -l)"
  printf '%-34s executions %10s  coverage %6s  features %7s  crashes %s  (exit %s)\n' \
    "$target" "$execs" "$cov" "$features" "$crashes" "$rc" | tee -a "$out/report.txt"
  return "$rc"
}
report="$out/report.txt"
: > "$report"
echo "fuzz: each target for ${seconds} s or ${runs} runs (-1: no run limit), ${jobs} at a time" \
  | tee -a "$out/report.txt"
status=0
pids=()
all_readers="$(KINFRAME_FUZZ_READER=list "$out/tests/fuzz/fuzz_readers")"
for reader in ${FUZZ_TARGETS:-$all_readers}; do
  run_one "$reader" &
  pids+=($!)
  if [ "${#pids[@]}" -ge "$jobs" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do
  wait "$p" || status=1
done
if [ "$status" -ne 0 ]; then
  echo "fuzz: a target crashed or failed; inputs in $out/crashes/, logs in $out/logs/" >&2
fi
exit "$status"
