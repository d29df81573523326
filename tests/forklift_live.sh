#!/usr/bin/env bash
# sim (with its camera) + pallet_detector + forklift over the emulated servo bus (a
# pseudo-terminal, Dynamixel 2.0): the robot starts with its forks in the slots of the pallet in
# front of it, lifts it, lowers it; the detector sees the pallet 2.4 m ahead on CAMERA_IMAGE;
# the driver reports a port that does not exist as a fault and keeps running.
set -euo pipefail
BIN="$1"; OUT="$2"; PYGEN="$3"; SRC="$4"
rm -rf "$OUT"; mkdir -p "$OUT"
source "$(dirname "$0")/processes.sh"
lcm-logger -q "$OUT/run.log" & pids+=($!)
"$BIN/sim" --world "$SRC/sim/worlds/pallet_room.toml" --servo-port "$OUT/servo" --camera > "$OUT/sim.log" 2>&1 & pids+=($!)
for _ in $(seq 50); do [[ -e "$OUT/servo" ]] && break; sleep 0.1; done
"$BIN/forklift" --port "$OUT/servo" > "$OUT/forklift.log" 2>&1 & pids+=($!)
"$BIN/forklift" --port "$OUT/no-such-port" --channel FORKLIFT_STATUS=FORKLIFT_STATUS_ABSENT \
  --channel FORKLIFT_COMMAND=FORKLIFT_COMMAND_ABSENT > "$OUT/forklift_absent.log" 2>&1 & pids+=($!)
"$BIN/pallet_detector" --config detector/mbot > "$OUT/detector.log" 2>&1 & pids+=($!)
# The servos answer once the simulator services its bus (seconds under load): wait for the driver.
for _ in $(seq 300); do grep -q "forks held at" "$OUT/forklift.log" && break; sleep 0.1; done
grep -q "forks held at" "$OUT/forklift.log" || { echo "the forklift never reached its servos"; cat "$OUT"/*.log; exit 1; }
# Each step waits for what it needs on the bus (a loaded machine gives the simulator, the servo
# bus and the detector less time than the wall clock suggests), bounded by wait_log's timeout.
trap 'echo "--- logs ---"; tail -n 5 "$OUT"/*.log' ERR
W=(python3 "$(dirname "$0")/wait_log.py" "$OUT/run.log" "$PYGEN")
sleep 0.5
"$BIN/mbot_send" --utime 1 forks carry
"${W[@]}" FORKLIFT_STATUS 1 --after FORKLIFT_COMMAND:1 --type forklift_status_t --until "abs(m.height_mm - 30) < 2"
"${W[@]}" TRUE_PALLETS 1 --after FORKLIFT_COMMAND:1 --type pallets_t --until "m.pallets[0].place == 1"
sleep 0.5
"$BIN/mbot_send" --utime 2 forks 500          # out of range: refused, logged
sleep 0.5
"$BIN/mbot_send" --utime 3 forks down
"${W[@]}" FORKLIFT_STATUS 1 --after FORKLIFT_COMMAND:3 --type forklift_status_t --until "abs(m.height_mm) < 2"
"${W[@]}" TRUE_PALLETS 1 --after FORKLIFT_COMMAND:3 --type pallets_t --until "m.pallets[0].place == 0 and m.pallets[0].z == 0"
"${W[@]}" PALLET_DETECTIONS 10
sleep 0.5
for i in 1 2 3 4; do kill -0 "${pids[$i]}" || { echo "process $i died"; cat "$OUT"/*.log; exit 1; }; done
kill "${pids[0]}"; sleep 0.3
cat "$OUT/forklift.log" "$OUT/forklift_absent.log"
grep -q "command refused: fork height 500 mm outside" "$OUT/forklift.log"
python3 - "$PYGEN" "$OUT/run.log" <<'P'
import sys
sys.path.insert(0, sys.argv[1])
import mbot_lcm_msgs as m
from lcm_log import events
ev = list(events(sys.argv[2]))
cmds = [ts for ts, ch, b in ev if ch == "FORKLIFT_COMMAND"]
assert len(cmds) == 3, cmds
def last_before(ch, t, typ):
    xs = [typ.decode(b) for ts, c, b in ev if c == ch and ts < t]
    assert xs, "no %s before %d" % (ch, t)
    return xs[-1]
st = last_before("FORKLIFT_STATUS", cmds[1], m.forklift_status_t)
tp = last_before("TRUE_PALLETS", cmds[1], m.pallets_t)
print("lifted: forks %.1f mm (true %.1f), pallet 1 place %d z %.3f m, fault %s" % (
    st.height_mm, tp.fork_height_mm, tp.pallets[0].place, tp.pallets[0].z, st.fault))
assert not st.fault, st.error
assert abs(st.height_mm - 30) < 2.0, st.height_mm
assert tp.pallets[0].place == 1 and tp.pallets[0].z > 0.005, (tp.pallets[0].place, tp.pallets[0].z)
st = last_before("FORKLIFT_STATUS", 1 << 62, m.forklift_status_t)
tp = last_before("TRUE_PALLETS", 1 << 62, m.pallets_t)
print("lowered: forks %.1f mm, pallet 1 place %d z %.3f, pushes %d drops %d lifts %d" % (
    st.height_mm, tp.pallets[0].place, tp.pallets[0].z, tp.pushes, tp.drops, tp.lifts))
assert abs(st.height_mm) < 2.0 and tp.pallets[0].place == 0 and tp.pallets[0].z == 0
assert tp.drops == 0 and tp.lifts == 1
ab = last_before("FORKLIFT_STATUS_ABSENT", 1 << 62, m.forklift_status_t)
assert ab.fault and "cannot open the serial port" in ab.error, ab.error
print("absent port:", ab.error)
dets = [m.pallet_detections_t.decode(b) for ts, c, b in ev if c == "PALLET_DETECTIONS"]
tags = [m.mbot_apriltag_array_t.decode(b) for ts, c, b in ev if c == "MBOT_APRILTAG_ARRAY"]
# How many frames the detector gets through depends on the machine's load (it is a 60 ms frame
# at full resolution); a speed figure belongs to bench_forklift, so only "it keeps up at all".
assert len(dets) >= 10, len(dets)
seen2 = [d for f in dets for d in f.detections if d.pallet_id == 2]
assert len(seen2) >= 0.8 * len(dets), (len(seen2), len(dets))
ex = sum(d.x_robot for d in seen2) / len(seen2); ey = sum(d.y_robot for d in seen2) / len(seen2)
print("pallet 2 seen in %d of %d frames at (%.3f, %.3f) in the robot frame (truth 2.400, 0.000)" % (len(seen2), len(dets), ex, ey))
assert abs(ex - 2.4) < 0.03 and abs(ey) < 0.03, (ex, ey)
assert any(t.tag_id == 70 for a in tags for t in a.detections), "tag 70 (pallet 2's -x face) in MBOT_APRILTAG_ARRAY"
P
echo "forklift_live: ok"
