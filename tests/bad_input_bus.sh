#!/usr/bin/env bash
# Bad input on the bus: garbage bytes, wrong types, truncated messages and NaN/inf values on every
# channel the processes subscribe to. Every process must survive, log the drops, and the robot
# must still drive the square afterwards.
set -euo pipefail
BIN="$1"; OUT="$2"
rm -rf "$OUT"; mkdir -p "$OUT"
source "$(dirname "$0")/processes.sh"
# Each process says what it dropped once it has read it: a slow one reads the flood seconds later,
# so each line is waited for.
said() {  # said LOG TEXT: TEXT in LOG within 60 s
  for _ in $(seq 600); do grep -q "$2" "$OUT/$1" && return 0; sleep 0.1; done
  echo "not in $1 after 60 s: $2"; tail -5 "$OUT/$1"; return 1
}
# Everything in lockstep (the simulator waits for each process's SIM_ACK), so a slow build (the
# Debug ASan one: about a second per scan in slam) drives the same square as a fast one; in real
# time the ASan square hit walls with no bad input involved (5-11 collisions). The simulator holds
# t = 0 until the demo, started after the flood, acknowledges it: the robot stands during the flood.
# slam's bad scans first, before the simulator publishes scans that would queue ahead of them.
"$BIN/slam" --lockstep slam > "$OUT/slam.log" 2>&1 & pids+=($!)
for _ in $(seq 300); do grep -q "slam: full mode" "$OUT/slam.log" && break; sleep 0.1; done
"$BIN/mbot_inject" LIDAR > /dev/null
said slam.log "dropping undecodable message on LIDAR"
"$BIN/sim" --lockstep firmware,controller,slam,demo > "$OUT/sim.log" 2>&1 & pids+=($!)
"$BIN/mbot_firmware" --lockstep firmware > "$OUT/firmware.log" 2>&1 & pids+=($!)
"$BIN/motion_controller" --lockstep controller --max-v 0.3 > "$OUT/controller.log" 2>&1 & pids+=($!)
# Every process subscribed before the flood (a fixed sleep was too short under load or ASan).
for pair in "sim.log:sim: world" "firmware.log:firmware: running" "controller.log:controller:" \
            "slam.log:slam: full mode"; do
  for _ in $(seq 300); do grep -q "${pair#*:}" "$OUT/${pair%%:*}" && break; sleep 0.1; done
done
sleep 0.3
"$BIN/mbot_inject" MBOT_ENCODERS MBOT_IMU MBOT_MOTOR_COMMAND MBOT_WHEEL_PWM CONTROLLER_PATH ODOMETRY \
  SLAM_POSE MBOT_TIMESYNC RESET_ODOMETRY SIM_ACK LIDAR SLAM_MODE
for p in "${pids[@]}"; do kill -0 "$p" || { echo "a process died under bad input"; cat "$OUT"/*.log; exit 1; }; done
said firmware.log "dropping undecodable message on MBOT_ENCODERS"
said sim.log "dropping undecodable message on MBOT_WHEEL_PWM"
said controller.log "dropping undecodable message on CONTROLLER_PATH"
said firmware.log "non-finite motor command"
"$BIN/mbot_demo" --lockstep demo --loops 1 --out "$OUT" --timeout 200
for p in "${pids[@]}"; do kill -0 "$p" || { echo "a process died"; exit 1; }; done
echo "bad_input_bus: ok"
