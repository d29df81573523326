#!/usr/bin/env bash
# Nothing is heard beyond this host by default (issue 14): ./mbot gives every process an LCM URL
# with ttl=0 unless LCM_DEFAULT_URL is set, no launch profile names a URL of its own (a robot
# profile that had to reach the LAN would have to say so here), and a process started without
# any URL publishes with ttl 0 (LCM's own default), checked on the socket it opens.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"; BIN="$1"
TMP="$(mktemp -d)"; trap 'rm -rf "$TMP"' EXIT
fail=0
url=$(grep -o 'LCM_DEFAULT_URL:-[^}]*' "$ROOT/mbot" | sed 's/LCM_DEFAULT_URL:-//')
[[ "$url" == *"ttl=0"* ]] && echo "ok: ./mbot's default URL is $url" || { echo "FAIL: ./mbot's default URL '$url' has no ttl=0"; fail=1; }
if grep -nE 'lcm-url|udpm://|ttl=' "$ROOT"/config/launch/*.toml; then
  echo "FAIL: a launch profile names its own LCM URL (above): say why in tests/ttl_zero.sh"; fail=1
else
  echo "ok: no launch profile names an LCM URL ($(ls "$ROOT"/config/launch/*.toml | wc -l) profiles)"
fi
# The multicast TTL of the socket a process publishes from, read while it runs (IP_MULTICAST_TTL
# is not in /proc; strace shows the setsockopt LCM makes, when strace is there).
if command -v strace > /dev/null; then
  env -u LCM_DEFAULT_URL timeout 3 strace -f -e trace=setsockopt -o "$TMP/strace.txt" \
    "$BIN/mbot_firmware" > /dev/null 2>&1 || true
  if ! grep -q setsockopt "$TMP/strace.txt" 2>/dev/null; then
    echo "skip: strace cannot trace here (ptrace refused?)"
  elif grep -qE 'IP_MULTICAST_TTL, (\[0\]|"\\0")' "$TMP/strace.txt"; then
    echo "ok: mbot_firmware without a URL sets IP_MULTICAST_TTL 0"
  else
    echo "FAIL: mbot_firmware without a URL did not set IP_MULTICAST_TTL 0:"; cat "$TMP/strace.txt"; fail=1
  fi
else
  echo "skip: no strace to read the socket's TTL"
fi
exit $fail
