#!/usr/bin/env bash
# Peak resident memory of the motion_planning_server process while it answers every query of the
# course's A* tests (../shared/data/botlab/astar: each map published on SLAM_MAP, then per query
# the start on SLAM_POSE and the goal on PATH_REQUEST). Runs in a private network namespace.
#   usage: scripts/planner_memory.sh [BUILD_BIN_DIR] [ASTAR_DATA_DIR]
set -uo pipefail
HERE="$(cd "$(dirname "$0")/.." && pwd)"
if [[ "${MBOT_IN_NETNS:-}" != 1 ]]; then exec bash "$HERE/tests/netns.sh" bash "$0" "$@"; fi
B="${1:-$HERE/build/release/bin}"; A="${2:-$HERE/../shared/data/botlab/astar}"
LOG="$(mktemp)"
"$B/motion_planning_server" --robot-radius 0.10 > "$LOG" 2>&1 & P=$!
trap 'kill $P 2>/dev/null; rm -f "$LOG"' EXIT
sleep 0.5
n=0
for m in "$A"/*.map; do
  t="$(basename "$m" .map)"; [[ -f "$A/${t}_poses.txt" ]] || continue
  "$B/mbot_send" map "$m" > /dev/null; sleep 0.3
  while read -r sx sy gx gy _; do
    "$B/mbot_send" pose "$sx" "$sy" 0 > /dev/null; sleep 0.05
    "$B/mbot_send" goal "$gx" "$gy" > /dev/null; sleep 0.1
    n=$((n + 1))
  done < <(tail -n +2 "$A/${t}_poses.txt")
done
sleep 0.5
answers=$(grep -c "planner: path\|planner: no path" "$LOG")
hwm=$(awk '/VmHWM/ {print $2}' /proc/$P/status)
echo "motion_planning_server: $answers answers to $n queries, peak resident memory $((hwm / 1024)).$(( (hwm % 1024) * 10 / 1024 )) MB"
[[ $answers -eq $n ]] || { echo "not every query was answered"; exit 1; }
