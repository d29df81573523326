#!/usr/bin/env bash
# lcm-spy decodes every one of our channels (./mbot spy: lcm-spy with build/java/mbot_lcmtypes.jar on
# its class path): lcm-spy itself on a virtual display (xvfb-run, tests/SpyShot.java) lists the
# running stack's channels (config/launch/view_sim.toml, a goal and a fork command sent) each with
# its decoded type (screenshot OUT/lcm_spy.png); lcm-spy's type database (tests/SpyDecode.java)
# finds every type of ours by its fingerprint and decodes every event of a log lcm-logger recorded
# meanwhile, and of the course's two logs.
# usage: spy_decode.sh BIN_DIR JAVA_DIR OUT_DIR SHARED_DIR  (in a private network namespace)
set -euo pipefail
B="$1"; J="$2"; O="$3"; S="$4"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
rm -rf "$O"; mkdir -p "$O"
CP="/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$J/mbot_lcmtypes.jar"
# lcm-spy as ./mbot spy starts it (scripts/LcmSpy.java: a receive buffer that holds a SLAM_MAP)
javac -cp "$CP" -d "$O/classes" "$ROOT/scripts/LcmSpy.java"
lcm-logger --quiet "$O/stack.log" > "$O/logger.out" 2>&1 &
LOGGER=$!
python3 "$ROOT/scripts/launch.py" "$ROOT/config/launch/view_sim.toml" --bin "$B" --set port=8780 \
  > "$O/launch.log" 2>&1 &
L=$!
sleep 2
# a goal and a fork command every half second while lcm-spy listens (it may take seconds to start)
( for _ in $(seq 60); do "$B/mbot_send" goal 0.3 0.0; "$B/mbot_send" forks carry; sleep 0.5; done ) &
SENDER=$!
trap 'kill $SENDER 2>/dev/null || true; kill -INT $L $LOGGER 2>/dev/null || true' EXIT
xvfb-run -a -s "-screen 0 1280x800x24" java -Djava.net.preferIPv4Stack=true \
  -cp "$CP:$O/classes" \
  "$ROOT/tests/SpyShot.java" "$O/lcm_spy.png" 30 LIDAR ODOMETRY TRUE_POSE SLAM_POSE SLAM_MAP \
  SLAM_PARTICLES SLAM_STATUS MBOT_IMU MBOT_ENCODERS MBOT_FIRMWARE_STATUS MBOT_WHEEL_SPEEDS \
  MBOT_MOTOR_COMMAND TRUE_PALLETS PATH_REQUEST PLANNER_STATUS CONTROLLER_PATH FORKLIFT_COMMAND \
  2> >(grep -v "^ClassDiscoverer\|^ *jar:\|^ *class:" >&2)
kill $SENDER 2>/dev/null || true
kill -INT $L; wait $L || true
kill -INT $LOGGER; wait $LOGGER || true
java -cp "$CP" "$ROOT/tests/SpyDecode.java" "$J/mbot_lcmtypes.jar" "$O/stack.log" \
  "$S/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log" "$S/data/botlab/logs/sweep_convex_10mx10m_5cm.log" \
  2> >(grep -v "^ClassDiscoverer\|^ *jar:\|^ *class:" >&2)
