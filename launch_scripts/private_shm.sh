#!/usr/bin/env bash
# Runs a command with a /dev/shm of its own: a tmpfs in a private mount namespace, gone with it.
# Fast DDS's shared-memory transport names its files by domain and port, so two node sets with
# one domain id open each other's segments whatever network namespace each is in; with a
# /dev/shm each (every process the command starts, `ip netns exec` too, sees the same one),
# multi-process tests run side by side, and a leak check sees its own files only. Needs root
# and util-linux unshare; otherwise it runs the command as it is (one such test at a time).
#   launch_scripts/private_shm.sh CMD [ARGS...]
set -euo pipefail
if (($# == 0)); then
  echo "usage: private_shm.sh CMD [ARGS...]" >&2
  exit 2
fi
if [[ $(id -u) -ne 0 ]] || ! command -v unshare >/dev/null; then
  exec "$@"
fi
exec unshare --mount --propagation private -- \
  sh -c 'mount -t tmpfs -o mode=1777 fcs_private_shm /dev/shm && exec "$@"' private_shm.sh "$@"
