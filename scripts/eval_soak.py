#!/usr/bin/env python3
"""./mbot eval soak: explore missions (config/launch/demo.toml, lockstep, faster than real time)
back to back, seed after seed, until --hours of robot (simulated) time have passed. Samples every
process's resident memory once a second; prints and writes (--json) each process's memory growth
per hour of robot time (the slope over each mission after its first fifth, the worst mission's),
the crashes and the missions failed; exits 1 when a robot process grows by >= 1 MB per hour (the
mission monitor, the judge, is reported only), crashes, or a mission fails. --cpu S: instead, the CPU each process needs at 1x real time (the same
mission without lockstep, config/launch/explore_realtime.toml, S seconds), the budget for a
robot computer. --patrol [TASK_FILE]: instead of missions back to back, one process set kept for
the whole run: a task 1 route (default config/tasks/task1_maze.toml) driven once to time a lap,
then driven lap after lap (the task file's `laps`) for --hours, every process living that long."""
import argparse
import json
import os
import re
import subprocess
import sys
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NAMES = ["sim", "mbot_firmware", "motion_controller", "slam", "exploration", "mbot_mission",
         "pallet_detector", "forklift", "mission"]
JUDGES = {"mbot_mission"}  # the demo's mission monitor: the test's judge, reported only
TICK = os.sysconf("SC_CLK_TCK")


def children(pid):
    """Every descendant of pid whose program is one of NAMES: {name: pid}."""
    out, todo = {}, [pid]
    while todo:
        p = todo.pop()
        try:
            with open(f"/proc/{p}/task/{p}/children") as f:
                kids = [int(k) for k in f.read().split()]
        except OSError:
            continue
        for k in kids:
            try:
                with open(f"/proc/{k}/comm") as f:
                    comm = f.read().strip()
            except OSError:
                continue
            for n in NAMES:
                if n.startswith(comm) or comm.startswith(n[:15]):
                    out[n] = k
            todo.append(k)
    return out


def rss_mb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def cpu_s(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / TICK
    except (OSError, IndexError, ValueError):
        return None


def slope(points):
    """Least-squares slope of (x, y) points."""
    n = len(points)
    if n < 3:
        return None
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx if sxx > 0 else None


def launch(profile, sets, out, bin_dir):
    cmd = [sys.executable, os.path.join(ROOT, "scripts", "launch.py"),
           os.path.join(ROOT, "config", "launch", profile + ".toml"), "--bin", bin_dir,
           "--max-restarts", "0"] + sum((["--set", s] for s in sets), [])
    os.makedirs(out, exist_ok=True)
    log = open(os.path.join(out, "launch.log"), "w")
    return subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT), log


