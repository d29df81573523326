#!/usr/bin/python3
"""./mbot eval viewer: the browser viewer during a live explore mission at 1x real time
(config/launch/explore_realtime.toml: every process on its own clock, as on a robot) with mbot_viewer
and one page open in headless Chromium, for --seconds. Measures and prints (--json F):
  - the viewer process's CPU, percent of one core (target <= 10);
  - the bus-to-page latency, from the viewer's receipt of a message to the page's handler, same
    computer's clock (target p95 <= 50 ms);
  - the bandwidth to the page by kind, and the map's changes beside what whole maps would cost;
  - the page's frame rate (map, SLAM's particles, the scan).
Exits 1 on a missed target. Runs with /usr/bin/python3 (Debian's python3-selenium)."""
import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from headless_browser import FPS_JS, browser, wait_js  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TICK = os.sysconf("SC_CLK_TCK")


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK  # utime + stime


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/release/bin"))
    ap.add_argument("--seconds", type=float, default=120.0, help="of the mission watched")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--port", type=int, default=8790)
    ap.add_argument("--out", default=os.path.join(ROOT, "out/eval_viewer"))
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--report-only", action="store_true",
                    help="print the figures, exit 0 whatever they are (ctest: speed is not asserted there)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    mission = subprocess.Popen(
        ["python3", os.path.join(ROOT, "scripts/launch.py"),
         os.path.join(ROOT, "config/launch/explore_realtime.toml"), "--bin", a.bin,
         "--set", f"seed={a.seed}", "--set", f"out={a.out}/mission"],
        stdout=open(os.path.join(a.out, "mission.log"), "w"), stderr=subprocess.STDOUT)
    viewer = subprocess.Popen([os.path.join(a.bin, "mbot_viewer"), "--port", str(a.port)],
                              stdout=open(os.path.join(a.out, "viewer.log"), "w"), stderr=subprocess.STDOUT)
    d = None
    try:
        d = browser()
        for _ in range(100):
            try:
                d.get(f"http://127.0.0.1:{a.port}/")
                break
            except Exception:
                time.sleep(0.1)
        if not wait_js(d, "viewer.connected && viewer.map && viewer.poses.SLAM_POSE", 30):
            print("eval viewer: FAIL: the page never showed the map and the SLAM pose")
            return 1
        d.execute_script("viewer.latency = []")
        c0, t0 = cpu_s(viewer.pid), time.time()
        print(f"eval viewer: watching the explore mission for {a.seconds:.0f} s", flush=True)
        fps = []
        while time.time() - t0 < a.seconds:
            fps.append(d.execute_async_script(FPS_JS, 2))
            if mission.poll() is not None:
                break
        wall = time.time() - t0
        cpu = 100.0 * (cpu_s(viewer.pid) - c0) / wall
        lat = sorted(d.execute_script("return viewer.latency"))
        sent = d.execute_script("return viewer.sentBytes")
        maps = d.execute_script("return [viewer.mapMessages, viewer.wholeMapBytes]")
        d.save_screenshot(os.path.join(a.out, "viewer.png"))
    finally:
        if d:
            d.quit()
        for p in (viewer, mission):
            p.send_signal(2)
        for p in (viewer, mission):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
    total = sum(sent.values())
    r = {
        "seconds": round(wall, 1),
        "viewer_cpu_percent": round(cpu, 2),
        "latency_ms": {"n": len(lat), "median": lat[len(lat) // 2], "p95": lat[int(0.95 * (len(lat) - 1))],
                       "max": lat[-1]},
        "fps": {"mean": round(sum(f[0] for f in fps) / len(fps), 1), "min": round(min(f[0] for f in fps), 1),
                "longest_frame_ms": round(max(f[1] for f in fps), 1)},
        "bytes_per_s": round(total / wall),
        "bytes_by_kind": sent,
        "map": {"messages": maps[0], "bytes": sent.get("map", 0),
                "whole_maps_would_be": maps[0] * maps[1]},
        "targets": {"viewer_cpu_percent": 10, "latency_p95_ms": 50},
    }
    r["ok"] = r["viewer_cpu_percent"] <= 10 and r["latency_ms"]["p95"] <= 50
    print(f"eval viewer: {r['seconds']} s of a live 1x explore mission with one page open")
    print(f"  viewer CPU        {r['viewer_cpu_percent']:.1f}% of one core (target <= 10%)")
    print(f"  bus-to-page       median {r['latency_ms']['median']} ms, p95 {r['latency_ms']['p95']} ms, "
          f"max {r['latency_ms']['max']} ms over {r['latency_ms']['n']} messages (target p95 <= 50 ms)")
    print(f"  page frame rate   {r['fps']['mean']} frames/s mean, {r['fps']['min']} lowest 2 s, "
          f"longest frame {r['fps']['longest_frame_ms']} ms")
    print(f"  to the page       {r['bytes_per_s'] / 1000:.1f} kB/s; map {r['map']['bytes'] / 1000:.0f} kB in "
          f"{r['map']['messages']} messages (whole maps each time: {r['map']['whole_maps_would_be'] / 1000:.0f} kB)")
    print("  by kind           " + ", ".join(f"{k} {v / 1000:.0f} kB" for k, v in sorted(sent.items(), key=lambda kv: -kv[1])))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(r, f, indent=1)
    print("eval viewer: " + ("all targets met" if r["ok"] else "MISSED a target"))
    return 0 if r["ok"] or a.report_only else 1


if __name__ == "__main__":
    sys.exit(main())
