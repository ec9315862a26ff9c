#!/usr/bin/env bash
# Stops the node set of a start_nodeset.sh (or fcs_launch run) run.
#
#   launch_scripts/stop_nodeset.sh [RUN_DIR]    (default: the newest runs/nodeset-*)
#
# Signals only processes of RUN_DIR/nodes.pids that still run and are still
# the node they were (argv[0] and start time checked, so a reused PID is left
# alone). While the run's fcs_launch runs, it gets the SIGTERM and stops its
# nodes itself (one SIGTERM each, SIGKILL after its grace); otherwise the nodes
# left (they got SIGTERM when it died) get 5 s, then SIGTERM from here, then SIGKILL.
# Exit 0 when nothing of the run is left running, 1 if something could not be
# stopped, 2 for bad usage or no such run.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
# (SC1091: plain shellcheck does not follow it, shellcheck -x does)
# shellcheck source-path=SCRIPTDIR disable=SC1091
# shellcheck source=lib_nodeset.sh
source "$here/lib_nodeset.sh"
prog=stop_nodeset.sh
grace_s=5  # as start_nodeset.sh's FCS_STOP_GRACE_S default

usage_error() {
  printf '%s: %s\n' "$prog" "$1" >&2
  printf 'usage: launch_scripts/stop_nodeset.sh [RUN_DIR]   (default: the newest runs/nodeset-*)\n' >&2
  exit 2
}

case ${1:-} in
  -h | --help)
    sed -n '2,12s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"
    exit 0
    ;;
  -*) usage_error "unknown option '$1'" ;;
esac
(($# <= 1)) || usage_error "too many arguments: $*"
if (($# == 1)); then
  run_dir=$1
else
  run_dir=$(nodeset_newest_run "$repo") || usage_error "no run directory $repo/runs/nodeset-*; pass RUN_DIR"
fi
[[ -d $run_dir ]] || usage_error "no such run directory: $run_dir"
[[ -f $run_dir/nodes.pids ]] || usage_error "$run_dir has no nodes.pids: not the run directory of start_nodeset.sh or fcs_launch run"
printf 'run directory: %s\n' "$run_dir"

launcher="" lticks="" orphaned=0
if [[ -f $run_dir/launcher.pid ]]; then
  read -r lpid lticks _ <"$run_dir/launcher.pid" || true
  if [[ ${lpid:-} =~ ^[0-9]+$ ]] && proc_alive "$lpid" "${lticks:-}" && [[ $(proc_exe_name "$lpid" || true) == fcs_launch ]]; then
    launcher=$lpid
  else
    orphaned=1  # its nodes got SIGTERM when it died (PR_SET_PDEATHSIG) and are stopping
  fi
fi

declare -A name_of=() ticks_of=() exe_of=()
targets=()
while read -r pid name ticks exe _; do
  [[ ${pid:-} =~ ^[0-9]+$ ]] || continue
  exe=${exe:-${name:-}}
  if ! proc_alive "$pid" "${ticks:-}"; then
    printf 'not running        %-20s pid %s\n' "$name" "$pid"
    continue
  fi
  now=$(proc_exe_name "$pid" || true)
  if [[ $now != "$exe" ]]; then
    printf 'pid %s now runs "%s", not %s (%s): left alone\n' "$pid" "$now" "$exe" "${name:-?}"
    continue
  fi
  name_of[$pid]=$name
  ticks_of[$pid]=${ticks:-}
  exe_of[$pid]=$exe
  targets+=("$pid")
done <"$run_dir/nodes.pids"

if ((${#targets[@]} == 0)) && [[ -z $launcher ]]; then
  printf 'nothing of this run is running\n'
  exit 0
fi

running() {  # the targets still running (same process: start time checked)
  local pid
  for pid in "${targets[@]}"; do
    proc_alive "$pid" "${ticks_of[$pid]}" && printf '%s\n' "$pid"
  done
  return 0
}

wait_gone() {  # wait_gone TENTHS: until no target runs, at most TENTHS/10 s
  local i
  for ((i = 0; i < $1; i++)); do
    [[ -z $(running) ]] && return 0
    sleep 0.1
  done
  [[ -z $(running) ]]
}

if [[ -n $launcher ]]; then
  # One stop request per node: fcs_launch sends it (a node that gets a second
  # SIGTERM while stopping can hang or abort), then SIGKILLs after its grace.
  kill -TERM "$launcher" 2>/dev/null || true
  printf 'SIGTERM            %-20s pid %s (it stops its nodes)\n' fcs_launch "$launcher"
  wait_gone $(((grace_s + 3) * 10)) || true
elif ((orphaned)) && [[ -n $(running) ]] && ! wait_gone $((grace_s * 10)); then
  printf 'the launcher is gone: its nodes got SIGTERM then; waited %s s for them\n' "$grace_s"
fi
if [[ -z $launcher && -n $(running) ]]; then
  for pid in "${targets[@]}"; do
    kill -TERM "$pid" 2>/dev/null || true
    printf 'SIGTERM            %-20s pid %s\n' "${name_of[$pid]}" "$pid"
  done
  wait_gone $((grace_s * 10)) || true
fi
for pid in $(running); do
  # still the same process (start time), and still our binary
  if [[ $(proc_exe_name "$pid" || true) == "${exe_of[$pid]}" ]]; then
    kill -KILL "$pid" 2>/dev/null || true
    printf 'SIGKILL            %-20s pid %s (still running after SIGTERM)\n' "${name_of[$pid]}" "$pid"
  fi
done
wait_gone 20 || true

rc=0
for pid in "${targets[@]}"; do
  if proc_alive "$pid" "${ticks_of[$pid]}"; then
    printf 'STILL RUNNING      %-20s pid %s\n' "${name_of[$pid]}" "$pid"
    rc=1
  else
    printf 'stopped            %-20s pid %s\n' "${name_of[$pid]}" "$pid"
  fi
done
if [[ -n $launcher ]]; then
  for ((i = 0; i < 30; i++)); do
    proc_alive "$launcher" "$lticks" || break
    sleep 0.1
  done
  if proc_alive "$launcher" "$lticks"; then
    printf 'fcs_launch (pid %s) is still running\n' "$launcher"
    rc=1
  else
    printf 'stopped            %-20s pid %s\n' fcs_launch "$launcher"
  fi
fi
exit "$rc"
