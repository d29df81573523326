#!/usr/bin/env bash
# The launcher: prefixes output, stops everything with a clear message when a process exits
# unexpectedly, restarts where the profile says so, and returns the main process's exit code.
set -uo pipefail
LAUNCH="$(dirname "$0")/../scripts/launch.py"
TMP="$(mktemp -d)"; trap 'rm -rf "$TMP"' EXIT
fail=0
check() { if grep -q -- "$2" <<<"$1"; then echo "ok: $3"; else echo "FAIL: $3"; echo "$1"; fail=1; fi; }

cat > "$TMP/crash.toml" <<'P'
description = "one process dies"
[[process]]
name = "longrunner"
cmd = ["/bin/sleep", "30"]
[[process]]
name = "crasher"
cmd = ["/bin/sh", "-c", "echo hello from crasher; exit 3"]
P
start=$(date +%s)
out="$(timeout 20 python3 "$LAUNCH" "$TMP/crash.toml" 2>&1)"; rc=$?
check "$out" "\[crasher   \] hello from crasher" "output is prefixed with the process name"
check "$out" "crasher exited unexpectedly with code 3; stopping everything" "unexpected exit stops everything"
[[ $rc -eq 3 ]] && echo "ok: exit code 3" || { echo "FAIL: rc=$rc"; fail=1; }
(( $(date +%s) - start < 10 )) && echo "ok: the long runner was stopped" || { echo "FAIL: did not stop"; fail=1; }

cat > "$TMP/restart.toml" <<P
[[process]]
name = "flaky"
cmd = ["/bin/sh", "-c", "echo run >> $TMP/runs; sleep 0.4; exit 1"]
restart = true
[[process]]
name = "main"
cmd = ["/bin/sh", "-c", "sleep 1.5; exit 0"]
main = true
P
out="$(timeout 20 python3 "$LAUNCH" "$TMP/restart.toml" --max-restarts 10 2>&1)"; rc=$?
check "$out" "flaky exited with code 1; restarting (1/10)" "restart where the profile says so"
check "$out" "main finished (exit code 0)" "main process end stops the launch"
[[ $(wc -l < "$TMP/runs") -ge 2 ]] && echo "ok: restarted" || { echo "FAIL: not restarted"; fail=1; }

cat > "$TMP/kill.toml" <<P
[[process]]
name = "worker"
cmd = ["/bin/sh", "-c", "echo start >> $TMP/kills; exec sleep 30"]
restart = true
restart_delay = 1.0
[[process]]
name = "main"
cmd = ["/bin/sh", "-c", "sleep 3; exit 0"]
main = true
P
out="$(timeout 20 python3 "$LAUNCH" --kill worker@0.5 "$TMP/kill.toml" 2>&1)"; rc=$?
check "$out" "fault test: SIGKILL to worker at 0.5 s" "--kill NAME@S kills it"
check "$out" "worker exited with code -9; restarting (1/5) in 1 s" "restart_delay is said"
[[ $(wc -l < "$TMP/kills") -eq 2 && $rc -eq 0 ]] && echo "ok: restarted after the kill" || { echo "FAIL: kills"; fail=1; }
out="$(timeout 20 python3 "$LAUNCH" --kill nobody@1 "$TMP/kill.toml" 2>&1)"; rc=$?
check "$out" "no process 'nobody'" "--kill of an unknown process is a clear error"

printf 'description = 3\n' > "$TMP/bad.toml"
out="$(timeout 20 python3 "$LAUNCH" "$TMP/bad.toml" 2>&1)"; rc=$?
check "$out" "needs at least one \[\[process\]\]" "bad profile is a clear error"
[[ $rc -ne 0 ]] || fail=1
printf '[[process]\n' > "$TMP/garbage.toml"
out="$(timeout 20 python3 "$LAUNCH" "$TMP/garbage.toml" 2>&1)"; rc=$?
check "$out" "garbage.toml" "malformed TOML names the file"
cat > "$TMP/vars.toml" <<'P2'
description = "say ${word} to ${who}"
[vars]
word = "hello"
[[process]]
name = "say"
cmd = ["/bin/echo", "${word}", "${who}"]
main = true
P2
out="$(timeout 20 python3 "$LAUNCH" "$TMP/vars.toml" --set who=you 2>&1)"; rc=$?
check "$out" "\[say\] hello you" "\${name} takes --set and [vars] values"
check "$out" "say hello to you" "the description too"
out="$(timeout 20 python3 "$LAUNCH" "$TMP/vars.toml" 2>&1)"; rc=$?
check "$out" "\${who} has no value (give --set who=...)" "a missing value is named"
[[ $rc -ne 0 ]] || fail=1
exit $fail