def run_one(profile, sets, out, bin_dir):
    """One mission with its memory sampled: (report, success, robot s, wall s, crashes,
    {name: growth})."""
    t0 = time.time()
    proc, log = launch(profile, sets + [f"out={out}"], out, bin_dir)
    samples = {}  # name -> [(wall_s, rss_mb)]
    while proc.poll() is None:
        for name, pid in children(proc.pid).items():
            r = rss_mb(pid)
            if r is not None:
                samples.setdefault(name, []).append((time.time() - t0, r))
        time.sleep(1.0)
    log.close()
    wall = time.time() - t0
    with open(os.path.join(out, "launch.log"), errors="replace") as f:
        text = f.read()
    try:
        with open(os.path.join(out, "report.json")) as f:
            rep = json.load(f)
    except (OSError, json.JSONDecodeError):
        rep = {}
    sim_s = rep.get("time_s") or 0.0
    crashes = re.findall(r"launch: (\S+) exited unexpectedly", text)
    growth = {}
    for name, pts in samples.items():
        late = [p for p in pts if p[0] >= 0.2 * wall]
        s = slope(late)  # MB per wall second
        if s is not None and sim_s > 0:
            every = max(1, len(pts) // 100)  # the curve, at most about 100 points
            growth[name] = {"mb_per_robot_hour": s * wall / sim_s * 3600,
                            "rss_start_mb": pts[0][1], "rss_end_mb": pts[-1][1],
                            "rss_max_mb": max(p[1] for p in pts),
                            "rss_mb_at_robot_s": [[round(p[0] * sim_s / wall, 1), p[1]]
                                                  for p in pts[::every]]}
    ok = bool(rep.get("success")) and proc.returncode == 0
    return rep, ok, sim_s, wall, crashes, growth


def patrol_task(base, laps, path):
    """The task file `base` with laps = laps, its world resolved: written to path."""
    with open(base, "rb") as f:
        spec = tomllib.load(f)
    if spec.get("task") != 1:
        sys.exit(f"eval soak: --patrol needs a task 1 (navigate) file; {base} is task "
                 f"{spec.get('task')}")
    with open(base) as f:
        lines = [ln for ln in f.read().splitlines() if not re.match(r"\s*laps\s*=", ln)]
    world = spec.get("world", "default")
    if world != "default" and not os.path.isabs(world):
        world = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(base)), world))
    out, placed = [], False
    for ln in lines:
        if re.match(r"\s*world\s*=", ln):
            ln = f"world = {json.dumps(world)}"
        if not placed and re.match(r"\s*\[", ln):
            out.append(f"laps = {laps}")
            placed = True
        out.append(ln)
    if not placed:
        out.append(f"laps = {laps}")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    return path


def note(missions, worst, m, growth, judged=True):
    missions.append(m)
    for name, g in (growth.items() if judged else []):
        w = worst.setdefault(name, g)
        if g["mb_per_robot_hour"] > w["mb_per_robot_hour"]:
            worst[name] = g


