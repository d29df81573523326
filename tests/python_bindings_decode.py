#!/usr/bin/env python3
"""The Python bindings lcm-gen made at build time decode every course message in the BotLab logs
(fingerprints checked by the generated decode()). The log is read with lcm_log.py (Debian 12 ships no
Python LCM module)."""
import sys

from lcm_log import events

sys.path.insert(0, sys.argv[1])  # build/<type>/gen/python
import mbot_lcm_msgs as m  # noqa: E402

TYPES = {
    "LIDAR": m.lidar_t, "ODOMETRY": m.odometry_t, "MBOT_ENCODERS": m.mbot_encoder_t,
    "MBOT_IMU": m.mbot_imu_t, "MBOT_MOTOR_COMMAND": m.mbot_motor_command_t, "TRUE_POSE": m.pose_xyt_t,
    "SLAM_POSE": m.pose_xyt_t, "SLAM_MAP": m.occupancy_grid_t, "SLAM_PARTICLES": m.particles_t,
    "MBOT_TIMESYNC": m.timestamp_t, "CONTROLLER_PATH": m.robot_path_t, "PATH_RECIEVED": m.message_received_t,
}


total = 0
for log in sys.argv[2:]:
    counts = {}
    for _, ch, payload in events(log):
        t = TYPES.get(ch)
        if t is None:
            continue
        msg = t.decode(payload)  # raises ValueError on a fingerprint mismatch
        if ch == "LIDAR":
            assert msg.num_ranges == len(msg.ranges)
        counts[ch] = counts.get(ch, 0) + 1
    missing = [c for c in ("LIDAR", "ODOMETRY", "MBOT_ENCODERS", "MBOT_IMU", "MBOT_MOTOR_COMMAND",
                           "TRUE_POSE", "SLAM_POSE", "SLAM_MAP", "SLAM_PARTICLES") if c not in counts]
    assert not missing, f"{log}: no messages on {missing}"
    total += sum(counts.values())
    print(log, counts)
# and a round trip of one of our own types
w = m.mbot_wheel_pwm_t()
w.utime, w.left_pwm, w.right_pwm = 5, 0.25, -0.5
r = m.mbot_wheel_pwm_t.decode(w.encode())
assert (r.utime, r.left_pwm, r.right_pwm) == (5, 0.25, -0.5)
print(f"{total} messages decoded with the generated Python bindings")
