# Sourced by the multi-process tests: start background processes with `CMD & pids+=($!)`; all of
# them are stopped when the test exits (pass or fail).
pids=()
export PYTHONPATH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)${PYTHONPATH:+:$PYTHONPATH}"  # lcm_log.py
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
