#!/usr/bin/env bash
# Lockstep determinism: the same seeded multi-process run twice gives byte-identical reports.
set -euo pipefail
BIN="$1"; OUT="$2"; HERE="$(dirname "$0")"
bash "$HERE/integration_square.sh" "$BIN" "$OUT/a" > /dev/null
bash "$HERE/integration_square.sh" "$BIN" "$OUT/b" > /dev/null
cmp "$OUT/a/report.json" "$OUT/b/report.json"
echo "lockstep_repeat: identical reports"; cat "$OUT/a/report.json"
