#!/usr/bin/env bash
# Task 3 (config/tasks/task3_simple_room.toml, seed 1) with every process over LCM, in lockstep,
# as `./mbot mission` runs it (config/launch/mission.toml): the mission process explores (full
# SLAM from an empty map) and comes home. It must succeed with the report's keys and coverage,
# and MISSION_STATUS go explore > done.
set -euo pipefail
BIN="$1"; OUT="$2"; PYGEN="$3"; SRC="$4"
source "$(dirname "$0")/run_mission.sh"
run_mission "$SRC/config/tasks/task3_simple_room.toml" mission_live_explore
python3 - "$PYGEN" "$OUT" <<'P'
import json, sys
sys.path.insert(0, sys.argv[1])
import mbot_lcm_msgs as m
out = sys.argv[2]
r = json.load(open(out + "/report.json"))
for k in ["task", "world", "seed", "success", "time_s", "delivered", "stacked", "collisions",
          "pushes", "drops", "home_err_m", "placement_err_m", "failure", "coverage"]:
    assert k in r, "report.json lacks " + k
assert r["success"] and r["task"] == 3 and r["collisions"] == 0, r
assert r["coverage"] >= 0.98 and r["home_err_m"] <= 0.05, r
from lcm_log import events
st = [m.mission_status_t.decode(body) for _, _, body in events(out + "/status.lcmlog")]
states = []
for s in st:
    if not states or states[-1] != s.state: states.append(s.state)
print("MISSION_STATUS: %d messages, states %s" % (len(st), " > ".join(states)))
assert states == ["explore", "done"], states
assert any(s.num_plan > 0 for s in st), "the exploration's plan on MISSION_STATUS"
log = open(out + "/status.log").read()
assert "exploration: " in log, "the exploration's decisions in status.log"
print("report: success in %.1f s, coverage %.3f, home error %.3f m" %
      (r["time_s"], r["coverage"], r["home_err_m"]))
P
[[ -s "$OUT/map.png" ]]
echo "mission_live_explore: ok"
