#!/usr/bin/env python3
"""./mbot eval board-timing: the board link's timing under the full stack's load, in real time
(config/launch/sim_devices_realtime.toml: the explore mission through the device emulators,
not lockstep). Runs it for --seconds, then stops it and reads what board_link and the simulated
board measured: the latency from a command's stamp (board_link writing it) to the board applying
it, and in pwm mode the periods of the wheel loop on the host (on its own timer), how fresh the
readings it steps on are, and how late they arrive. Exits 1 on a missed target:
latency p99 <= 5 ms; wheel loop jitter p99 <= 2 ms (pwm mode)."""
import argparse
import json
import os
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=120)
    ap.add_argument("--mode", default="pwm", choices=["velocity", "pwm"])
    ap.add_argument("--rt-priority", type=int, default=50,
                    help="SCHED_FIFO priority of board_link and the simulated board (0: none)")
    ap.add_argument("--nice", type=int, default=10, help="slam's and exploration's niceness")
    ap.add_argument("--out", default="out/eval_board_timing")
    ap.add_argument("--json", default="")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "release", "bin"))
    a = ap.parse_args()
    out = os.path.join(a.out, a.mode)
    for f in ("board_stats.json", "board_timing.json"):
        if os.path.exists(os.path.join(out, f)):
            os.remove(os.path.join(out, f))
    os.makedirs(out, exist_ok=True)
    cmd = [sys.executable, os.path.join(ROOT, "scripts", "launch.py"),
           os.path.join(ROOT, "config", "launch", "sim_devices_realtime.toml"), "--bin", a.bin,
           "--set", f"out={out}", "--set", f"mode={a.mode}", "--set", f"rt={a.rt_priority}",
           "--set", f"nice={a.nice}"]
    print(f"board-timing: the explore mission in real time for {a.seconds:.0f} s ({a.mode} mode), "
          f"log in {out}/launch.log", flush=True)
    with open(os.path.join(out, "launch.log"), "w") as log:
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
        t0 = time.time()
        while p.poll() is None and time.time() - t0 < a.seconds:
            time.sleep(1)
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
            p.wait(timeout=30)
    load = os.getloadavg()
    res = {"mode": a.mode, "seconds": a.seconds, "rt_priority": a.rt_priority, "nice": a.nice, "load_average_1min": load[0],
           "cpus": os.cpu_count()}
    ok = True
    try:
        with open(os.path.join(out, "board_stats.json")) as f:
            res["latency"] = json.load(f)
        lat = res["latency"]
        print("command to the board (board_link's stamp to applied): %d commands, p50 %.2f ms, "
              "p99 %.2f ms, max %.2f ms (target p99 <= 5 ms)" % (
                  lat["commands"], lat["latency_p50_us"] / 1e3, lat["latency_p99_us"] / 1e3,
                  lat["latency_max_us"] / 1e3))
        ok &= lat["commands"] > 0 and lat["latency_p99_us"] <= 5000
        print("the emulated board's own tick timing (the simulator's): jitter p50 %.3f ms, p99 "
              "%.3f ms, max %.2f ms" % (lat["board_tick_jitter_p50_us"] / 1e3,
                                       lat["board_tick_jitter_p99_us"] / 1e3,
                                       lat["board_tick_jitter_max_us"] / 1e3))
    except (OSError, json.JSONDecodeError, KeyError) as e:
        print(f"board-timing: no latency measured ({e})")
        ok = False
    if a.mode == "pwm":
        try:
            with open(os.path.join(out, "board_timing.json")) as f:
                res["wheel_loop"] = json.load(f)
            t = res["wheel_loop"]
            print("wheel loop on the host: %d periods, median %.2f ms, jitter p50 %.3f ms, p99 "
                  "%.3f ms, max %.2f ms (target p99 <= 2 ms)" % (
                      t["periods"], t["median_period_us"] / 1e3, t["jitter_p50_us"] / 1e3,
                      t["jitter_p99_us"] / 1e3, t["jitter_max_us"] / 1e3))
            print("  on its own timer: %d missed deadlines; steps on a new reading %d, holding the "
                  "last duty %d, stopping %d; a reading's age at its step p50 %.2f ms, p99 %.2f ms, "
                  "max %.2f ms; the readings' arrivals: jitter p50 %.3f ms, p99 %.3f ms, max "
                  "%.2f ms" % (t["missed_deadlines"], t["fresh_steps"], t["held_steps"],
                               t["stopped_steps"], t["reading_age_p50_us"] / 1e3,
                               t["reading_age_p99_us"] / 1e3, t["reading_age_max_us"] / 1e3,
                               t["arrival_jitter_p50_us"] / 1e3, t["arrival_jitter_p99_us"] / 1e3,
                               t["arrival_jitter_max_us"] / 1e3))
            ok &= t["periods"] > 0 and t["jitter_p99_us"] <= 2000
        except (OSError, json.JSONDecodeError, KeyError) as e:
            print(f"board-timing: no loop timing ({e})")
            ok = False
    print(f"load average {load[0]:.2f} on {os.cpu_count()} cpus -> " + ("PASS" if ok else "MISS"))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
