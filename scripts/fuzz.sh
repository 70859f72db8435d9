#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz") and runs each for SECONDS (default 60), with the
# real samples and small generated files as seeds. Crashes are left in build/fuzz/crashes/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
bash "$here/scripts/install-deps.sh"
if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ is needed (apt-get install clang)" >&2
  exit 1
fi
cd "$here"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
out="$here/build/fuzz"
samples="$here/../shared/real_samples"
mkdir -p "$out/crashes"
declare -A seeds=(
  [fuzz_qtm_tsv]="$samples/qtm_tsv $here/sample_sessions/mini/S01/static"
  [fuzz_trc]="$samples/trc"
  [fuzz_kinect_csv]="$here/sample_sessions/mini/S01/static"
  [fuzz_kinectreader_csv]="$samples/kinect"
  [fuzz_ntu_skeleton]="$samples/kinect"
  [fuzz_c3d]="$samples/c3d"
)
for target in "${!seeds[@]}"; do
  corpus="$out/corpus/$target"
  mkdir -p "$corpus"
  for d in ${seeds[$target]}; do
    [ -d "$d" ] && find "$d" -maxdepth 1 -type f -size -2M -exec cp {} "$corpus/" \; || true
  done
  echo "== $target for $seconds s"
  "$out/tests/fuzz/$target" -max_total_time="$seconds" -max_len=262144 -artifact_prefix="$out/crashes/$target-" "$corpus"
done
