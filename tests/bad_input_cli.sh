#!/usr/bin/env bash
# Bad command lines and files: a clear one-line error and a non-zero exit, never a crash or a hang.
set -uo pipefail
BIN="$1"; TMP="$(mktemp -d)"
fail=0
expect_error() {  # expect_error PATTERN CMD...
  local pat="$1"; shift
  out="$(timeout 20 "$@" 2>&1)"; rc=$?
  if [[ $rc -eq 0 || $rc -ge 124 ]] || ! grep -qi -- "$pat" <<<"$out"; then
    echo "FAIL: '$*' rc=$rc, expected an error matching '$pat', got: $out"; fail=1
  else
    echo "ok: $* -> $(grep -i -m1 -- "$pat" <<<"$out")"
  fi
}
expect_error "--bogus" "$BIN/sim" --bogus
expect_error "--bogus" "$BIN/mbot_firmware" --bogus
expect_error "mode" "$BIN/motion_controller" --mode sideways
printf 'name = "x"\n' > "$TMP/nomap.toml"
expect_error "missing \[map\]" "$BIN/sim" --world "$TMP/nomap.toml" --duration 1
printf '[map]\nfile = "t.map"\n' > "$TMP/trunc.toml"; printf '0 0 5 5 0.05\n1 2\n' > "$TMP/t.map"
expect_error "truncated" "$BIN/sim" --world "$TMP/trunc.toml" --duration 1
expect_error "cannot open" "$BIN/sim" --world "$TMP/none.toml" --duration 1
printf '[left]\nslope_pos = 1\n' > "$TMP/cal.toml"
expect_error "missing or bad" "$BIN/mbot_firmware" --calibration "$TMP/cal.toml"
expect_error "bad channel override" "$BIN/sim" --channel LIDAR --duration 1
expect_error "uses no channel LIDR" "$BIN/sim" --channel LIDR=X --duration 1
expect_error "uses no channel LASER" "$BIN/slam" --channel LASER=RPLIDAR_LASER
expect_error "prior's stds must be > 0" "$BIN/slam" --prior-xy 0
expect_error "proposal inflation must be > 0" "$BIN/mbot_eval" explore --seeds 2 --jobs 2 --proposal-inflation 0
expect_error "prior's stds must be > 0" "$BIN/mbot_eval" explore --seeds 1 --prior-xy -1
head -c 5000 "${MBOT_SHARED}/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log" > "$TMP/trunc.log"
expect_error "needs MBOT_ENCODERS" "$BIN/mbot_eval" odometry --log "$TMP/trunc.log"
expect_error "cannot open" "$BIN/mbot_eval" odometry --log "$TMP/missing.log"
expect_error "unknown command" "$(dirname "$0")/../mbot" frobnicate
expect_error "--speed must be a number > 0" "$(dirname "$0")/../mbot" demo --speed 0
# SLAM inputs
printf 'not an lcm log at all' > "$TMP/garbage.log"
expect_error "cannot open LCM log\|no FLASER\|error" "$BIN/slam_replay" --log "$TMP/missing.log" --out "$TMP/s"
expect_error "give exactly one" "$BIN/slam_replay" --out "$TMP/s"
expect_error "needs --map" "$BIN/slam_replay" --log "$TMP/trunc.log" --mode localization --out "$TMP/s"
printf '0 0 3 3 0.05\n-1 -1 -1\n-1 -1 -1\n-1 -1 -1\n' > "$TMP/nowalls.map"
expect_error "no occupied cells" "$BIN/slam_replay" --log "$TMP/trunc.log" --mode localization --map "$TMP/nowalls.map" --out "$TMP/s"
printf 'FLASER 3 1 2\nFLASER x\n' > "$TMP/bad.clf"
expect_error "no FLASER scans" "$BIN/slam_replay" --carmen "$TMP/bad.clf" --out "$TMP/s"
printf '1 2 3\n' > "$TMP/traj.txt"
expect_error "no poses" "$BIN/mbot_eval" relations --traj "$TMP/traj.txt" --relations "${MBOT_SHARED}/data/carmen/intel.relations"
printf '1.0 0 0 0\n2.0 1 0 0\n' > "$TMP/traj.txt"
out="$("$BIN/mbot_eval" relations --traj "$TMP/traj.txt" --relations "${MBOT_SHARED}/data/carmen/intel.relations" 2>&1)"
grep -q "0 used, 2984 unmatched" <<<"$out" && echo "ok: unmatched relation timestamps are counted" || { echo "FAIL: $out"; fail=1; }
# Planning inputs: malformed poses, scenario and map files
printf '3\n0 0 1 1 1\n0 0 x\n' > "$TMP/bad_poses.txt"
expect_error "malformed line" "$BIN/mbot_eval" astar --map "${MBOT_SHARED}/data/botlab/astar/maze.map" --poses "$TMP/bad_poses.txt"
printf 'zz\n' > "$TMP/count.txt"
expect_error "bad count" "$BIN/mbot_eval" astar --map "${MBOT_SHARED}/data/botlab/astar/maze.map" --poses "$TMP/count.txt"
expect_error "poses" "$BIN/mbot_eval" astar --map "${MBOT_SHARED}/data/botlab/astar/maze.map" --poses "$TMP/none.txt"
printf 'type octile\nheight 2\nwidth 2\nmap\n..\n.\n' > "$TMP/bad.map"
printf 'version 1\n0 bad.map 2 2 0 0 1 1 1.4\n' > "$TMP/bad.map.scen"
expect_error "bad.map" "$BIN/mbot_eval" movingai --map "$TMP/bad.map" --scen "$TMP/bad.map.scen"
printf 'type octile\nheight 2\nwidth 2\nmap\n..\n..\n' > "$TMP/ok.map"
printf 'version 1\n0 ok.map 2 2 0 0 1\n' > "$TMP/ok.map.scen"
expect_error "scen" "$BIN/mbot_eval" movingai --map "$TMP/ok.map" --scen "$TMP/ok.map.scen"
expect_error "truncated" "$BIN/mbot_send" --lcm-url memq:// map "$TMP/t.map"
expect_error "--robot-radius" "$BIN/motion_planning_server" --robot-radius -1
# Settings profiles: a typo, a wrong type, a missing file, an unknown table, a bad include
printf '[slam]\nprior_xyz = 0.1\n' > "$TMP/typo.toml"
expect_error "unknown setting 'prior_xyz'" "$BIN/slam" --config "$TMP/typo.toml"
printf '[slam.pf]\nparticles = "many"\n' > "$TMP/type.toml"
expect_error "pf.particles must be an integer" "$BIN/slam_replay" --log x.log --out "$TMP/s" --config "$TMP/type.toml"
expect_error "cannot open profile" "$BIN/motion_controller" --config "$TMP/none.toml"
printf '[slamm]\nresolution = 0.05\n' > "$TMP/table.toml"
expect_error "unknown table \[slamm\]" "$BIN/mbot_eval" explore --seeds 1 --config "$TMP/table.toml"
printf 'include = "none.toml"\n' > "$TMP/inc.toml"
expect_error "cannot open profile" "$BIN/sim" --config "$TMP/inc.toml" --duration 1
printf '[controller]\nmax_v = 9.0\n' > "$TMP/range.toml"
expect_error "max_v (--max-v) = 9 is out of range" "$BIN/mbot_eval" slam --seeds 1 --config "$TMP/range.toml"
expect_error "unknown component 'slm'" "$BIN/mbot_config" show slm
expect_error "uses no channel\|--bogus" "$BIN/mbot_config" show slam --bogus
expect_error "--period" "$BIN/exploration" --period 0
# Task files: checked before any process starts (./mbot mission runs mission --check first)
printf 'name = "x"\nworld = 42\n' > "$TMP/task.toml"
expect_error "'task' must be 1" "$BIN/mission" "$TMP/task.toml" --check
expect_error "cannot read the task file" "$BIN/mission" "$TMP/none.toml" --check
ROOT="$(dirname "$0")/.."
out="$("$BIN/mission" "$ROOT/config/tasks/task2_deliver.toml" --seed 3 --check 2>&1)"
if [[ $? -eq 0 ]] && grep -q "good" <<<"$out"; then echo "ok: a shipped task checked: $out"; else echo "FAIL: mission --check of a good task: $out"; fail=1; fi
# A truncated log (partial last event) and a corrupt sync word: the valid part is processed. Both
# from the first quarter of a real log (the whole one takes over a minute in the Debug ASan build),
# the second cut at an event's start so that its only fault is the sync word.
python3 - "${MBOT_SHARED}/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log" "$TMP" <<'P'
import sys
d = open(sys.argv[1], "rb").read()
open(sys.argv[2] + "/cut.log", "wb").write(d[: len(d) // 4 + 13])
end = d.index(b"\xed\xa1\xda\x01", len(d) // 4)
b = bytearray(d[:end]); i = len(b) // 3; b[i:i + 4] = b"\xde\xad\xbe\xef"
open(sys.argv[2] + "/sync.log", "wb").write(bytes(b))
P
for f in cut sync; do
  out="$(timeout 120 "$BIN/slam_replay" --log "$TMP/$f.log" --out "$TMP/s_$f" 2>&1)"; rc=$?
  if [[ $rc -eq 0 ]] && grep -q "scans" <<<"$out" && [[ -s "$TMP/s_$f/map.map" ]]; then echo "ok: $f log replayed ($(grep -m1 scans <<<"$out"))"; else echo "FAIL: $f log rc=$rc $out"; fail=1; fi
done
rm -rf "$TMP"
exit $fail