def soak(a):
    missions, robot_s, seed = [], 0.0, a.first_seed
    worst = {}
    os.makedirs(a.out, exist_ok=True)
    if a.patrol:
        lap = patrol_task(a.patrol, 1, os.path.join(a.out, "lap.toml"))
    # a patrol always drives after its timing lap (which is not judged), however short --hours
    while robot_s < a.hours * 3600 or (a.patrol and len(missions) < 2):
        n = len(missions) + 1
        out = os.path.join(a.out, f"mission{n}_seed{seed}")
        if a.patrol:
            if n == 1:
                task, what = lap, "one lap"
            else:
                laps = max(1, int(-(-(a.hours * 3600 - robot_s) // missions[0]["robot_s"])))
                task = patrol_task(a.patrol, laps, os.path.join(a.out, f"patrol{n}.toml"))
                what = f"{laps} laps"
            rep, ok, sim_s, wall, crashes, growth = run_one(
                "mission", [f"seed={seed}", f"task={task}"], out, a.bin)
        else:
            what = "explore"
            rep, ok, sim_s, wall, crashes, growth = run_one(
                "demo", [f"seed={seed}", f"world={a.world}"], out, a.bin)
        robot_s += sim_s
        m = {"seed": seed, "what": what, "success": ok, "robot_s": sim_s, "wall_s": round(wall, 1),
             "crashes": crashes, "memory": growth}
        if rep.get("waypoint_err_m"):
            m["waypoints"] = len(rep["waypoint_err_m"])
            m["worst_waypoint_err_m"] = max(rep["waypoint_err_m"])
        # the timing lap is too short for a slope (start-up allocations): reported, not judged
        note(missions, worst, m, growth, judged=not (a.patrol and n == 1))
        print(f"mission {n} (seed {seed}, {what}): {'ok' if ok else 'FAILED'}, "
              f"{sim_s:.0f} s robot time in {wall:.0f} s; robot time so far "
              f"{robot_s / 3600:.2f} h; growth MB/h: " +
              ", ".join(f"{k} {g['mb_per_robot_hour']:+.2f}" for k, g in sorted(growth.items())),
              flush=True)
        if sim_s <= 0:
            print("eval soak: a mission gave no robot time; stopping", flush=True)
            break
        if a.patrol and not ok:
            print("eval soak: the patrol failed; stopping", flush=True)
            break
        seed += 1
    failed = sum(not m["success"] for m in missions)
    crashed = sum(len(m["crashes"]) for m in missions)
    print("\n| process | worst growth (MB per robot hour) | RSS at the end of that mission |")
    print("| --- | --- | --- |")
    for n in NAMES:
        if n in worst:
            print(f"| {n} | {worst[n]['mb_per_robot_hour']:+.2f} | {worst[n]['rss_end_mb']:.1f} MB |")
    # The demo's mission monitor is the test's judge, not a robot process: it keeps the whole
    # run's trajectory for its pictures, so it grows by design; reported, not judged. (The mission
    # process's judge keeps a bounded path: it is judged.)
    ok = failed == 0 and crashed == 0 and all(
        w["mb_per_robot_hour"] < 1.0 for n, w in worst.items() if n not in JUDGES)
    print(f"eval soak: {len(missions)} missions, {robot_s / 3600:.2f} h of robot time, {failed} "
          f"failed, {crashed} crashes -> {'PASS' if ok else 'MISS'} (targets: growth < 1 MB/h "
          "per process, 0 crashes, 0 failed)")
    return ok, {"hours": robot_s / 3600, "patrol": a.patrol or None, "missions": missions,
                "worst_growth": worst, "failed": failed, "crashes": crashed}


def cpu(a):
    out = os.path.join(a.out, "cpu")
    proc, log = launch("explore_realtime", [f"out={out}", f"world={a.world}",
                                            f"seed={a.first_seed}"], out, a.bin)
    time.sleep(10)  # start-up
    pids = children(proc.pid)
    c0 = {n: cpu_s(p) for n, p in pids.items()}
    t0 = time.time()
    while time.time() - t0 < a.cpu and proc.poll() is None:
        time.sleep(1)
    c1 = {n: cpu_s(p) for n, p in pids.items()}
    dt = time.time() - t0
    rss = {n: rss_mb(p) for n, p in pids.items()}
    proc.terminate()
    proc.wait(timeout=20)
    log.close()
    res = {}
    print(f"\nCPU at 1x real time over {dt:.0f} s (percent of one core):")
    print("| process | CPU | RSS |")
    print("| --- | --- | --- |")
    for n in NAMES:
        if n in c0 and c0[n] is not None and c1.get(n) is not None:
            res[n] = {"cpu_percent": 100 * (c1[n] - c0[n]) / dt, "rss_mb": rss.get(n)}
            print(f"| {n} | {res[n]['cpu_percent']:.1f}% | {rss.get(n) or 0:.1f} MB |")
    total = sum(r["cpu_percent"] for r in res.values())
    print(f"| all | {total:.1f}% | |")
    return True, {"seconds": dt, "processes": res, "total_cpu_percent": total}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--hours", type=float, default=8.0, help="hours of robot time")
    ap.add_argument("--cpu", type=float, default=0,
                    help="measure the CPU per process at 1x real time for this many s instead")
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--world", default="default")
    ap.add_argument("--patrol", nargs="?", const=os.path.join(ROOT, "config", "tasks",
                                                          "task1_maze.toml"), default="",
                    help="one process set for the whole run, driving this task 1 route lap "
                         "after lap (default config/tasks/task1_maze.toml)")
    ap.add_argument("--out", default="out/eval_soak")
    ap.add_argument("--json", default="")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "release", "bin"))
    a = ap.parse_args()
    if a.hours <= 0 and not a.cpu:
        sys.exit("eval soak: --hours must be > 0")
    if a.patrol and not os.path.isfile(a.patrol):
        sys.exit(f"eval soak: no task file {a.patrol}")
    ok, res = cpu(a) if a.cpu else soak(a)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
