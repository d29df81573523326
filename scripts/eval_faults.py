#!/usr/bin/env python3
"""./mbot eval faults: the explore mission (task 3, what ./mbot demo runs) with every message
between its processes relayed through fault_injector (config/launch/faults.toml), one kind of
fault per run, seed by seed; or (kill_*) with one process killed (SIGKILL) at a seeded random
time and restarted by the launcher (config/launch/restarts.toml). --task 1, 2 or 4: the `mission`
process's task on every shipped task file of that number (config/tasks/taskN_*.toml), relayed
(config/launch/mission_faults.toml) or with its firmware, slam, detector or forklift killed
(config/launch/mission_restarts.toml). Prints a line per run and a table per fault, writes --json (one
record per run: fault, process, seed, success, stop_latency_s, restarts, home_err_m, coverage,
collisions, messages_dropped, ...), and exits 1 when a target of docs/reliability.md is missed:
lost and corrupted messages: success >= 95% and home error <= 0.05 m; delay: success >= 95% and
no collision; kill: success >= 95%, the robot stopped <= 0.5 s after its commands stopped, the
process restarted; every fault: no process crashes."""
import argparse
import concurrent.futures
import json
import os
import random
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The faults of issue 14 that go through the relay. Channel sets: what the profile relays and does
# not protect is "all"; the controller's and SLAM's inputs; the board's messages (its clock).
FAULTS = {
    "none": ("none", "other"),  # the relay alone: each seed's baseline
    "drop_lidar": ("drop:LIDAR:0.3", "lost"),
    "drop_odometry": ("drop:ODOMETRY:0.1", "lost"),
    "drop_all": ("drop:all:0.1", "lost"),
    "delay": ("delay:ODOMETRY,LIDAR,SLAM_POSE,CONTROLLER_PATH:0.1:0.05", "delay"),
    "duplicate": ("duplicate:all:0.1", "other"),
    "reorder": ("reorder:all:0.1", "other"),
    # a message whose bytes changed is dropped by its receiver (common/message_seal.hpp): lost
    "corrupt": ("corrupt:all:0.1", "lost"),
    "clock_offset": ("offset:ODOMETRY,MBOT_WHEEL_SPEEDS,MBOT_FIRMWARE_STATUS:0.2", "other"),
    # kill -9 of each process a robot restarts (the simulator and the mission's judge excepted;
    # the detector and the forklift driver are the mission tasks' processes)
    "kill_firmware": ("kill:firmware", "kill"),
    "kill_controller": ("kill:controller", "kill"),
    "kill_slam": ("kill:slam", "kill"),
    "kill_exploration": ("kill:exploration", "kill"),
    "kill_detector": ("kill:detector", "kill"),
    "kill_forklift": ("kill:forklift", "kill"),
}
# The processes each task's profile restarts (config/launch/restarts.toml, mission_restarts.toml).
KILLABLE = {3: {"firmware", "controller", "slam", "exploration"},
            "mission": {"firmware", "slam", "detector", "forklift"}}
# The mission process of tasks 1, 2 and 4 is its own controller (no CONTROLLER_PATH): the delay
# goes on the inputs it and SLAM have.
MISSION_DELAY = "delay:ODOMETRY,LIDAR,SLAM_POSE:0.1:0.05"
KILL_WINDOW_S = (15.0, 90.0)  # wall seconds after the start: while the robot explores


def kill_time(fault, seed, window=KILL_WINDOW_S):
    """The seeded wall time of a kill run's SIGKILL."""
    return round(random.Random(f"{fault}:{seed}").uniform(*window), 1)


def spec_of(fault, task):
    """The injector's --fault for a fault on a task."""
    return MISSION_DELAY if task != 3 and fault == "delay" else FAULTS[fault][0]


