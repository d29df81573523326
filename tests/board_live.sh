#!/usr/bin/env bash
# The robot through its device emulators in real time: the simulator's MBot board and RPLIDAR on
# pseudo-terminals, board_link and rplidar_driver reading them, a client spinning the robot with
# MBOT_MOTOR_COMMAND. The board's cable is pulled and put back (SIGUSR1), then the lidar's
# (SIGUSR2): each time the robot stands still within 0.5 s (the board's watchdog; board_link
# holding it while LIDAR is silent), the link is back within 2 s of the replug, the robot moves
# again, and nothing crashed. Prints the measured times.
set -euo pipefail
BIN="$1"; OUT="$2"; PYGEN="$3"; MODE="${4:-velocity}"
rm -rf "$OUT"; mkdir -p "$OUT"
source "$(dirname "$0")/processes.sh"
lcm-logger -q -c 'TRUE_POSE|MBOT_ENCODERS|LIDAR' "$OUT/run.log" & pids+=($!)
"$BIN/sim" --board-port "$OUT/board" --lidar-port "$OUT/lidar" > "$OUT/sim.log" 2>&1 & sim=$!
pids+=($sim)
for _ in $(seq 50); do [[ -e "$OUT/board" && -e "$OUT/lidar" ]] && break; sleep 0.1; done
"$BIN/board_link" --port "$OUT/board" --bus-clock --mode "$MODE" > "$OUT/board_link.log" 2>&1 &
pids+=($!); link=$!
"$BIN/rplidar_driver" --port "$OUT/lidar" > "$OUT/driver.log" 2>&1 & pids+=($!); driver=$!
"$BIN/mbot_send" --repeat 1000 drive 0 1.0 & pids+=($!)   # 50 s of commands at 20 Hz
sleep 5;   kill -USR1 "$sim"   # the board's cable out
sleep 2.5; kill -USR1 "$sim"   # and back in
sleep 4;   kill -USR2 "$sim"   # the lidar's
sleep 2.5; kill -USR2 "$sim"
sleep 5
for p in $link $driver $sim; do kill -0 "$p" || { echo "a process died"; tail "$OUT"/*.log; exit 1; }; done
kill "${pids[0]}"; sleep 0.3
grep -E "board_link|unplugged|plugged in|silent|back" "$OUT"/board_link.log "$OUT"/sim.log | cut -c1-160
python3 - "$PYGEN" "$OUT" <<'P'
import math, re, sys
sys.path.insert(0, sys.argv[1])
import mbot_lcm_msgs as m
out = sys.argv[2]
events = {}
for line in open(out + "/sim.log"):
    g = re.search(r"sim: (board|lidar) (unplugged|plugged in) at t=([0-9.]+) s", line)
    if g: events.setdefault((g.group(1), g.group(2)), []).append(float(g.group(3)))
from lcm_log import events as log_events
pose, enc, scans = [], [], []
for ts, ch, body in log_events(out + "/run.log"):
    if ch == "TRUE_POSE":
        p = m.pose_xyt_t.decode(body); pose.append((p.utime * 1e-6, p.theta))
    elif ch == "MBOT_ENCODERS": enc.append(m.mbot_encoder_t.decode(body).utime * 1e-6)
    elif ch == "LIDAR": scans.append(m.lidar_t.decode(body).utime * 1e-6)
def rate(t0, t1):  # mean |w| over [t0, t1]
    seg = [p for p in pose if t0 <= p[0] <= t1]
    if len(seg) < 2: return float("nan")
    turn = sum(abs(math.remainder(b[1] - a[1], 2 * math.pi)) for a, b in zip(seg, seg[1:]))
    return turn / (seg[-1][0] - seg[0][0])
def stopped_after(t):  # first time after t from which the robot stands for 0.5 s
    for k, (tt, _) in enumerate(pose):
        if tt >= t and rate(tt, tt + 0.5) < 0.02: return tt - t
    return float("inf")
ok = True
for dev, stream in (("board", enc), ("lidar", scans)):
    out_t, in_t = events[(dev, "unplugged")][0], events[(dev, "plugged in")][0]
    before = rate(out_t - 1.0, out_t)
    stop = stopped_after(out_t)
    back = min([t for t in stream if t > in_t], default=float("inf")) - in_t
    moving = rate(in_t + 2.5, in_t + 3.5)
    print("%s: turning at %.2f rad/s; unplugged at %.2f s: stood still after %.3f s; plugged in "
          "at %.2f s: link back after %.3f s; turning again at %.2f rad/s" % (
              dev, before, out_t, stop, in_t, back, moving))
    ok &= before > 0.5 and stop <= 0.5 and back <= 2.0 and moving > 0.5  # scrub: < 1 rad/s
sys.exit(0 if ok else 1)
P
echo "board_live: ok"
