#!/usr/bin/env python3
"""./mbot fuzz: runs the fuzz targets (fuzz/*_fuzz.cpp) and says what they found.

  fuzz.py --build DIR [TARGET...] [--seconds N] [--jobs J] [--json F]   libFuzzer (MBOT_FUZZ build)
  fuzz.py --build DIR --replay [TARGET...]                              the seeds and regressions once

Each target's corpus: the seeds made from ../shared/data (scripts/fuzz_seeds.py, rebuilt every run
into DIR/fuzz/seeds/TARGET), the inputs libFuzzer found interesting before (DIR/fuzz/corpus/TARGET,
kept between runs) and the regressions (fuzz/regressions/TARGET: every crash input found, committed
once fixed). A finding (crash, hang, leak, allocation over the limit, sanitizer report) is saved
in out/fuzz/TARGET/ and fails the run (exit 1)."""
import argparse
import concurrent.futures
import glob
import json
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fuzz_seeds  # noqa: E402

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# libFuzzer's limits: an input slower than this is a hang, an allocation larger than this a finding
TIMEOUT_S = 10
MALLOC_LIMIT_MB = 512
RSS_LIMIT_MB = 2048
MAX_LEN = {"movingai_map": 300 * 1024, "course_map": 160 * 1024, "map_yaml": 160 * 1024,
           "image": 128 * 1024, "lcm_log": 80 * 1024, "lcm_messages": 64 * 1024}
DEFAULT_MAX_LEN = 16 * 1024


def all_targets():
    return sorted(os.path.basename(p)[: -len("_fuzz.cpp")] for p in glob.glob(os.path.join(SRC, "fuzz", "*_fuzz.cpp")))


def prepare(target, build, shared):
    seeds = os.path.join(build, "fuzz", "seeds", target)
    corpus = os.path.join(build, "fuzz", "corpus", target)
    regressions = os.path.join(SRC, "fuzz", "regressions", target)
    n = fuzz_seeds.write_seeds(target, shared, SRC, seeds)
    os.makedirs(corpus, exist_ok=True)
    dirs = [corpus, seeds] + ([regressions] if os.path.isdir(regressions) else [])
    return dirs, n


def stat(text, key):
    m = re.findall(r"stat::%s:\s+(\d+)" % key, text)
    return int(m[-1]) if m else None


def finding(text, artifacts):
    for pattern in (r"SUMMARY: (\w+Sanitizer: [^\n]+)", r"ERROR: libFuzzer: ([^\n]+)", r"==\d+==ERROR: ([^\n]+)"):
        m = re.search(pattern, text)
        if m:
            return m.group(1).strip()
    return "saved " + ", ".join(artifacts) if artifacts else None


def run_one(target, args):
    exe = os.path.join(args.build, "bin", "fuzz_" + target)
    if not os.path.exists(exe):
        raise SystemExit("fuzz: %s is not built (ninja -C %s fuzz_%s)" % (exe, args.build, target))
    dirs, n_seeds = prepare(target, args.build, args.shared)
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1",
               LSAN_OPTIONS="suppressions=%s" % os.path.join(SRC, "fuzz", "lsan.supp"))
    if args.replay:
        cmd = [exe, "-runs=0"] + dirs[1:]
        out_dir = None
    else:
        out_dir = os.path.join(args.out, target)
        os.makedirs(out_dir, exist_ok=True)
        cmd = [exe, "-max_total_time=%d" % args.seconds, "-timeout=%d" % TIMEOUT_S,
               "-malloc_limit_mb=%d" % MALLOC_LIMIT_MB, "-rss_limit_mb=%d" % RSS_LIMIT_MB,
               "-max_len=%d" % MAX_LEN.get(target, DEFAULT_MAX_LEN), "-seed=%d" % args.seed,
               "-print_final_stats=1", "-artifact_prefix=%s/" % out_dir] + dirs
    t0 = time.time()
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors="replace")
    wall = time.time() - t0
    artifacts = sorted(glob.glob(os.path.join(out_dir, "*"))) if out_dir else []
    artifacts = [a for a in artifacts if os.path.getmtime(a) >= t0 - 1]
    found = finding(p.stdout, artifacts) if p.returncode != 0 or artifacts else None
    if p.returncode != 0 and not found:
        found = "exit code %d" % p.returncode
    return {"target": target, "seconds": round(wall, 1), "seeds": n_seeds,
            "runs": stat(p.stdout, "number_of_executed_units"), "corpus": len(os.listdir(dirs[0])),
            "finding": found, "artifacts": artifacts, "exit_code": p.returncode,
            "log_tail": p.stdout[-4000:] if found else ""}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("targets", nargs="*", help="targets (default: all): " + " ".join(all_targets()))
    ap.add_argument("--build", required=True, help="the build directory (build/fuzz for libFuzzer)")
    ap.add_argument("--shared", default=os.path.join(SRC, "..", "shared"))
    ap.add_argument("--seconds", type=int, default=600, help="fuzzing time per target (default 600)")
    ap.add_argument("--replay", action="store_true", help="run the seeds and regressions once")
    ap.add_argument("--jobs", type=int, default=1, help="targets fuzzed at once")
    ap.add_argument("--seed", type=int, default=1, help="libFuzzer's random seed")
    ap.add_argument("--out", default=os.path.join("out", "fuzz"), help="findings go to OUT/TARGET/")
    ap.add_argument("--json", help="write the summary here")
    args = ap.parse_args()
    known = all_targets()
    unknown = [t for t in args.targets if t not in known]
    if unknown:
        ap.error("unknown target(s) %s; the targets are: %s" % (", ".join(unknown), " ".join(known)))
    targets = args.targets or known
    if not args.replay:
        print("fuzz: %d targets, %d s each, %d at a time (ASan+UBSan, libFuzzer)" % (len(targets), args.seconds, args.jobs), flush=True)
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for r in pool.map(lambda t: run_one(t, args), targets):
            results.append(r)
            status = "FINDING: " + r["finding"] if r["finding"] else "ok"
            runs = "-" if r["runs"] is None else str(r["runs"])
            print("  %-14s seeds %4d  corpus %5d  runs %10s  %6.1f s  %s" % (
                r["target"], r["seeds"], r["corpus"], runs, r["seconds"], status), flush=True)
            if r["finding"]:
                print(r["log_tail"], flush=True)
    bad = [r["target"] for r in results if r["finding"]]
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"seconds_per_target": None if args.replay else args.seconds, "targets": results,
                       "findings": len(bad)}, f, indent=2)
    print("fuzz: %d of %d targets clean%s" % (len(results) - len(bad), len(results),
                                             "" if not bad else "; findings in " + ", ".join(bad)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