def run(fault, seed, out, bin_dir, world, private_net, time_limit, reuse=False,
        kill_window=KILL_WINDOW_S, task=3):
    """One run; for task 3 `world` is a world, for tasks 1, 2 and 4 a task file."""
    os.makedirs(out, exist_ok=True)
    wrap = ["bash", os.path.join(ROOT, "tests", "netns.sh")] if private_net else []
    # The options first: argparse gives the positionals (profile, then the main process's extra
    # arguments after "--") in one run.
    kill = FAULTS[fault][0].split(":", 1)[1] if FAULTS[fault][1] == "kill" else None
    cmd = wrap + [sys.executable, os.path.join(ROOT, "scripts", "launch.py"), "--bin", bin_dir,
                  "--set", f"seed={seed}", "--set", f"out={out}",
                  "--set", (f"world={world}" if task == 3 else f"task={world}")]
    if kill:  # main() refuses a kill of a process the task's profile does not restart
        cmd += ["--kill", f"{kill}@{kill_time(fault, seed, kill_window)}", "--max-restarts", "3",
                os.path.join(ROOT, "config", "launch",
                             "restarts.toml" if task == 3 else "mission_restarts.toml")]
    else:
        profile = "faults.toml" if task == 3 else "mission_faults.toml"
        cmd += ["--set", f"fault={spec_of(fault, task)}", "--max-restarts", "0",
                os.path.join(ROOT, "config", "launch", profile)]
    if time_limit and task == 3:
        cmd += ["--", "--timeout", str(time_limit)]
    t0 = time.time()
    log_path = os.path.join(out, "launch.log")
    text, rc = "", None
    if reuse and os.path.exists(log_path):  # a run of an interrupted campaign that finished
        with open(log_path, errors="replace") as f:
            text = f.read()
        m = re.search(r"launch: mission finished \(exit code (-?\d+)\)", text)
        if m and os.path.exists(os.path.join(out, "report.json" if kill else "faults.json")):
            rc = int(m.group(1))
    if rc is None:
        with open(log_path, "w") as log:
            env = {k: v for k, v in os.environ.items() if k != "MBOT_IN_NETNS"}
            rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
        with open(log_path, errors="replace") as f:
            text = f.read()

    def load(name):
        try:
            with open(os.path.join(out, name)) as f:
                return json.load(f)
        except (OSError, json.JSONDecodeError):
            return {}
    rep, inj = load("report.json"), load("faults.json")
    crashes = re.findall(r"launch: (\S+) exited unexpectedly with code (-?\d+)", text)
    sanitizer = bool(re.search(r"AddressSanitizer|UndefinedBehaviorSanitizer|runtime error:", text))
    bad = sum(int(n) for n in re.findall(r"(\d+) (?:bad messages|times refused)", text))
    stalled = bool(re.search(r"lockstep: no SIM_ACK for t=\S+ from .*; stopping", text))
    restarted = re.findall(r"launch: (\S+) exited with code -?\d+; restarting", text)
    restarts = sum(name == kill for name in restarted)
    crashes += [(name, None) for name in restarted if name != kill]  # died by themselves
    killed_at = re.search(r"fault test: SIGKILL to \S+ at ([\d.]+) s", text)
    if task == 3:
        # Task 3's success (config/tasks/task3_*.toml): the monitor's (completed at home, no
        # collision) and coverage >= 98% of the reachable free space.
        # 0.98: planning::MissionOptions::min_coverage (the monitor's success does not judge it)
        success = bool(rep.get("success")) and rc == 0 and (rep.get("coverage") or 0) >= 0.98
    else:  # the mission's judge (mission/mission_report.cpp): the task's own rules
        success = bool(rep.get("success")) and rc == 0
    return {
        "fault": fault, "spec": spec_of(fault, task), "process": kill, "seed": seed,
        "task": task, "world" if task == 3 else "task_file": world,
        "killed_at_wall_s": float(killed_at.group(1)) if killed_at else None,
        "success": success,
        "monitor_success": bool(rep.get("success")) and rc == 0,
        # (both reports say command_gaps; a report without them did not measure the stop)
        "stop_latency_measured": "command_gaps" in rep,
        # the robot's stop when commands stopped (the mission monitor, from the truth): the worst
        # gap of MBOT_MOTOR_COMMAND / MBOT_WHEEL_PWM of 0.6 s or more; None: commands never stopped
        "stop_latency_s": rep.get("stop_latency_s"), "command_gaps": rep.get("command_gaps"),
        "restarts": restarts,
        "resumed": bool(re.search(r"slam: resumed from the checkpoint|exploration: continuing the run",
                                  text)),
        "home_err_m": rep.get("home_err_m"), "coverage": rep.get("coverage"),
        "collisions": rep.get("collisions"), "time_s": rep.get("time_s"),
        "final_state": rep.get("final_state"),
        "delivered": rep.get("delivered"), "placement_err_m": rep.get("placement_err_m"),
        "failure": rep.get("failure"),
        "messages_dropped": inj.get("messages_dropped"),
        "messages_faulted": sum(sum(v for k, v in c.items() if k not in ("in", "out"))
                                for c in inj.get("channels", {}).values()) if inj else None,
        "bad_messages_counted": bad,
        "crashed": [name for name, _ in crashes] + (["sanitizer"] if sanitizer else []),
        "lockstep_stalled": stalled, "exit_code": rc,
        "wall_s": round(rep.get("wall_time_s") or (time.time() - t0), 1),
        "out": out,
    }


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else float("nan")


