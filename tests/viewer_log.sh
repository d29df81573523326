#!/usr/bin/env bash
# The viewer playing a course log (mbot_viewer --log: the real drive_square log) in headless
# Chromium (tests/viewer_browser.py log: pause, seek both ways, speed, actions refused), and the
# token that --listen-all requires (pages and the WebSocket refused without it).
# usage: viewer_log.sh BIN_DIR OUT_DIR SHARED_DIR [PYTHON]  (in a private network namespace)
set -euo pipefail
B="$1"; O="$2"; S="$3"; PY="${4:-/usr/bin/python3}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
rm -rf "$O"; mkdir -p "$O"
LOG="$S/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log"
"$B/mbot_viewer" --log "$LOG" --port 8770 > "$O/viewer.log" 2>&1 &
V=$!
"$B/mbot_viewer" --listen-all --token abc123 --port 8771 > "$O/viewer_token.log" 2>&1 &
T=$!
trap 'kill $V $T 2>/dev/null || true' EXIT
"$PY" - <<'W'
import sys, time, urllib.error, urllib.request
def status(url):
    try:
        return urllib.request.urlopen(url, timeout=1).status
    except urllib.error.HTTPError as e:
        return e.code
    except Exception:
        return None
for _ in range(200):
    if status("http://127.0.0.1:8770/") == 200 and status("http://127.0.0.1:8771/?token=abc123") == 200:
        break
    time.sleep(0.1)
else:
    sys.exit("viewer_log: the viewers never answered")
for url, want in (("http://127.0.0.1:8771/", 403), ("http://127.0.0.1:8771/viewer.js", 403),
                  ("http://127.0.0.1:8771/index.html?token=wrong", 403),
                  ("http://127.0.0.1:8771/viewer.js?token=abc123", 200)):
    got = status(url)
    if got != want:
        sys.exit(f"viewer_log: {url} answered {got}, not {want}")
print("viewer_log: --listen-all: without the token 403, with it 200")
W
grep -q "token abc123" "$O/viewer_token.log" || { echo "viewer_log: --listen-all did not print its token"; exit 1; }
MBOT_BIN="$B" "$PY" "$ROOT/tests/viewer_browser.py" log "http://127.0.0.1:8770/" "$O"
kill -INT $V $T; wait $V; wait $T || true
trap - EXIT
cat "$O/viewer.log"
