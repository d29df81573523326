#!/usr/bin/env bash
# The explore-and-return mission as processes on the bus (what `./mbot demo` runs), on the smallest
# world: sim + firmware + controller + slam + exploration + mission monitor in lockstep. The mission
# must complete at home without collisions and write its report and pictures.
set -euo pipefail
BIN="$1"; OUT="$2"; WORLD="$3"
rm -rf "$OUT"; mkdir -p "$OUT"
source "$(dirname "$0")/processes.sh"
"$BIN/sim" --world "$WORLD" --lockstep firmware,controller,slam,exploration,mission > "$OUT/sim.log" 2>&1 & pids+=($!)
"$BIN/mbot_firmware" --lockstep firmware > "$OUT/firmware.log" 2>&1 & pids+=($!)
"$BIN/motion_controller" --lockstep controller --config controller/explore > "$OUT/controller.log" 2>&1 & pids+=($!)
"$BIN/slam" --lockstep slam --config slam/explore --map-size 14 > "$OUT/slam.log" 2>&1 & pids+=($!)
"$BIN/exploration" --lockstep exploration > "$OUT/exploration.log" 2>&1 & pids+=($!)
sleep 0.5
rc=0
"$BIN/mbot_mission" --lockstep mission --world "$WORLD" --out "$OUT" --timeout 600 --wall-limit 10 || rc=$?
cat "$OUT/exploration.log"
python3 - "$OUT/report.json" <<'P'
import json, sys
r = json.load(open(sys.argv[1]))
print({k: r[k] for k in ("success", "final_state", "time_s", "distance_m", "coverage", "home_err_m", "collisions")})
assert r["final_state"] == "COMPLETED_EXPLORATION", r["final_state"]
assert r["collisions"] == 0 and r["home_err_m"] <= 0.05 and r["coverage"] >= 0.98, r
P
for f in map.png frontiers.png frontiers.csv map.map map.pgm map.yaml; do [[ -s "$OUT/$f" ]] || { echo "missing $f"; exit 1; }; done
[[ $rc -eq 0 ]] || { echo "mission exit code $rc"; exit 1; }
echo "explore_live: ok"
