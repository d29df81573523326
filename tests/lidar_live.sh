#!/usr/bin/env bash
# The simulator's lidar as an RPLIDAR A1 on a pseudo-terminal (sim --lidar-port) and the
# rplidar_driver process reading it: LIDAR at the lidar's rate with the simulator's beams; the
# simulator stops (the lidar unplugged) and comes back: the driver says so, reopens the port and
# publishes again; nothing crashes.
set -euo pipefail
BIN="$1"; OUT="$2"; PYGEN="$3"
rm -rf "$OUT"; mkdir -p "$OUT"
source "$(dirname "$0")/processes.sh"
lcm-logger -q -c LIDAR "$OUT/run.log" & pids+=($!)
"$BIN/sim" --lidar-port "$OUT/lidar" > "$OUT/sim.log" 2>&1 & sim=$!; pids+=($sim)
for _ in $(seq 50); do [[ -e "$OUT/lidar" ]] && break; sleep 0.1; done
"$BIN/rplidar_driver" --port "$OUT/lidar" > "$OUT/driver.log" 2>&1 & pids+=($!)
# Waits for scans in the log, not fixed sleeps: a slow build (Debug ASan beside the unit tests)
# took seconds longer to start and to reconnect. lcm-logger writes an event out when the next
# one arrives, so a count in the log lags the bus by one scan (17 for 16 after the replug).
W=(python3 "$(dirname "$0")/wait_log.py" "$OUT/run.log" "$PYGEN")
wait_scans() {  # wait_scans COUNT: COUNT (N or +N) scans in the log within 30 s
  "${W[@]}" LIDAR "$1" --timeout 30 || { cat "$OUT/driver.log"; return 1; }
}
wait_scans 16
kill "$sim"; wait "$sim" 2>/dev/null || true   # unplugged
sleep 2.5
"$BIN/sim" --lidar-port "$OUT/lidar" > "$OUT/sim2.log" 2>&1 & pids+=($!)
wait_scans +17
kill -0 "${pids[2]}" || { echo "the driver died"; cat "$OUT"/*.log; exit 1; }
kill "${pids[0]}"; sleep 0.3
cat "$OUT/driver.log"
grep -q "model 0x18 (A1), firmware 1.16, hardware 7, standard scans" "$OUT/driver.log"
grep -q "starting again\|cannot open\|No such file\|Input/output error" "$OUT/driver.log"
python3 - "$PYGEN" "$OUT/run.log" <<'P'
import math, sys
sys.path.insert(0, sys.argv[1])
import mbot_lcm_msgs as m
from lcm_log import events
scans = [(ts, m.lidar_t.decode(body)) for ts, _, body in events(sys.argv[2])]
gaps = [b[0] - a[0] for a, b in zip(scans, scans[1:])]
unplug = max(range(len(gaps)), key=gaps.__getitem__)
assert gaps[unplug] > 1.5e6, "the unplugged time shows as a gap"
steady = sorted(g for i, g in enumerate(gaps) if i != unplug)
assert steady[len(steady) // 2] <= 0.2e6, "median %.3f s between scans (the lidar's rate: < 0.2 s)" % (
    steady[len(steady) // 2] * 1e-6)
after = scans[unplug + 1:]
assert len(after) >= 16, "scans again after the lidar came back: %d" % len(after)
for ts, s in scans[2:]:
    assert s.num_ranges > 250, s.num_ranges
    assert all(0.15 <= r <= 12 for r in s.ranges)
    assert all(0 <= t < 2 * math.pi + 1e-6 for t in s.thetas)
    assert list(s.times) == sorted(s.times) and s.times[-1] - s.times[0] > 80000
print("%d scans, %.0f beams each on average; %d after the lidar came back" % (
    len(scans), sum(s.num_ranges for _, s in scans) / len(scans), len(after)))
P
echo "lidar_live: ok"
