#!/usr/bin/env bash
# SLAM on the bus: sim + firmware + controller + slam as processes (lockstep) drive the square; the
# run is recorded with lcm-logger, the live SLAM_POSE/SLAM_MAP/SLAM_PARTICLES are checked in the
# log, and the log is replayed offline through slam_replay against TRUE_POSE.
set -euo pipefail
BIN="$1"; OUT="$2"; PYGEN="$3"
rm -rf "$OUT"; mkdir -p "$OUT"
source "$(dirname "$0")/processes.sh"
lcm-logger -q "$OUT/run.log" & pids+=($!)
"$BIN/sim" --lockstep firmware,controller,demo,slam > "$OUT/sim.log" 2>&1 & pids+=($!)
"$BIN/mbot_firmware" --lockstep firmware > "$OUT/firmware.log" 2>&1 & pids+=($!)
"$BIN/motion_controller" --lockstep controller --max-v 0.2 > "$OUT/controller.log" 2>&1 & pids+=($!)
"$BIN/slam" --lockstep slam --config slam/sim --map-size 12 > "$OUT/slam.log" 2>&1 & pids+=($!)
sleep 0.5
"$BIN/mbot_demo" --lockstep demo --loops 1 --out "$OUT" --timeout 200
sleep 0.5
kill "${pids[0]}"; sleep 0.3
python3 - "$PYGEN" "$OUT/run.log" <<'P'
import sys
sys.path.insert(0, sys.argv[1])
import mbot_lcm_msgs as m
from lcm_log import events
n = {}
for _, ch, body in events(sys.argv[2]):
    t = {"SLAM_POSE": m.pose_xyt_t, "SLAM_MAP": m.occupancy_grid_t, "SLAM_PARTICLES": m.particles_t}.get(ch)
    if t: t.decode(body); n[ch] = n.get(ch, 0) + 1
print("live slam messages:", n)
assert n.get("SLAM_POSE", 0) > 100 and n.get("SLAM_MAP", 0) > 5 and n.get("SLAM_PARTICLES", 0) > 20, n
P
"$BIN/slam_replay" --log "$OUT/run.log" --out "$OUT/replay" --config slam/sim --json "$OUT/replay.json" 2>/dev/null
python3 - "$OUT/replay.json" <<'P'
import json, sys
r = json.load(open(sys.argv[1]))
print("offline replay of the recorded run:", r["ours"])
assert r["ours"]["n"] > 50, "no poses compared with TRUE_POSE"
assert r["ours"]["pos_rms_m"] < 0.05, "replayed SLAM position RMS above the 0.05 m regression bound"
P
echo "slam_live: ok"
