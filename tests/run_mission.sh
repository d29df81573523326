# Sourced by the tests that run one task as `./mbot mission` does (config/launch/mission.toml, in
# lockstep) with MISSION_STATUS logged: run_mission TASK_FILE NAME (BIN, OUT, SRC set; sources
# processes.sh). Writes $OUT/status.lcmlog, $OUT/launch.log and the mission's outputs in $OUT;
# fails the test with the launch log's end when the mission does not exit 0.
source "$(dirname "${BASH_SOURCE[0]}")/processes.sh"
run_mission() {
  local task="$1" name="$2" rc=0
  rm -rf "$OUT"; mkdir -p "$OUT"
  lcm-logger -q -c MISSION_STATUS "$OUT/status.lcmlog" & pids+=($!)
  python3 "$SRC/scripts/launch.py" "$SRC/config/launch/mission.toml" --bin "$BIN" \
    --set task="$task" --set seed=1 --set out="$OUT" > "$OUT/launch.log" 2>&1 || rc=$?
  kill "${pids[-1]}"; sleep 0.3
  grep -E "^\[mission" "$OUT/launch.log" | tail -n 15
  [[ $rc -eq 0 ]] || { echo "$name: the mission exited $rc"; tail -n 40 "$OUT/launch.log"; exit 1; }
}
