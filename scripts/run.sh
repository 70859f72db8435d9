#!/usr/bin/env bash
# Opens the KinFrame GUI on SESSION (default: sample_sessions/demo), installing and building first
# when needed. Without the demo session the window opens empty.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/build.sh" release
exe="$here/build/release/app/kinframe"
cli="$here/build/release/app/kinframe-cli"
if [ -z "${1:-}" ] && [ ! -f "$here/sample_sessions/demo/session.json" ]; then
  echo "run.sh: simulating the demo session into sample_sessions/demo (once)…" >&2
  "$cli" simulate --preset demo --out "$here/sample_sessions/demo" --quiet
fi
session="${1:-$here/sample_sessions/demo}"
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
  echo "run.sh: no display (DISPLAY is not set); KinFrame needs a desktop session." >&2
  echo "        For a headless picture use: xvfb-run -a $exe --smoke-test out.png" >&2
  exit 1
fi
if [ -e "$session" ]; then
  exec "$exe" "$session"
fi
echo "run.sh: $session not found; opening an empty window." >&2
exec "$exe"
