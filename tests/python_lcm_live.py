#!/usr/bin/env python3
"""The generated Python types work live with the `lcm` package from PyPI (1.5.x; ./mbot setup
installs it into build/python-lcm): subscribe to the simulated robot's ODOMETRY and TRUE_POSE,
publish MBOT_MOTOR_COMMAND, and the robot drives. What docs/viewer.md shows students.
usage: python_lcm_live.py GEN_PYTHON_DIR LCM_MODULE_DIR  (with sim + firmware on the bus)
Exits 77 (ctest: skipped) when the lcm module is not installed, saying why."""
import sys
import time

sys.path.insert(0, sys.argv[1])  # build/<type>/gen/python: the lcm-gen bindings
sys.path.insert(0, sys.argv[2])  # build/python-lcm: pip install --target (./mbot setup)
try:
    import lcm
except ImportError:
    print("python_lcm_live: no `lcm` module (./mbot setup installs it from PyPI into "
          f"{sys.argv[2]}; was PyPI reachable?)")
    sys.exit(77)
import mbot_lcm_msgs as m  # noqa: E402

lc = lcm.LCM()
seen = {"ODOMETRY": [], "TRUE_POSE": []}


def on_pose(channel, data):
    msg = (m.odometry_t if channel == "ODOMETRY" else m.pose_xyt_t).decode(data)
    seen[channel].append((msg.utime, msg.x, msg.y, msg.theta))


lc.subscribe("ODOMETRY", on_pose)
lc.subscribe("TRUE_POSE", on_pose)
end = time.time() + 10
while time.time() < end and not (seen["ODOMETRY"] and seen["TRUE_POSE"]):
    lc.handle_timeout(100)
if not seen["ODOMETRY"] or not seen["TRUE_POSE"]:
    sys.exit(f"python_lcm_live: FAIL: nothing on ODOMETRY / TRUE_POSE in 10 s ({ {k: len(v) for k, v in seen.items()} })")
settle = time.time() + 1.5  # the controller's stop commands at its start (idle_command_s)
while time.time() < settle:
    lc.handle_timeout(50)
x0 = seen["TRUE_POSE"][-1][1]
cmd = m.mbot_motor_command_t()
t_end = time.time() + 1.5
while time.time() < t_end:  # 0.2 m/s for 1.5 s, at 20 Hz (the firmware's watchdog wants them)
    cmd.utime, cmd.trans_v, cmd.angular_v = seen["ODOMETRY"][-1][0], 0.2, 0.0
    lc.publish("MBOT_MOTOR_COMMAND", cmd.encode())
    stop = time.time() + 0.05
    while time.time() < stop:
        lc.handle_timeout(10)
cmd.trans_v = 0.0
lc.publish("MBOT_MOTOR_COMMAND", cmd.encode())
moved = seen["TRUE_POSE"][-1][1] - x0
import importlib.metadata  # noqa: E402

ver = next((d.version for d in importlib.metadata.distributions(path=[sys.argv[2]])
            if d.metadata["Name"] == "lcm"), "(not from pip)")
print(f"python_lcm_live: lcm {ver} from {lcm.__file__}: "
      f"{len(seen['ODOMETRY'])} ODOMETRY, {len(seen['TRUE_POSE'])} TRUE_POSE decoded; "
      f"0.2 m/s for 1.5 s drove the robot {moved:.3f} m")
if not 0.15 < moved < 0.45:
    sys.exit("python_lcm_live: FAIL: the robot did not drive as commanded")
