#!/usr/bin/env bash
# Integration: sim + firmware + motion controller as separate processes over LCM (lockstep), driving
# the slow 1 m square; the demo driver checks completion and collisions, and writes the report.
set -euo pipefail
BIN="$1"; OUT="$2"
rm -rf "$OUT"; mkdir -p "$OUT"
source "$(dirname "$0")/processes.sh"
"$BIN/sim" --lockstep firmware,controller,demo > "$OUT/sim.log" 2>&1 & pids+=($!)
"$BIN/mbot_firmware" --lockstep firmware > "$OUT/firmware.log" 2>&1 & pids+=($!)
"$BIN/motion_controller" --lockstep controller --max-v 0.1 --max-w 1.5708 > "$OUT/controller.log" 2>&1 & pids+=($!)
"$BIN/mbot_demo" --lockstep demo --loops 1 --out "$OUT" --timeout 200
python3 - "$OUT/report.json" <<'P'
import json, sys
r = json.load(open(sys.argv[1]))
print("report:", r)
assert r["completed"], "square not completed"
assert r["collisions"] == 0, "collisions"
assert r["tracking_rms_m"] <= 0.03, f"tracking RMS {r['tracking_rms_m']} > 0.03 m"
P
for p in "${pids[@]}"; do kill -0 "$p" || { echo "a process died"; exit 1; }; done
echo "integration_square: ok"
