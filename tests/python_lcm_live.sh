#!/usr/bin/env bash
# tests/python_lcm_live.py with the simulated robot (config/launch/sim.toml: sim, firmware,
# controller) on a private bus. usage: python_lcm_live.sh BIN_DIR GEN_PYTHON LCM_MODULE_DIR PYTHON
set -euo pipefail
B="$1"; G="$2"; M="$3"; PY="$4"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
python3 "$ROOT/scripts/launch.py" "$ROOT/config/launch/sim.toml" --bin "$B" > /dev/null 2>&1 &
L=$!
trap 'kill -INT $L 2>/dev/null || true; wait $L 2>/dev/null || true' EXIT
"$PY" "$ROOT/tests/python_lcm_live.py" "$G" "$M"
