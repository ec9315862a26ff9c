# shellcheck shell=bash
# Helpers of stop_nodeset.sh (sourced, not run).
#
# A node set's run directory (fcs_launch run, start_nodeset.sh) holds nodes.pids, the newest
# process of every node it started a line:
#   PID NAME START_TICKS EXE
# NAME is the node's name in its set (a standby's is its primary's + _standby), EXE the base
# name of its executable; START_TICKS is field 22 of /proc/PID/stat (start time since boot,
# in clock ticks). PID, start time and executable together tell a node from an unrelated
# process that reused its PID; nothing else is ever signalled.

# proc_stat_field PID N: field N (>= 3) of /proc/PID/stat, read after the
# command name (which may hold spaces and parentheses).
proc_stat_field() {
  local stat rest
  local -a f
  { stat=$(<"/proc/$1/stat"); } 2>/dev/null || return 1
  rest=${stat##*) }
  read -r -a f <<<"$rest"
  (($2 >= 3 && $2 - 3 < ${#f[@]})) || return 1
  printf '%s\n' "${f[$2 - 3]}"
}

# proc_start_ticks PID: the start time of PID (field 22 of /proc/PID/stat).
proc_start_ticks() {
  proc_stat_field "$1" 22
}

# proc_alive PID [START_TICKS]: PID runs (not a zombie) and, when given,
# started at START_TICKS (so it is the same process, not a reused PID).
proc_alive() {
  local state start
  state=$(proc_stat_field "$1" 3) || return 1
  [[ $state != Z && $state != X ]] || return 1
  if [[ -n ${2:-} ]]; then
    start=$(proc_start_ticks "$1") || return 1
    [[ $start == "$2" ]] || return 1
  fi
  return 0
}

# proc_exe_name PID: the base name of argv[0] of PID (empty for a zombie).
proc_exe_name() {
  local argv0=""
  IFS= read -r -d '' argv0 <"/proc/$1/cmdline" 2>/dev/null || [[ -n $argv0 ]] || return 1
  printf '%s\n' "${argv0##*/}"
}

# nodeset_newest_run ROOT: the newest ROOT/runs/nodeset-* directory (names
# sort by their UTC timestamp).
nodeset_newest_run() {
  local d newest=""
  for d in "$1"/runs/nodeset-*/; do
    [[ -d $d ]] || continue
    d=${d%/}
    [[ -z $newest || $d > $newest ]] && newest=$d
  done
  [[ -n $newest ]] || return 1
  printf '%s\n' "$newest"
}
