#!/usr/bin/env bash
# Runs a command in a fresh network namespace with only loopback (multicast on),
# then deletes the namespace: nothing the node set sends can leave this machine.
# Needs root and iproute2; otherwise it runs the command as it is (the default
# DDS profile is local-only anyway: shared memory and UDP on 127.0.0.1).
#   launch_scripts/private_netns.sh CMD [ARGS...]
set -euo pipefail
if (($# == 0)); then
  echo "usage: private_netns.sh CMD [ARGS...]" >&2
  exit 2
fi
if [[ $(id -u) -ne 0 ]] || ! command -v ip >/dev/null; then
  exec "$@"
fi
ns="fcs_$$_${RANDOM}"
ip netns add "$ns"
trap 'ip netns delete "$ns" 2>/dev/null || true' EXIT
ip netns exec "$ns" sh -c 'ip link set lo up; ip link set lo multicast on; ip route replace 224.0.0.0/4 dev lo'
rc=0
ip netns exec "$ns" "$@" || rc=$?
exit "$rc"
