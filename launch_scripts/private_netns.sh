#!/usr/bin/env bash
# Runs a command in a fresh network namespace with only loopback (multicast on),
# then deletes the namespace: nothing the node set sends can leave this machine.
# Needs root and iproute2; otherwise it runs the command as it is (the default
# DDS profile is local-only anyway: shared memory and UDP on 127.0.0.1).
#   launch_scripts/private_netns.sh [--forward PORT] CMD [ARGS...]
# --forward PORT: the host's 127.0.0.1:PORT leads to 127.0.0.1:PORT inside the namespace
# (socat, one `ip netns exec` per connection), so that a browser on this machine reaches a
# server of the command there (the live view, fcs_bridge: docs/live-view.md). Loopback only.
set -euo pipefail
forward=""
if [[ ${1:-} == --forward ]]; then
  [[ ${2:-} =~ ^[0-9]+$ ]] && ((10#$2 >= 1 && 10#$2 <= 65535)) || { echo "private_netns.sh: --forward needs a port" >&2; exit 2; }
  forward=$((10#$2))
  shift 2
fi
if (($# == 0)); then
  echo "usage: private_netns.sh [--forward PORT] CMD [ARGS...]" >&2
  exit 2
fi
if [[ $(id -u) -ne 0 ]] || ! command -v ip >/dev/null; then
  exec "$@"  # (no namespace: the command's own 127.0.0.1:PORT is the host's)
fi
ns="fcs_$$_${RANDOM}"
fwd_pid=""
cleanup() {
  [[ -z $fwd_pid ]] || kill "$fwd_pid" 2>/dev/null || true
  ip netns delete "$ns" 2>/dev/null || true
}
ip netns add "$ns"
trap cleanup EXIT
ip netns exec "$ns" sh -c 'ip link set lo up; ip link set lo multicast on; ip route replace 224.0.0.0/4 dev lo'
if [[ -n $forward ]]; then
  if command -v socat >/dev/null; then
    socat "TCP-LISTEN:$forward,bind=127.0.0.1,reuseaddr,fork" \
      "EXEC:ip netns exec $ns socat STDIO TCP\:127.0.0.1\:$forward" 2>/dev/null &
    fwd_pid=$!
    sleep 0.2
    kill -0 "$fwd_pid" 2>/dev/null ||
      { echo "private_netns.sh: cannot listen on 127.0.0.1:$forward (in use?): not forwarded" >&2; fwd_pid=""; }
  else
    echo "private_netns.sh: no socat (launch_scripts/install_deps.sh installs it): 127.0.0.1:$forward not forwarded" >&2
  fi
fi
rc=0
ip netns exec "$ns" "$@" || rc=$?
exit "$rc"
