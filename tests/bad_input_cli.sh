#!/usr/bin/env bash
# Bad command lines and files: a clear one-line error and a non-zero exit, never a crash or a hang.
set -uo pipefail
BIN="$1"; TMP="$(mktemp -d)"
fail=0
expect_error() {  # expect_error PATTERN CMD...
  local pat="$1"; shift
  out="$(timeout 20 "$@" 2>&1)"; rc=$?
  if [[ $rc -eq 0 || $rc -ge 124 ]] || ! grep -qi -- "$pat" <<<"$out"; then
    echo "FAIL: '$*' rc=$rc, expected an error matching '$pat', got: $out"; fail=1
  else
    echo "ok: $* -> $(grep -i -m1 -- "$pat" <<<"$out")"
  fi
}
expect_error "--bogus" "$BIN/sim" --bogus
expect_error "--bogus" "$BIN/mbot_firmware" --bogus
expect_error "mode" "$BIN/motion_controller" --mode sideways
printf 'name = "x"\n' > "$TMP/nomap.toml"
expect_error "missing \[map\]" "$BIN/sim" --world "$TMP/nomap.toml" --duration 1
printf '[map]\nfile = "t.map"\n' > "$TMP/trunc.toml"; printf '0 0 5 5 0.05\n1 2\n' > "$TMP/t.map"
expect_error "truncated" "$BIN/sim" --world "$TMP/trunc.toml" --duration 1
expect_error "cannot open" "$BIN/sim" --world "$TMP/none.toml" --duration 1
printf '[left]\nslope_pos = 1\n' > "$TMP/cal.toml"
expect_error "missing or bad" "$BIN/mbot_firmware" --calibration "$TMP/cal.toml"
expect_error "bad channel override" "$BIN/sim" --channel LIDAR --duration 1
head -c 5000 "${MBOT_SHARED}/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log" > "$TMP/trunc.log"
expect_error "needs MBOT_ENCODERS" "$BIN/mbot_eval" odometry --log "$TMP/trunc.log"
expect_error "cannot open" "$BIN/mbot_eval" odometry --log "$TMP/missing.log"
expect_error "unknown command" "$(dirname "$0")/../mbot" frobnicate
rm -rf "$TMP"
exit $fail
