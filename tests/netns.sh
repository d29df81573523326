#!/usr/bin/env bash
# Runs "$@" in a private network namespace with multicast on loopback (ARCHITECTURE.md's recipe),
# so LCM traffic stays inside the test and parallel tests never hear each other.
set -euo pipefail
if [[ "${MBOT_IN_NETNS:-}" != 1 ]]; then
  exec unshare -n env MBOT_IN_NETNS=1 bash "$0" "$@"
fi
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo
export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
exec "$@"
