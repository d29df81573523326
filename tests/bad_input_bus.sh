#!/usr/bin/env bash
# Bad input on the bus: garbage bytes, wrong types, truncated messages and NaN/inf values on every
# channel the processes subscribe to. Every process must survive, log the drops, and the robot
# must still drive the square afterwards.
set -euo pipefail
BIN="$1"; OUT="$2"
rm -rf "$OUT"; mkdir -p "$OUT"
source "$(dirname "$0")/processes.sh"
"$BIN/sim" --speed 4 > "$OUT/sim.log" 2>&1 & pids+=($!)
"$BIN/mbot_firmware" > "$OUT/firmware.log" 2>&1 & pids+=($!)
"$BIN/motion_controller" --max-v 0.3 > "$OUT/controller.log" 2>&1 & pids+=($!)
"$BIN/slam" > "$OUT/slam.log" 2>&1 & pids+=($!)
# Every process subscribed before the flood (a fixed sleep was too short under load or ASan).
for pair in "sim.log:sim: world" "firmware.log:firmware: running" "controller.log:controller:" \
            "slam.log:slam: full mode"; do
  for _ in $(seq 300); do grep -q "${pair#*:}" "$OUT/${pair%%:*}" && break; sleep 0.1; done
done
sleep 0.3
"$BIN/mbot_inject" MBOT_ENCODERS MBOT_IMU MBOT_MOTOR_COMMAND MBOT_WHEEL_PWM CONTROLLER_PATH ODOMETRY \
  SLAM_POSE MBOT_TIMESYNC RESET_ODOMETRY SIM_ACK LIDAR SLAM_MODE
for p in "${pids[@]}"; do kill -0 "$p" || { echo "a process died under bad input"; cat "$OUT"/*.log; exit 1; }; done
grep -q "dropping undecodable message on MBOT_ENCODERS" "$OUT/firmware.log"
grep -q "dropping undecodable message on MBOT_WHEEL_PWM" "$OUT/sim.log"
grep -q "dropping undecodable message on CONTROLLER_PATH" "$OUT/controller.log"
grep -q "non-finite motor command" "$OUT/firmware.log"
grep -q "dropping undecodable message on LIDAR" "$OUT/slam.log"
"$BIN/mbot_demo" --loops 1 --out "$OUT" --timeout 200
for p in "${pids[@]}"; do kill -0 "$p" || { echo "a process died"; exit 1; }; done
echo "bad_input_bus: ok"
