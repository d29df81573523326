#!/usr/bin/env bash
# motion_planning_server on the bus: requests before a map, a good request on a course map, goals in
# a wall / outside the map / not finite, a malformed map message and a map that changes size. Each
# request gets a PLANNER_STATUS with the reason; good ones a CONTROLLER_PATH; the server survives.
set -euo pipefail
BIN="$1"; OUT="$2"; PYGEN="$3"; SHARED="$4"
rm -rf "$OUT"; mkdir -p "$OUT"
source "$(dirname "$0")/processes.sh"
lcm-logger -q "$OUT/run.log" & pids+=($!)
"$BIN/motion_planning_server" --robot-radius 0.10 > "$OUT/server.log" 2>&1 & pids+=($!)
# The server subscribed (its first line) before the first request: a fixed sleep was once too short.
said() {  # said TEXT: TEXT in the server's log within 60 s
  for _ in $(seq 600); do grep -q "$1" "$OUT/server.log" && return 0; sleep 0.1; done
  echo "not in server.log after 60 s: $1"; cat "$OUT/server.log"; return 1
}
said "planner: robot radius"
# The logger subscribed too (it says nothing): a probe on a channel of its own, sent until it is in
# the log. Under load a logger still starting missed the first request. lcm-logger writes out what
# it holds only when the next event arrives (100 ms after the last write), so each try sends one.
W=(python3 "$(dirname "$0")/wait_log.py" "$OUT/run.log" "$PYGEN")
probe() {  # probe WAIT_ARGS...: sends probes until the log holds what WAIT_ARGS wait for (60 s)
  for _ in $(seq 120); do
    "$BIN/mbot_send" --channel LOGGER_PROBE pose 0 0 0; "${W[@]}" "$@" --timeout 0.5 -q && return 0
  done
  echo "not in the log after 60 s of probes: $*"; return 1
}
probe LOGGER_PROBE 1
S="$BIN/mbot_send"
step() { "$S" "$@"; sleep 0.3; }
step --utime 1 goal 1 1                                    # no map yet
step map "$SHARED/data/botlab/astar/maze.map"
step --utime 2 goal -1.4 1.9                               # no pose yet
step pose 0 0 0
step --utime 3 goal -1.4 1.9                               # ok (the course's first maze query)
step --utime 4 goal 20 20                                  # outside the map
step --utime 5 goal nan 1                                  # not finite
step bad-map                                               # rejected, previous map kept
step --utime 6 goal -0.28 0.62                             # ok
step map "$SHARED/data/botlab/astar/empty.map"             # another map (maybe another size)
step --utime 7 goal 1.0 1.0                                # ok
step map "$SHARED/data/botlab/astar/filled.map"
step --utime 8 goal 1.0 1.0                                # start and goal blocked
said "start is in collision"  # the last request answered (a slow build answers later)
kill -0 "${pids[1]}" || { echo "planner died"; cat "$OUT/server.log"; exit 1; }
# The last status in the log too before it is read (a fixed 0.3 s was a guess); probes flush it.
probe PLANNER_STATUS 1 --type planner_status_t --until "m.request_utime == 8"
kill "${pids[0]}"; sleep 0.3
cat "$OUT/server.log"
python3 - "$PYGEN" "$OUT/run.log" <<'P'
import sys
sys.path.insert(0, sys.argv[1])
import mbot_lcm_msgs as m
from lcm_log import events
st = {}; paths = []
for _, ch, body in events(sys.argv[2]):
    if ch == "PLANNER_STATUS":
        s = m.planner_status_t.decode(body); st[s.request_utime] = s
    elif ch == "CONTROLLER_PATH":
        paths.append(m.robot_path_t.decode(body))
for k in sorted(st): print(k, st[k].found, st[k].reason, st[k].path_length, "%.2f ms" % st[k].plan_ms, "clearance %.3f" % st[k].min_clearance_m)
expect = {1: "no map yet", 2: "no pose yet", 3: "ok", 4: "goal outside the map", 5: "goal is not finite",
          6: "ok", 7: "ok", 8: "in collision"}
for k, want in expect.items():
    assert k in st, "no PLANNER_STATUS for request %d" % k
    assert want in st[k].reason, (k, st[k].reason, want)
    assert st[k].found == (want == "ok"), k
assert len(paths) == 3, len(paths)
for p in paths:
    assert p.path_length >= 2 and p.path[0].x == 0 and p.path[0].y == 0, "path must start at the robot"
assert abs(paths[0].path[-1].x + 1.4) < 1e-6 and abs(paths[0].path[-1].y - 1.9) < 1e-6
assert st[3].min_clearance_m >= 0.10 - 1e-6, st[3].min_clearance_m
P
grep -q "map message: 7 cells for 10 x 10" "$OUT/server.log"
echo "planning_server: ok"
