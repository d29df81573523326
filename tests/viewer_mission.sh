#!/usr/bin/env bash
# The viewer beside a pallet task: config/launch/mission.toml (task 2, seed 1, every process over
# LCM in lockstep, as `./mbot mission` runs it) and mbot_viewer with a page open in headless
# Chromium (tests/viewer_browser.py mission): the camera with the detector's tags drawn on it,
# the mission's states and the pallet it knows, the forks rising, the true pallets.
# usage: viewer_mission.sh BIN_DIR OUT_DIR [PYTHON]  (in a private network namespace)
set -euo pipefail
B="$1"; O="$2"; PY="${3:-/usr/bin/python3}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
rm -rf "$O"; mkdir -p "$O/mission"
"$B/mbot_viewer" --port 8772 > "$O/viewer.log" 2>&1 &
V=$!
python3 "$ROOT/scripts/launch.py" "$ROOT/config/launch/mission.toml" --bin "$B" \
  --set task="$ROOT/config/tasks/task2_deliver.toml" --set seed=1 --set out="$O/mission" \
  > "$O/launch.log" 2>&1 &
L=$!
trap 'kill -INT $L $V 2>/dev/null || true' EXIT
rc=0
MBOT_BIN="$B" "$PY" "$ROOT/tests/viewer_browser.py" mission "http://127.0.0.1:8772/" "$O" "$L" || rc=$?
wait $L || { echo "viewer_mission: the mission failed"; tail -n 20 "$O/launch.log"; rc=1; }
kill -INT $V; wait $V || true
trap - EXIT
tail -n 1 "$O/viewer.log"
exit $rc
