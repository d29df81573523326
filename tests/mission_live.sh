#!/usr/bin/env bash
# Task 2 (config/tasks/task2_deliver.toml, seed 1) with every process over LCM, in lockstep, as
# `./mbot mission` runs it (config/launch/mission.toml): the simulator with its camera and servo
# bus, the firmware, SLAM (global localization on the given map), the pallet detector, the
# forklift driver on the pseudo-terminal and the mission process. The mission must succeed, its
# report carry the issue's keys, and MISSION_STATUS go through the task's states in order with
# the pallet it knows delivered at the end.
set -euo pipefail
BIN="$1"; OUT="$2"; PYGEN="$3"; SRC="$4"
source "$(dirname "$0")/run_mission.sh"
run_mission "$SRC/config/tasks/task2_deliver.toml" mission_live
python3 - "$PYGEN" "$OUT" <<'P'
import json, sys
sys.path.insert(0, sys.argv[1])
import mbot_lcm_msgs as m
out = sys.argv[2]
r = json.load(open(out + "/report.json"))
for k in ["task", "world", "seed", "success", "time_s", "delivered", "stacked", "collisions",
          "pushes", "drops", "home_err_m", "placement_err_m", "failure"]:
    assert k in r, "report.json lacks " + k
assert r["success"] and r["task"] == 2 and r["delivered"] == 1 and r["collisions"] == 0, r
assert r["placement_err_m"] <= 0.15, r["placement_err_m"]
from lcm_log import events
st = [m.mission_status_t.decode(body) for _, _, body in events(out + "/status.lcmlog")]
states = []
for s in st:
    if not states or states[-1] != s.state: states.append(s.state)
print("MISSION_STATUS: %d messages, states %s" % (len(st), " > ".join(states)))
order = ["localize", "search", "approach", "pick", "carry", "place", "back_out", "done"]
k = 0
for s in states:
    if k < len(order) and s == order[k]: k += 1
assert k == len(order), "the states in order: %s" % states
last = st[-1]
assert last.state == "done" and last.delivered == 1 and any(p.delivered for p in last.pallets), last.state
assert any(s.num_plan > 0 for s in st), "a plan on MISSION_STATUS"
print("report: success in %.1f s, placement error %.3f m" % (r["time_s"], r["placement_err_m"]))
P
[[ -s "$OUT/map.png" && -s "$OUT/status.log" ]]
echo "mission_live: ok"
