#!/usr/bin/env python3
"""mbot launcher: starts the processes of a profile (config/launch/*.toml), prefixes their output
with their name, stops all of them on Ctrl-C, and stops everything with a clear message when one
exits unexpectedly (or restarts it, where the profile says `restart = true`). When the profile's
`main = true` process exits, everything stops and the launcher exits with that process's code.

Profile:
    description = "..."
    [[process]]
    name = "sim"
    cmd = ["sim", "--lockstep", "fw,ctrl"]   # a program in --bin, or a path
    restart = false
    restart_delay = 0.0                        # seconds between its exit and its restart
    main = false
    delay = 0.0                                # seconds to wait before starting it
    nice = 0                                   # its niceness (10: a planner that may wait for
                                               # the loops that must not)

    [vars]                                     # defaults of ${name} in any cmd (--set name=value)
    out = "out/mission"

    mkdir = ["${out}"]                         # directories made first (${name} substituted)
    include = ["mbot_devices.toml"]            # profiles whose processes, vars and mkdir come
                                               # first (paths relative to this profile)
    private_network = true                     # ./mbot launch runs it in a private network
                                               # namespace (a simulation: no LCM to the outside)
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import threading
import time
import tomllib

COLORS = ["\033[36m", "\033[33m", "\033[35m", "\033[32m", "\033[34m", "\033[31m"]
RESET = "\033[0m"


def load_profile(path):
    try:
        with open(path, "rb") as f:
            prof = tomllib.load(f)
    except FileNotFoundError:
        sys.exit(f"launch: no profile {path}")
    except tomllib.TOMLDecodeError as e:
        sys.exit(f"launch: {path}: {e}")
    inc = prof.get("include", [])
    for name in [inc] if isinstance(inc, str) else inc:
        sub = load_profile(os.path.join(os.path.dirname(path), name))
        prof["process"] = sub["process"] + prof.get("process", [])
        prof["vars"] = {**sub.get("vars", {}), **prof.get("vars", {})}
        prof["mkdir"] = sub.get("mkdir", []) + prof.get("mkdir", [])
    procs = prof.get("process")
    if not isinstance(procs, list) or not procs:
        sys.exit(f"launch: {path}: needs at least one [[process]] table")
    names = set()
    for p in procs:
        if not isinstance(p.get("name"), str) or not isinstance(p.get("cmd"), list) or not p["cmd"]:
            sys.exit(f"launch: {path}: every [[process]] needs name (string) and cmd (list)")
        if p["name"] in names:
            sys.exit(f"launch: {path}: duplicate process name {p['name']}")
        names.add(p["name"])
    return prof


def substitute(procs, values, path):
    """Replaces ${name} in every cmd argument by its value (--set, else the profile's [vars])."""
    def one(arg):
        def rep(m):
            if m.group(1) not in values:
                sys.exit(f"launch: {path}: ${{{m.group(1)}}} has no value (give --set {m.group(1)}=...)")
            return str(values[m.group(1)])
        return re.sub(r"\$\{([A-Za-z_][A-Za-z0-9_]*)\}", rep, str(arg))
    for p in procs:
        p["cmd"] = [one(a) for a in p["cmd"]]
        if "nice" in p:
            p["nice"] = one(p["nice"])


class Proc:
    def __init__(self, spec, bin_dir, color, width, extra):
        self.spec = spec
        self.name = spec["name"]
        self.color = color if sys.stdout.isatty() else ""
        self.reset = RESET if sys.stdout.isatty() else ""
        self.width = width
        prog = spec["cmd"][0]
        if not os.path.sep in prog:
            cand = os.path.join(bin_dir, prog)
            prog = cand if os.path.exists(cand) else prog
        self.argv = [prog] + [str(a) for a in spec["cmd"][1:]] + extra
        self.popen = None
        self.restarts = 0
        self.restart_at = None  # a restart is due at this time.time()

    def start(self):
        try:
            nice = int(self.spec.get("nice", 0))
            self.popen = subprocess.Popen(self.argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                          stdin=subprocess.DEVNULL, start_new_session=True,
                                          preexec_fn=(lambda: os.nice(nice)) if nice else None)
        except OSError as e:
            print(f"launch: cannot start {self.name} ({' '.join(self.argv)}): {e}", flush=True)
            return False
        threading.Thread(target=self._pump, args=(self.popen,), daemon=True).start()
        return True

    def _pump(self, popen):
        prefix = f"{self.color}[{self.name:<{self.width}}]{self.reset} "
        for line in iter(popen.stdout.readline, b""):
            sys.stdout.write(prefix + line.decode(errors="replace"))
            sys.stdout.flush()

    def signal(self, sig):
        """Sends sig to the process group while it runs."""
        if self.popen and self.popen.poll() is None:
            try:
                os.killpg(self.popen.pid, sig)
            except ProcessLookupError:
                pass

    def stop(self):
        self.signal(signal.SIGTERM)

    def kill(self):
        self.signal(signal.SIGKILL)


def main():
    ap = argparse.ArgumentParser(description="start a set of mbot processes")
    ap.add_argument("profile")
    ap.add_argument("--bin", default="build/release/bin", help="where the programs are")
    ap.add_argument("--max-restarts", type=int, default=5)
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="a value for ${NAME} in the profile's commands")
    ap.add_argument("--kill", action="append", default=[], metavar="NAME@SECONDS",
                    help="fault test: SIGKILL process NAME this many seconds after the start")
    ap.add_argument("extra", nargs="*", help="extra arguments for the main process (after --)")
    args = ap.parse_args()
    prof = load_profile(args.profile)
    values = dict(prof.get("vars", {}))
    for kv in args.set:
        if "=" not in kv:
            sys.exit(f"launch: --set {kv}: expected NAME=VALUE")
        k, v = kv.split("=", 1)
        values[k] = v
    specs = prof["process"]
    substitute(specs, values, args.profile)
    dirs = [{"cmd": list(prof.get("mkdir", []))}]
    substitute(dirs, values, args.profile)
    for d in dirs[0]["cmd"]:
        os.makedirs(d, exist_ok=True)
    kills = []
    for k in args.kill:
        name, _, at = k.partition("@")
        if name not in {p["name"] for p in specs}:
            sys.exit(f"launch: --kill {k}: no process {name!r} in {args.profile}")
        try:
            kills.append([float(at), name])
        except ValueError:
            sys.exit(f"launch: --kill {k}: expected NAME@SECONDS")
    width = max(len(p["name"]) for p in specs)
    procs = [Proc(p, args.bin, COLORS[i % len(COLORS)], width, args.extra if p.get("main") else [])
             for i, p in enumerate(specs)]
    stopping = {"why": None}

    def on_signal(sig, _):
        stopping["why"] = "interrupted"
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    description = re.sub(r"\$\{([A-Za-z_][A-Za-z0-9_]*)\}", lambda m: str(values.get(m.group(1), m.group(0))),
                         prof.get("description", ""))
    print(f"launch: {os.path.basename(args.profile)}: {description}", flush=True)
    code = 0
    t0 = time.time()
    for p in procs:
        time.sleep(float(p.spec.get("delay", 0.0)))
        if not p.start():
            stopping["why"] = "start failed"
            code = 1
            break
    while stopping["why"] is None:
        time.sleep(0.05)
        for k in kills:
            if k[0] is not None and time.time() - t0 >= k[0]:
                victim = next(p for p in procs if p.name == k[1])
                print(f"launch: fault test: SIGKILL to {victim.name} at {time.time() - t0:.1f} s", flush=True)
                victim.kill()
                k[0] = None
        for p in procs:
            if p.restart_at is not None:
                if time.time() >= p.restart_at:
                    p.restart_at = None
                    p.start()
                continue
            rc = p.popen.poll() if p.popen else None
            if rc is None:
                continue
            if p.spec.get("main"):
                stopping["why"] = f"{p.name} finished (exit code {rc})"
                code = rc
                break
            if p.spec.get("restart") and p.restarts < args.max_restarts:
                p.restarts += 1
                delay = float(p.spec.get("restart_delay", 0.0))
                print(f"launch: {p.name} exited with code {rc}; restarting ({p.restarts}/{args.max_restarts})"
                      + (f" in {delay:g} s" if delay else ""), flush=True)
                p.restart_at = time.time() + delay
                continue
            stopping["why"] = f"{p.name} exited unexpectedly with code {rc}; stopping everything"
            code = rc if rc else 1
            break
    print(f"launch: {stopping['why']}", flush=True)
    for p in procs:
        p.stop()
    deadline = time.time() + 3.0
    for p in procs:
        while p.popen and p.popen.poll() is None and time.time() < deadline:
            time.sleep(0.05)
        p.kill()
    if stopping["why"] == "interrupted":
        code = 130
    sys.exit(code)


if __name__ == "__main__":
    main()
