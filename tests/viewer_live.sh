#!/usr/bin/env bash
# The viewer end to end, as a person uses it: config/launch/view_sim.toml's processes (sim in real
# time, firmware, controller, slam, planner, mbot_viewer) and the page in headless Chromium
# (tests/viewer_browser.py live: map, poses, channels, a clicked goal driven to, keyboard
# driving, SLAM mode and pose from the page, a silent channel, 10,000 particles). Screenshots in OUT.
# usage: viewer_live.sh BIN_DIR OUT_DIR [PYTHON]  (in a private network namespace: tests/netns.sh)
set -euo pipefail
B="$1"; O="$2"; PY="${3:-/usr/bin/python3}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
rm -rf "$O"; mkdir -p "$O"
PORT=8765
python3 "$ROOT/scripts/launch.py" "$ROOT/config/launch/view_sim.toml" --bin "$B" --set port=$PORT \
  > "$O/launch.log" 2>&1 &
L=$!
stop() { kill -INT $L 2>/dev/null || true; wait $L 2>/dev/null || true; }
trap stop EXIT
"$PY" - "$PORT" <<'W'
import sys, time, urllib.request
for _ in range(200):
    try:
        urllib.request.urlopen(f"http://127.0.0.1:{sys.argv[1]}/", timeout=1).read(); sys.exit(0)
    except Exception:
        time.sleep(0.1)
sys.exit("viewer_live: the viewer never answered on port " + sys.argv[1])
W
rc=0
MBOT_BIN="$B" "$PY" "$ROOT/tests/viewer_browser.py" live "http://127.0.0.1:$PORT/" "$O" || rc=$?
stop
trap - EXIT
grep -E "viewer|error|FAIL" "$O/launch.log" | grep -v "^\[sim" | tail -5 || true
if grep -qE "exit code -|Segmentation|terminate called" "$O/launch.log"; then
  echo "viewer_live: a process crashed:"; grep -E "exit code|Segmentation|terminate" "$O/launch.log"; exit 1
fi
exit $rc
