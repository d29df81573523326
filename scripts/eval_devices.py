#!/usr/bin/env python3
"""./mbot eval devices: the explore mission through the device emulators (config/launch/
sim_devices.toml: the simulated MBot board and RPLIDAR on pseudo-terminals, board_link and
rplidar_driver reading them) against the same mission with the simulator on the bus directly
(config/launch/demo.toml), seed by seed. Prints both, writes --json, and exits 1 when the
devices' success rate is below 95% or their mean home error exceeds the native one by more
than 10 mm (the issue's "same home error as native")."""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(profile, seed, out, bin_dir, extra, private_net):
    os.makedirs(out, exist_ok=True)
    # Runs side by side each need their own network namespace (their LCM traffic must not meet).
    wrap = ["bash", os.path.join(ROOT, "tests", "netns.sh")] if private_net else []
    cmd = wrap + [sys.executable, os.path.join(ROOT, "scripts", "launch.py"),
           os.path.join(ROOT, "config", "launch", profile + ".toml"), "--bin", bin_dir,
           "--set", f"seed={seed}", "--set", f"out={out}"] + extra
    t0 = time.time()
    with open(os.path.join(out, "launch.log"), "w") as log:
        env = {k: v for k, v in os.environ.items() if k != "MBOT_IN_NETNS"}
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
    try:
        with open(os.path.join(out, "report.json")) as f:
            rep = json.load(f)
    except (OSError, json.JSONDecodeError):
        rep = {"success": False, "home_err_m": None, "coverage": None}
    rep["exit_code"] = rc
    rep["success"] = bool(rep.get("success")) and rc == 0
    rep["wall_s"] = round(time.time() - t0, 1)
    return rep


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--mode", default="velocity", choices=["velocity", "pwm"],
                    help="board_link's mode (pwm: our wheel loops on the host)")
    ap.add_argument("--no-native", action="store_true", help="the device runs only")
    ap.add_argument("--no-devices", action="store_true",
                    help="the native runs only (the baseline; no target is judged)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="runs side by side (each in its own network namespace: needs root)")
    ap.add_argument("--out", default="out/eval_devices")
    ap.add_argument("--json", default="")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "release", "bin"))
    a = ap.parse_args()
    seeds = list(range(a.first_seed, a.first_seed + a.seeds))
    if a.no_native and a.no_devices:
        sys.exit("eval devices: --no-native and --no-devices leave nothing to run")
    jobs = [] if a.no_devices else [(seed, "devices") for seed in seeds]
    if not a.no_native:
        jobs += [(seed, "native") for seed in seeds]
    private_net = a.jobs > 1
    if private_net and os.geteuid() != 0:
        sys.exit("eval devices: --jobs > 1 needs root (a network namespace per run)")

    def one(job):
        seed, kind = job
        d = os.path.join(a.out, f"seed{seed}", kind)
        if kind == "devices":
            return job, run("sim_devices", seed, d, a.bin, ["--set", f"mode={a.mode}"], private_net)
        return job, run("demo", seed, d, a.bin, [], private_net)

    fmt = lambda r: ("-" if r is None else "%s home %.3f m cov %.1f%% %.0f s" % (
        "ok  " if r["success"] else "FAIL", r.get("home_err_m") or float("nan"),
        100 * (r.get("coverage") or float("nan")), r.get("time_s") or 0))
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for (seed, kind), rep in pool.map(one, sorted(jobs, key=lambda j: (j[0], j[1]))):
            results[(seed, kind)] = rep
            print(f"seed {seed:2d} {kind:7s}: {fmt(rep)}", flush=True)
    rows = [{"seed": s_, "devices": results.get((s_, "devices")),
             "native": results.get((s_, "native"))} for s_ in seeds]
    def summary(kind):  # runs succeeded, mean home error
        return (sum(r[kind]["success"] for r in rows),
                mean([r[kind].get("home_err_m") for r in rows]))
    res, parts, ok = {"seeds": a.seeds, "runs": rows}, [], True
    if not a.no_devices:
        dev_ok, dev_home = summary("devices")
        res.update({"mode": a.mode, "devices_success": dev_ok,
                    "devices_success_rate": dev_ok / len(rows),
                    "devices_mean_home_err_m": dev_home})
        ok = dev_ok / len(rows) >= 0.95
        parts.append(f"devices ({a.mode}): {dev_ok}/{len(rows)} succeeded, mean home error "
                     f"{dev_home:.3f} m")
    if not a.no_native:
        nat_ok, nat_home = summary("native")
        res.update({"native_success": nat_ok, "native_mean_home_err_m": nat_home})
        parts.append(f"native: {nat_ok}/{len(rows)}, mean home error {nat_home:.3f} m")
        if not a.no_devices:
            ok = ok and dev_home <= nat_home + 0.010
    if a.no_devices:
        verdict = " (the baseline only: no target judged)"
    else:
        verdict = (" -> PASS" if ok else
                   " -> MISS (targets: >= 95%, home error within 10 mm of native)")
    print("; ".join(parts) + verdict)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