def judge(kind, runs):
    """(passed, what the target is) for one fault's runs."""
    n = len(runs)
    ok = sum(r["success"] for r in runs)
    no_crash = all(not r["crashed"] and not r["lockstep_stalled"] for r in runs)
    if kind == "lost":
        # (tasks 1, 2, 4: the task's own success, which has its home rule where it has one)
        home_ok = all(r["home_err_m"] is not None and r["home_err_m"] <= 0.05
                      for r in runs if r["success"] and r["task"] == 3)
        return no_crash and ok / n >= 0.95 and home_ok, "success >= 95%, home <= 0.05 m, no crash"
    if kind == "delay":
        return (no_crash and ok / n >= 0.95 and all((r["collisions"] or 0) == 0 for r in runs),
                "success >= 95%, no collision, no crash")
    if kind == "kill":
        stops_ok = all(r["stop_latency_s"] is None or r["stop_latency_s"] <= 0.5 for r in runs)
        restarted = all(r["restarts"] >= 1 for r in runs)
        return (ok / n >= 0.95 and stops_ok and restarted and
                all(not r["crashed"] and not r["lockstep_stalled"] for r in runs),
                "success >= 95%, stopped <= 0.5 s after its commands, restarted")
    return no_crash, "no crash (success reported)"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--task", type=int, default=3, choices=(1, 2, 3, 4),
                    help="the task (3: explore, the default; 1, 2, 4: the mission process)")
    ap.add_argument("--task-file", default="",
                    help="tasks 1, 2, 4: this task file (default: every config/tasks/taskN_*.toml)")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--faults", default=",".join(FAULTS),
                    help="comma-separated, of: " + ", ".join(FAULTS))
    ap.add_argument("--world", default="default", help="world TOML (default: the default maze)")
    ap.add_argument("--time-limit", type=float, default=0,
                    help="s of sim time per mission (default: the mission monitor's)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="runs side by side (each in its own network namespace: needs root)")
    ap.add_argument("--kill-window", default="%g,%g" % KILL_WINDOW_S, metavar="FROM,TO",
                    help="kill_*: the SIGKILL at a seeded time in this window (s of wall time)")
    ap.add_argument("--out", default="out/eval_faults")
    ap.add_argument("--json", default="")
    ap.add_argument("--reuse", action="store_true",
                    help="keep the runs in --out that finished (an interrupted campaign)")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "release", "bin"))
    a = ap.parse_args()
    kinds = [k for k in a.faults.split(",") if k]
    if a.task == 3:
        places = [a.world]
    else:
        if a.task_file:
            if not os.path.isfile(a.task_file):
                sys.exit(f"eval faults: no task file {a.task_file}")
            places = [a.task_file]
        else:
            tasks_dir = os.path.join(ROOT, "config", "tasks")
            places = sorted(os.path.join(tasks_dir, f) for f in os.listdir(tasks_dir)
                            if f.startswith(f"task{a.task}_") and f.endswith(".toml"))
    for k in kinds:
        if k not in FAULTS:
            sys.exit(f"eval faults: no fault '{k}' (choose from {', '.join(FAULTS)})")
    killable = KILLABLE[3 if a.task == 3 else "mission"]
    if a.faults == ",".join(FAULTS):  # the default: every fault that applies to the task
        kinds = [k for k in kinds if FAULTS[k][1] != "kill" or k.split("_", 1)[1] in killable]
    wrong = [k for k in kinds if FAULTS[k][1] == "kill" and k.split("_", 1)[1] not in killable]
    if wrong:
        sys.exit(f"eval faults: {','.join(wrong)}: task {a.task}'s profile has no such process "
                 f"to kill (it restarts {', '.join(sorted(killable))})")
    try:
        kill_window = tuple(float(x) for x in a.kill_window.split(","))
        assert len(kill_window) == 2 and 0 <= kill_window[0] <= kill_window[1]
    except (ValueError, AssertionError):
        sys.exit(f"eval faults: --kill-window {a.kill_window}: expected FROM,TO seconds")
    if a.seeds < 1:
        sys.exit("eval faults: --seeds must be >= 1")
    private_net = a.jobs > 1
    if private_net and os.geteuid() != 0:
        sys.exit("eval faults: --jobs > 1 needs root (a network namespace per run)")
    if not private_net and "recv_buf_size" not in os.environ.get("LCM_DEFAULT_URL", ""):
        print("eval faults: warning: LCM_DEFAULT_URL sets no recv_buf_size (./mbot sets one): the "
              "kernel may drop large messages besides the injected faults, and a seeded run may "
              "not repeat", file=sys.stderr, flush=True)
    seeds = list(range(a.first_seed, a.first_seed + a.seeds))
    jobs = [(k, p, s) for k in kinds for p in places for s in seeds]
    print(f"eval faults: {len(jobs)} runs ({len(kinds)} faults x {len(places)} "
          f"{'worlds' if a.task == 3 else 'task files'} x {len(seeds)} seeds) of task {a.task} on "
          f"{', '.join(os.path.basename(p) for p in places)}, {a.jobs} at a time", flush=True)

    def one(job):
        k, p, s = job
        sub = [k] if a.task == 3 else [k, os.path.splitext(os.path.basename(p))[0]]
        return run(k, s, os.path.join(a.out, *sub, f"seed{s}"), a.bin, p, private_net,
                   a.time_limit, a.reuse, kill_window, a.task)

    runs = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for r in pool.map(one, jobs):
            runs.append(r)
            print(("" if a.task == 3 else os.path.basename(r["task_file"]) + " ") +
                  "%-13s seed %2d: %s home %s cov %s coll %s, %s faulted (%s dropped), %d bad "
                  "counted%s, %.0f s wall" % (
                      r["fault"], r["seed"], "ok  " if r["success"] else "FAIL",
                      "-" if r["home_err_m"] is None else "%.3f m" % r["home_err_m"],
                      "-" if r["coverage"] is None else "%.1f%%" % (100 * r["coverage"]),
                      r["collisions"], r["messages_faulted"], r["messages_dropped"],
                      r["bad_messages_counted"],
                      (", CRASHED " + ",".join(r["crashed"])) if r["crashed"] else
                      (", lockstep stalled" if r["lockstep_stalled"] else ""), r["wall_s"]) +
                  ("" if not r["process"] else
                   ", %s killed at %s s wall, %d restart(s), stop latency %s%s" % (
                       r["process"], r["killed_at_wall_s"], r["restarts"],
                       "-" if r["stop_latency_s"] is None else "%.2f s" % r["stop_latency_s"],
                       ", resumed" if r["resumed"] else "")) +
                  ("" if a.task == 3 else ", %s delivered, %.0f s%s" % (
                      r["delivered"], r["time_s"] or 0,
                      ", failure: " + r["failure"] if r["failure"] else "")),
                  flush=True)
    summary, all_ok = {}, True
    print("\n| fault | runs | success | mean home error | collisions | crashes | target | |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for k in kinds:
        rs = [r for r in runs if r["fault"] == k]
        passed, target = judge(FAULTS[k][1], rs)
        all_ok = all_ok and passed
        ok = sum(r["success"] for r in rs)
        lat = [r["stop_latency_s"] for r in rs if r["stop_latency_s"] is not None]
        summary[k] = {"spec": spec_of(k, a.task), "runs": len(rs), "success": ok,
                      "max_stop_latency_s": max(lat) if lat else None,
                      "success_rate": ok / len(rs),
                      "mean_home_err_m": mean([r["home_err_m"] for r in rs]),
                      "collisions": sum(r["collisions"] or 0 for r in rs),
                      "crashes": sum(bool(r["crashed"]) for r in rs),
                      "target": target, "passed": passed}
        home = summary[k]["mean_home_err_m"]
        print(f"| {k} | {len(rs)} | {ok}/{len(rs)} | {'-' if home != home else '%.3f m' % home} | "
              f"{summary[k]['collisions']} | {summary[k]['crashes']} | {target} | "
              f"{'PASS' if passed else 'MISS'} |")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"task": a.task, "world": a.world if a.task == 3 else None,
                       "task_files": None if a.task == 3 else places, "seeds": seeds,
                       "summary": summary,
                       "runs": runs}, f, indent=1)
    print("eval faults: " + ("PASS" if all_ok else "MISS"))
    sys.exit(0 if all_ok else 1)


if __name__ == "__main__":
    main()
