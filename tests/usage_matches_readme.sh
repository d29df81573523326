#!/usr/bin/env bash
# `./mbot help` and the README's command table list the same commands (the usage text must not
# drift from the README), and every command the usage lists is one the script dispatches.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BIN="${1:-$ROOT/build/release/bin}"
python3 - "$ROOT" "$BIN" <<'P'
import re, subprocess, sys
root, bindir = sys.argv[1], sys.argv[2]
usage = subprocess.run([root + "/mbot", "help"], capture_output=True, text=True, check=True).stdout
readme = open(root + "/README.md").read()
script = open(root + "/mbot").read()
two_word = {"eval", "bench", "config"}
def commands(words):
    out = set()
    for w in words:
        parts = w.split()
        if not parts: continue
        out.add(" ".join(parts[:2]) if parts[0] in two_word and len(parts) > 1 else parts[0])
    return out
in_usage = commands(m.group(1) for m in re.finditer(r"^  ([a-z][a-z-]*(?: [a-z][a-z-]*)?)", usage, re.M))
in_readme = commands(m.group(1) for m in re.finditer(r"\./mbot ([a-z][a-z-]*(?: [a-z][a-z-]*)?)", readme))
bad = False
for c in sorted(in_usage - in_readme):
    print(f"FAIL: `./mbot {c}` is in the usage but not in README.md"); bad = True
for c in sorted(in_readme - in_usage - {"help"}):
    print(f"FAIL: `./mbot {c}` is in README.md but not in the usage"); bad = True
for c in sorted({c.split()[0] for c in in_usage}):
    if not re.search(r"^  " + re.escape(c) + r"\)|[ |]" + re.escape(c) + r"[|)]", script, re.M):
        print(f"FAIL: the usage lists {c} but ./mbot does not dispatch it"); bad = True
evals = subprocess.run([bindir + "/mbot_eval", "--help"], capture_output=True, text=True).stdout
for c in sorted(x for x in in_usage if x.startswith("eval ")):
    if '[[ "$1" == %s ]]' % c.split()[1] in script:  # dispatched by ./mbot itself (a script)
        continue
    if not re.search(r"^\s+" + re.escape(c.split()[1]) + r"\s", evals, re.M):
        print(f"FAIL: the usage lists `{c}` but mbot_eval has no such subcommand"); bad = True
print("usage and README list the same", len(in_usage), "commands" if not bad else "")
sys.exit(1 if bad else 0)
P
