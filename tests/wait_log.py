#!/usr/bin/env python3
"""Wait until an LCM log being written (lcm-logger flushes every 100 ms) holds COUNT events on
CHANNEL (optionally: whose decoded message satisfies --until), so a multi-process test waits for
what it needs instead of a wall-clock time that a loaded machine may not give it.

usage: wait_log.py LOG PYGEN CHANNEL COUNT [--timeout S] [--type T --until EXPR] [--after C:N] [-q]
COUNT "+N" waits for N more than the log holds when it starts.
EXPR is a Python expression over the decoded message `m` (e.g. "abs(m.height_mm - 30) < 2");
--after C:N counts only the events logged after the N-th event on channel C.
Exit 0 when seen, 1 (with what was seen) when the timeout passes first."""
import argparse, sys, time

from lcm_log import events

ap = argparse.ArgumentParser()
ap.add_argument("log"); ap.add_argument("pygen"); ap.add_argument("channel")
ap.add_argument("count", help="N, or +N: N more than the log holds now")
ap.add_argument("--timeout", type=float, default=120.0)
ap.add_argument("--type"); ap.add_argument("--until"); ap.add_argument("--after")
ap.add_argument("-q", "--quiet", action="store_true", help="print nothing (a caller that retries)")
a = ap.parse_args()
try:
    more = a.count.startswith("+")
    want = int(a.count[1:] if more else a.count)
    assert want >= 0
except (ValueError, AssertionError):
    sys.exit(f"wait_log.py: COUNT {a.count}: expected N or +N (N >= 0)")
after_ch, after_n = (a.after.rsplit(":", 1)[0], int(a.after.rsplit(":", 1)[1])) if a.after else ("", 0)
if bool(a.type) != bool(a.until):
    sys.exit("wait_log.py: --type and --until go together")
decode = None
if a.type:
    sys.path.insert(0, a.pygen)
    import mbot_lcm_msgs
    decode = getattr(mbot_lcm_msgs, a.type).decode
    cond = compile(a.until, "--until", "eval")


def count_events():
    n = seen_after = 0
    for _, ch, body in events(a.log, growing=True):
        if ch == after_ch:
            seen_after += 1
        if ch == a.channel and seen_after >= after_n:
            if decode is None or eval(cond, {}, {"m": decode(body)}):
                n += 1
    return n


start = time.monotonic()
base = count_events() if more else 0
want += base
while True:
    n = count_events()
    if n >= want:
        if not a.quiet:
            print("wait_log: %d %s events after %.1f s" % (n, a.channel, time.monotonic() - start))
        sys.exit(0)
    if time.monotonic() - start >= a.timeout:
        break
    time.sleep(0.2)
if not a.quiet:
    print("wait_log: only %d of %d %s events%s in %.1f s" % (
        n, want, a.channel, " with " + a.until if a.until else "", a.timeout))
sys.exit(1)
