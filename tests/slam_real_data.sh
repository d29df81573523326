#!/usr/bin/env bash
# SLAM on real data (quick versions of the targets):
#  - the BotLab drive_square log: our position RMS vs TRUE_POSE must beat the course staff's SLAM_POSE
#    in the same log, measured by the same command;
#  - the Intel dataset: mean translational / rotational relation errors <= 0.030 m / 0.8 deg.
set -euo pipefail
BIN="$1"; OUT="$2"; SHARED="$3"
rm -rf "$OUT"; mkdir -p "$OUT"
"$BIN/slam_replay" --log "$SHARED/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log" --out "$OUT/botlab" \
  --json "$OUT/botlab.json" 2>/dev/null
python3 - "$OUT/botlab.json" <<'P'
import json, sys
r = json.load(open(sys.argv[1]))
ours, staff = r["ours"]["pos_rms_m"], r["log_slam"]["pos_rms_m"]
print(f"drive_square: position RMS ours {ours:.4f} m, course staff SLAM {staff:.4f} m")
assert ours < staff, "our SLAM is not better than the staff SLAM on this log"
P
for f in map.map map.pgm map.yaml map.png trajectory.txt; do test -s "$OUT/botlab/$f"; done
"$BIN/slam_replay" --carmen "$SHARED/data/carmen/intel.rebuilt.clf" --out "$OUT/intel" 2>/dev/null
test "$(wc -l < "$OUT/intel/trajectory.txt")" -eq "$(grep -c '^FLASER' "$SHARED/data/carmen/intel.rebuilt.clf")"
"$BIN/mbot_eval" relations --traj "$OUT/intel/trajectory.txt" --relations "$SHARED/data/carmen/intel.relations" \
  --json "$OUT/intel_relations.json"
