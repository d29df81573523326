#!/usr/bin/env bash
# pallet_detector --device: a camera missing at the start, then there, then gone (an image
# sequence ends as an unplugged camera stops delivering), then back. The detector keeps running,
# says the camera's absence, opens it again each time it is back and processes frames after
# each return; the first open comes within 2 s of the camera appearing; never an exit.
set -uo pipefail
BIN="$1"; TMP="$(mktemp -d)"; trap 'rm -rf "$TMP"' EXIT
export LCM_DEFAULT_URL=memq://
"$BIN/pallet_detector" --device "$TMP/f%02d.pgm" > "$TMP/log" 2>&1 &
pid=$!
sleep 1.5  # no camera yet
python3 - "$TMP" <<'P'
import sys
w, h = 1280, 720  # the default camera's size
for i in range(3):
    with open(f"{sys.argv[1]}/f{i:02d}.pgm", "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, h) + bytes([128]) * (w * h))
P
appeared=$(date +%s.%N)
sleep 4
kill -0 "$pid" || { echo "FAIL: pallet_detector exited"; cat "$TMP/log"; exit 1; }
kill -INT "$pid"; wait "$pid"; rc=$?
cat "$TMP/log"
python3 - "$TMP/log" "$rc" "$appeared" <<'P'
import datetime, re, sys
log, rc, appeared = open(sys.argv[1]).read(), int(sys.argv[2]), float(sys.argv[3])
opens = [l for l in log.splitlines() if l.endswith(" open")]
missing = log.count("cannot open camera")
gone = log.count("opening it again")
frames = int(re.search(r"pallet_detector: (\d+) frames", log).group(1))
first = datetime.datetime.strptime(opens[0][1:24], "%Y-%m-%d %H:%M:%S.%f").timestamp() if opens else 1e18
print(f"exit {rc}; camera missing said {missing} time(s); opened {len(opens)} times, "
      f"the first {first - appeared:.2f} s after it appeared; gone {gone} times; {frames} frames")
ok = rc == 0 and missing >= 1 and len(opens) >= 2 and gone >= 1 and frames >= 6 and \
    first - appeared <= 2.0
print("ok" if ok else "FAIL")
sys.exit(0 if ok else 1)
P
