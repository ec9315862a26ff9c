#!/usr/bin/env bash
# Starts the fcs node set (reference, noise, ekf, controller, an optional
# recorder, then the sensor source), watches it, and tears it down.
#
#   launch_scripts/start_nodeset.sh --mode lockstep|realtime
#       --sensors plant|replay:FILE|external --ekf in|out
#       [--duration S] [--record DIR] [--domain N] [--config DIR]
#       [--build DIR] [--run-dir DIR] [--secure DIR] [--respawn]
#       [--standby controller,ekf] [--vehicle NAME]
#
# See usage() below, or run it with --help.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
# (SC1091: plain shellcheck does not follow it, shellcheck -x does)
# shellcheck source-path=SCRIPTDIR disable=SC1091
# shellcheck source=lib_nodeset.sh
source "$here/lib_nodeset.sh"
prog=start_nodeset.sh

usage() {
  cat <<'EOF'
usage: launch_scripts/start_nodeset.sh --mode lockstep|realtime
           --sensors plant|replay:FILE|external --ekf in|out
           [--duration S] [--record DIR] [--domain N] [--config DIR]
           [--build DIR] [--run-dir DIR] [--secure DIR] [--respawn]
           [--standby controller,ekf] [--vehicle NAME]

Starts fcs_reference_node, fcs_noise_node, fcs_ekf_node, fcs_controller_node,
fcs_record (with --record) and, last, the sensor source, each with its log
(stdout + stderr) and PID file in the run directory, plus nodes.pids
("PID NAME START_TICKS" a line, read by stop_nodeset.sh).

  --mode lockstep|realtime  lockstep: the plant owns time and the run ends after
                            the scenario's last step; realtime: 200 Hz wall clock
  --sensors SOURCE          plant: the simulated plant (fcs_plant_node);
                            replay:FILE: fcs_replay FILE replays recorded
                            fcs/sensors/clean samples; external: no sensor source,
                            your own publisher provides fcs/sensors/clean
  --ekf in|out              the controller is fed by the EKF (in) or by the raw
                            measurements (out; the EKF still runs)
  --duration S              realtime: stop after S seconds (0 or none: run until
                            SIGINT/SIGTERM); a lockstep run ends by itself
  --record DIR              also run fcs_record --out DIR (the source waits for it)
  --domain N                DDS domain id, 0..232 (default 0)
  --config DIR              config directory (default: the nodes' built-in one,
                            config/ of the source tree)
  --build DIR               build directory holding nodes/fcs_* (default build;
                            a relative DIR is taken from the repository root)
  --run-dir DIR             run directory (default runs/nodeset-<UTC time> in the
                            repository root)
  --secure DIR              DDS-Security: every node gets --secure DIR (the files of
                            launch_scripts/make_security.sh DIR; docs/security.md)
  --respawn                 realtime only: restart a node that dies instead of
                            stopping the set (see below)
  --standby LIST            also start a hot standby of these nodes (controller,
                            ekf or both, comma separated): fcs_controller_node_standby
                            / fcs_ekf_node_standby, the same binary with --standby;
                            it computes every step, and its samples are used only
                            while the primary is silent (docs/fault-tolerance.md)
  --vehicle NAME            every node gets --vehicle NAME: the set's endpoints are in
                            that DDS partition, so several sets share a domain without
                            matching each other (a fleet, docs/fleets.md); an external
                            sensor source must publish with the same partition

The nodes use the local-only DDS profile of <config>/dds/profiles.xml (shared
memory and UDP on 127.0.0.1; with --respawn UDP on 127.0.0.1 only, fcs_local_udp,
so that a restarted node rejoins fast).

It exits 0 when the run ended and every node exited 0. If a node exits non-zero,
dies, or stops on its own too early, it stops the others and exits 1 naming
that node and its log. On SIGINT/SIGTERM/SIGHUP it stops every node it started
(SIGTERM, then SIGKILL after FCS_STOP_GRACE_S seconds, default 5) and exits 0
if this was an open-ended realtime run that stopped cleanly, else 128+signal.
Bad arguments or missing binaries: exit 2, nothing started.

With --respawn (realtime runs; a lockstep run cannot rejoin mid-run, so
--respawn with --mode lockstep is a usage error) a node that dies (killed by a
signal, or exit non-zero) is started again with the same options, after a
back-off: 0.5 s, doubling at each new death to at most 8 s; delay and attempt
count start over once the node stayed up 10 s. Each restart is logged (to
stderr and RUN/respawn.log) with the node, its old PID, how it died, the
attempt number and the delay; the old log is kept as RUN/NAME.log.N (N: the
restart that replaced it) and nodes.pids/NAME.pid name the new process. With
--duration, a restarted node runs for what is left of it. After
FCS_RESPAWN_MAX_ATTEMPTS restarts in a row (default 5, 1..100) a further death
stops the set as without --respawn: exit 1 naming the node. Not restarted: a
node that exits 0 too early, a death too close to the end of a --duration run
(less than the back-off + 1 s left), and fcs_record (a new recorder would
start its CSV files over): each stops the set as without --respawn.
SIGINT/SIGTERM/SIGHUP stop everything; a restart still waiting is dropped.
EOF
}

usage_error() {
  printf '%s: %s\n' "$prog" "$1" >&2
  printf "(run '%s --help' for the usage)\n" "$prog" >&2
  exit 2
}

declare -A allowed=(
  [--mode]="lockstep or realtime"
  [--sensors]="plant, replay:FILE or external"
  [--ekf]="in or out"
  [--duration]="seconds, a number from 0 to 86400"
  [--record]="a directory for the recording"
  [--domain]="a DDS domain id from 0 to 232"
  [--config]="a config directory"
  [--build]="a build directory"
  [--run-dir]="a directory for logs and PID files"
  [--standby]="controller, ekf or controller,ekf"
  [--secure]="a directory made by launch_scripts/make_security.sh"
  [--vehicle]="a vehicle name, 1 to 64 letters, digits, '_', '-' or '.'"
)

# ---------------------------------------------------------------- respawn (--respawn)
# Supervision of a realtime run: a node that dies is started again after a
# back-off instead of stopping the set. Kept apart from the rest: the hooks are
# respawn_note_start (start_node), respawn_schedule (on_ended), respawn_due and
# rs_at (the watch loop), respawn_cancel (on_signal), respawn_summary (the
# final word). State per node NAME (one process per NAME).
# No command here holds two command substitutions: bash 5.2 fails to parse a
# trap's action ("unexpected EOF while looking for matching `)'", exit 2)
# when the signal comes while it runs such a command (seen with SIGTERM right
# after a restart was scheduled); printf -v and parameter expansion instead.
respawn_first_ms=500 respawn_cap_ms=8000 respawn_reset_ms=10000 respawn_late_ms=1000
respawn_max=5
respawn_run_end_ms=""                     # with --duration: when the run ends
declare -A rs_args=() rs_self=() rs_started=() rs_streak=() rs_total=() rs_at=() rs_old=()
_now=0 rs_summary=""

respawn_check_settings() {  # FCS_RESPAWN_MAX_ATTEMPTS, checked with the arguments
  respawn_max=${FCS_RESPAWN_MAX_ATTEMPTS:-5}
  if ! [[ $respawn_max =~ ^[0-9]+$ ]] || ((10#$respawn_max < 1 || 10#$respawn_max > 100)); then
    usage_error "bad FCS_RESPAWN_MAX_ATTEMPTS '$respawn_max' (with --respawn): allowed a whole number of restarts from 1 to 100"
  fi
  respawn_max=$((10#$respawn_max))
}

respawn_now() {  # sets _now: milliseconds since boot (monotonic, /proc/uptime), without a fork
  local up
  read -r up _ </proc/uptime
  _now=$((10#${up%.*} * 1000 + 10#${up#*.} * 10))
}

respawn_secs() {  # respawn_secs VAR MS: VAR="0.5", "1", "7.35" (seconds, for messages and --duration)
  local frac
  printf -v frac '%03d' "$(($2 % 1000))"
  frac=${frac%0}
  frac=${frac%0}
  frac=${frac%0}
  printf -v "$1" '%d%s' "$(($2 / 1000))" "${frac:+.$frac}"
}

respawn_log() {  # respawn_log TEXT: a line of RUN/respawn.log, with the UTC time
  local ms=${EPOCHREALTIME#*.}
  TZ=UTC printf '%(%H:%M:%S)T.%s %s\n' -1 "${ms:0:3}" "$1" >>"$run_dir/respawn.log"
}

# respawn_note_start PID NAME SELF_END ARGS...: remembers how NAME was started.
respawn_note_start() {
  ((respawn)) || return 0
  local name=$2
  rs_self[$name]=$3
  shift 3
  printf -v "rs_args[$name]" '%s\x1f' "$@"
  respawn_now
  rs_started[$name]=$_now
  if [[ -n $duration && -z $respawn_run_end_ms ]]; then
    local int=${duration%%.*} frac=""  # (--duration is checked: digits and at most one '.')
    [[ $duration == *.* ]] && frac=${duration#*.}
    frac=${frac}000
    respawn_run_end_ms=$((_now + 10#${int:-0} * 1000 + 10#${frac:0:3}))
  fi
}

# respawn_schedule PID NAME RC: NAME (PID) died with RC; schedules its restart
# and returns 0, or returns 1 (not to be restarted: the caller fails as without
# --respawn). Stops the set (fail) when the attempts are used up.
respawn_schedule() {
  ((respawn)) || return 1
  local pid=$1 name=$2 rc=$3 attempt delay how secs log
  [[ $name != fcs_record && -n ${rs_args[$name]+set} ]] || return 1
  how=$(describe_exit "$name (pid $pid)" "$rc")
  log=$(log_of "$name")
  respawn_now
  if ((_now - ${rs_started[$name]} >= respawn_reset_ms)); then
    rs_streak[$name]=0  # it stayed up long enough: back-off and attempts start over
  fi
  attempt=$((${rs_streak[$name]:-0} + 1))
  if ((attempt > respawn_max)); then
    fail "$how again: gave up after $respawn_max restart(s) in a row (FCS_RESPAWN_MAX_ATTEMPTS=$respawn_max), see $log" "$name"
  fi
  delay=$((respawn_first_ms << (attempt - 1 < 5 ? attempt - 1 : 5)))
  ((delay <= respawn_cap_ms)) || delay=$respawn_cap_ms
  if [[ -n $respawn_run_end_ms ]] && ((respawn_run_end_ms - _now - delay < respawn_late_ms)); then
    respawn_secs secs $((delay + respawn_late_ms))
    say_err "respawn: $how less than $secs s before the end of the run: not restarted"
    return 1
  fi
  rs_streak[$name]=$attempt
  rs_at[$name]=$((_now + delay))
  rs_old[$name]=$pid
  respawn_secs secs "$delay"
  say_err "respawn: $how; restart $attempt of $respawn_max in $secs s"
  respawn_log "respawn: $how; restart $attempt of $respawn_max in $secs s"
  return 0
}

# respawn_due: starts the nodes whose back-off is over (with what is left of
# --duration), in the old process's place in the start order.
respawn_due() {
  local name old new i n log rest
  local -a args
  for name in "${!rs_at[@]}"; do
    respawn_now
    ((_now >= ${rs_at[$name]})) || continue
    old=${rs_old[$name]}
    unset "rs_at[$name]" "rs_old[$name]"
    args=()
    rest=${rs_args[$name]}
    while [[ -n $rest ]]; do
      args+=("${rest%%$'\x1f'*}")
      rest=${rest#*$'\x1f'}
    done
    if [[ -n $respawn_run_end_ms ]]; then
      for ((i = 0; i + 1 < ${#args[@]}; i++)); do
        if [[ ${args[i]} == --duration ]]; then
          respawn_secs rest $((respawn_run_end_ms - _now))
          args[i + 1]=$rest
        fi
      done
    fi
    n=$((${rs_total[$name]:-0} + 1))
    rs_total[$name]=$n
    log=$(log_of "$name")
    [[ -e $log ]] && mv -f -- "$log" "$log.$n"
    start_node "$name" "${rs_self[$name]}" "${args[@]}"
    new=${order[-1]}
    # the new process takes the old one's place (teardown signals the source first)
    for ((i = 0; i < ${#order[@]} - 1; i++)); do
      if [[ ${order[i]} == "$old" ]]; then
        order[i]=$new
        unset 'order[-1]'
        break
      fi
    done
    # nodes.pids: the new line replaces the old one (stop_nodeset.sh checks PID and start time)
    grep -v "^$old " "$run_dir/nodes.pids" >"$run_dir/nodes.pids.tmp" || true
    mv -f -- "$run_dir/nodes.pids.tmp" "$run_dir/nodes.pids"
    say "respawned $name: pid $new replaces pid $old (restart ${rs_streak[$name]} of $respawn_max; old log $log.$n)"
    respawn_log "respawned $name: pid $new replaces pid $old"
  done
}

respawn_cancel() {  # on a stop request: the restarts still to come are dropped, each said
  local name
  for name in "${!rs_at[@]}"; do
    say_err "respawn: $name (died as pid ${rs_old[$name]}) was waiting for restart ${rs_streak[$name]}: not restarted, the set is stopping"
    unset "rs_at[$name]"
  done
}

respawn_summary() {  # sets rs_summary: " (restarted: NAME Nx, ...)", or "" without restarts
  local name out=""
  for name in "${!rs_total[@]}"; do
    out+="${out:+, }$name ${rs_total[$name]}x"
  done
  rs_summary=${out:+ (restarted: $out)}
}

# ---------------------------------------------------------------- arguments
mode="" sensors="" ekf="" duration="" record="" domain=0 config="" build=build run_dir="" respawn=0
secure="" standby="" vehicle=""
while (($# > 0)); do
  opt=$1 val="" inline=0
  if [[ $opt == --*=* ]]; then
    val=${opt#*=} opt=${opt%%=*} inline=1
  fi
  case $opt in
    -h | --help)
      usage
      exit 0
      ;;
    --respawn)
      ((!inline)) || usage_error "--respawn takes no value (got '--respawn=$val')"
      respawn=1
      shift
      continue
      ;;
    --mode | --sensors | --ekf | --duration | --record | --domain | --config | --build | --run-dir | --secure | --standby | --vehicle)
      if ((!inline)); then
        if (($# < 2)) || [[ $2 == --* ]]; then
          usage_error "$opt needs a value: ${allowed[$opt]}"
        fi
        val=$2
        shift
      fi
      ;;
    -*)
      usage_error "unknown option '$opt' (allowed: --mode --sensors --ekf --duration --record --domain --config --build --run-dir --secure --standby --vehicle --respawn --help)"
      ;;
    *) usage_error "unexpected argument '$opt' (the script takes options only; see --help)" ;;
  esac
  shift
  case $opt in
    --mode) mode=$val ;;
    --sensors) sensors=$val ;;
    --ekf) ekf=$val ;;
    --duration) duration=$val ;;
    --record) record=$val ;;
    --domain) domain=$val ;;
    --config) config=$val ;;
    --build) build=$val ;;
    --run-dir) run_dir=$val ;;
    --secure) secure=$val ;;
    --standby) standby=$val ;;
    --vehicle) vehicle=$val ;;
  esac
done

case $mode in
  lockstep | realtime) ;;
  "") usage_error "--mode is required: lockstep or realtime" ;;
  *) usage_error "bad --mode '$mode': allowed lockstep or realtime" ;;
esac
replay_file=""
case $sensors in
  plant | external) ;;
  replay:*)
    replay_file=${sensors#replay:}
    [[ -n $replay_file ]] || usage_error "--sensors replay:FILE needs a FILE, the recording to replay (e.g. --sensors replay:runs/rec/sensors_clean.csv)"
    [[ -e $replay_file && -r $replay_file ]] || usage_error "replay FILE '$replay_file' does not exist or is not readable (--sensors replay:FILE)"
    replay_file=$(realpath -m -- "$replay_file")
    ;;
  "") usage_error "--sensors is required: plant, replay:FILE or external" ;;
  *) usage_error "bad --sensors '$sensors': allowed plant, replay:FILE or external" ;;
esac
standby_controller=0 standby_ekf=0
if [[ -n $standby ]]; then
  IFS=, read -ra standby_list <<<"$standby"
  for s in "${standby_list[@]}"; do
    case $s in
      controller) standby_controller=1 ;;
      ekf) standby_ekf=1 ;;
      *) usage_error "bad --standby '$standby': allowed ${allowed[--standby]}" ;;
    esac
  done
fi
case $ekf in
  in | out) ;;
  "") usage_error "--ekf is required: in or out" ;;
  *) usage_error "bad --ekf '$ekf': allowed in or out" ;;
esac
if [[ -n $duration ]]; then
  if ! [[ $duration =~ ^([0-9]+([.][0-9]*)?|[.][0-9]+)$ ]] ||
    ! awk -v d="$duration" 'BEGIN { exit !(d + 0 <= 86400) }'; then
    usage_error "bad --duration '$duration': allowed ${allowed[--duration]}"
  fi
  if [[ $mode == lockstep ]]; then
    printf '%s: note: --duration applies to realtime runs; a lockstep run ends after the scenario'"'"'s last step (ignored)\n' "$prog" >&2
    duration=""
  elif awk -v d="$duration" 'BEGIN { exit !(d + 0 == 0) }'; then
    duration=""  # 0: until signalled, as the nodes read it
  fi
fi
if ((respawn)); then
  [[ $mode == realtime ]] || usage_error "--respawn applies to realtime runs only: a lockstep run cannot rejoin a restarted node mid-run (use --mode realtime, or drop --respawn)"
  respawn_check_settings
fi
if ! [[ $domain =~ ^[0-9]+$ ]] || ((10#$domain > 232)); then
  usage_error "bad --domain '$domain': allowed ${allowed[--domain]}"
fi
domain=$((10#$domain))
if [[ -n $vehicle && ! $vehicle =~ ^[A-Za-z0-9_.-]{1,64}$ ]]; then
  usage_error "bad --vehicle '$vehicle': allowed ${allowed[--vehicle]}"
fi
if [[ -n $config ]]; then
  [[ -d $config ]] || usage_error "--config '$config' is not a directory"
  config=$(realpath -m -- "$config")
fi
if [[ -n $record ]]; then
  [[ ! -e $record || -d $record ]] || usage_error "--record '$record' exists and is not a directory"
  record=$(realpath -m -- "$record")
fi
if [[ -n $secure ]]; then
  # (each node checks its own files and names a missing one; this catches a wrong DIR early)
  [[ -d $secure && -r $secure/ca_cert.pem && -r $secure/governance.smime ]] ||
    usage_error "--secure '$secure' is not a directory made by launch_scripts/make_security.sh (no readable ca_cert.pem and governance.smime)"
  secure=$(realpath -m -- "$secure")
fi
[[ $build == /* ]] || build=$repo/$build
bin_dir=$(realpath -m -- "$build/nodes")

case $sensors in
  plant) source_bin=fcs_plant_node ;;
  replay:*) source_bin=fcs_replay ;;
  *) source_bin="" ;;
esac
needed=(fcs_reference_node fcs_noise_node fcs_ekf_node fcs_controller_node)
[[ -n $record ]] && needed+=(fcs_record)
[[ -n $source_bin ]] && needed+=("$source_bin")
missing=()
for b in "${needed[@]}"; do
  [[ -x $bin_dir/$b ]] || missing+=("$b")
done
if ((${#missing[@]} > 0)); then
  printf '%s: missing node binaries in %s: %s\n' "$prog" "$bin_dir" "${missing[*]}" >&2
  printf 'build them with launch_scripts/build.sh (or point --build at your build directory)\n' >&2
  exit 2
fi

if [[ -z $run_dir ]]; then
  base=$repo/runs/nodeset-$(date -u +%Y%m%dT%H%M%SZ)
  run_dir=$base
  n=1
  while ! mkdir -p "$(dirname "$base")" || ! mkdir "$run_dir" 2>/dev/null; do
    n=$((n + 1))
    ((n < 100)) || usage_error "cannot create a run directory $base-N"
    run_dir=$base-$n
  done
else
  run_dir=$(realpath -m -- "$run_dir")
  [[ ! -e $run_dir/nodes.pids ]] || usage_error "--run-dir '$run_dir' already holds a run (nodes.pids); pick another one"
  mkdir -p "$run_dir" || usage_error "cannot create --run-dir '$run_dir'"
fi

# ---------------------------------------------------------------- processes
grace_s=${FCS_STOP_GRACE_S:-5}  # > a node's stop: loop end, 1 s ack wait, 2 s teardown watchdog
[[ $grace_s =~ ^[0-9]+$ ]] || grace_s=5
finish_s=15          # once one node ended by itself, the others have this long to end too
declare -A names=() ticks=() live=() self_end=() signalled=()
order=()             # PIDs in start order
tearing_down=0 hurry=0
problems=()          # what went wrong while stopping
errfd=2              # the caller's stderr (fd 3 once the shell's own stderr goes to launcher.log)

log_of() { printf '%s/%s.log' "$run_dir" "$1"; }

say() { printf '%s\n' "$*"; }
say_err() { printf '%s: %s\n' "$prog" "$*" >&"$errfd"; }

# describe_exit NAME RC: "NAME exited RC" or "NAME was killed by SIGx".
describe_exit() {
  if (($2 > 128)) && [[ -n $(kill -l "$(($2 - 128))" 2>/dev/null) ]]; then
    printf '%s was killed by SIG%s (exit %d)' "$1" "$(kill -l "$(($2 - 128))")" "$2"
  else
    printf '%s exited %d' "$1" "$2"
  fi
}

# start_node NAME SELF_END ARGS...: starts bin_dir/NAME ARGS... (NAME_standby: bin_dir/NAME --standby ARGS...) in the
# background with its log; SELF_END=1 when it ends by itself at the end of the
# run. Job control is on for the fork only: the node gets a process group of
# its own, so a Ctrl-C on the terminal reaches this script only, and each node
# gets a single SIGTERM, from teardown (a second one can hang or crash a
# stopping node).
start_node() {
  local name=$1 self=$2 pid bin=${1%_standby}
  shift 2
  [[ $bin == "$name" || ${1:-} == --standby ]] || set -- --standby "$@"  # (a respawn passes it again)
  printf '%q ' "$bin_dir/$bin" "$@" >>"$run_dir/commands.txt"
  printf '\n' >>"$run_dir/commands.txt"
  set -m
  # (the subshell restores SIGPIPE, ignored by this script, then becomes the node)
  (
    trap - PIPE
    exec "$bin_dir/$bin" "$@"
  ) </dev/null >"$(log_of "$name")" 2>&1 3>&- &
  pid=$!
  set +m
  names[$pid]=$name
  live[$pid]=1
  order+=("$pid")
  self_end[$pid]=$self
  ticks[$pid]=$(proc_start_ticks "$pid" || true)
  printf '%s\n' "$pid" >"$run_dir/$name.pid"
  printf '%s %s %s\n' "$pid" "$name" "${ticks[$pid]}" >>"$run_dir/nodes.pids"
  printf 'started %-20s pid %s\n' "$name" "$pid"
  respawn_note_start "$pid" "$name" "$self" "$@"
}

# reap_ended: collects the exit status of started processes that are gone;
# calls on_ended PID NAME RC for each (unless tearing down).
reap_ended() {
  local pid rc
  for pid in "${order[@]}"; do
    [[ -n ${live[$pid]:-} ]] || continue
    proc_alive "$pid" "${ticks[$pid]}" && continue
    rc=0
    wait "$pid" || rc=$?
    unset "live[$pid]"
    if ((tearing_down)); then
      # killed by our own SIGTERM (before it set up its handler): stopped, not failed
      if ((rc != 0)) && ! [[ $rc == 143 && ${signalled[$pid]:-} == TERM ]]; then
        problems+=("also: $(describe_exit "${names[$pid]}" "$rc"), see $(log_of "${names[$pid]}")")
      fi
    else
      on_ended "$pid" "${names[$pid]}" "$rc"
    fi
  done
}

some_not_up() {  # true while a running node has not logged "up:" (signal handler and DDS endpoints set up)
  local pid
  for pid in "${order[@]}"; do
    [[ -n ${live[$pid]:-} ]] || continue
    grep -q '\] up: ' "$(log_of "${names[$pid]}")" 2>/dev/null || return 0
  done
  return 1
}

live_count() {
  local pid n=0
  for pid in "${order[@]}"; do
    [[ -n ${live[$pid]:-} ]] && n=$((n + 1))
  done
  printf '%d\n' "$n"
}

# teardown: one SIGTERM to every started process still running (the source
# first), SIGKILL to those still there after grace_s (or at once on a second
# SIGINT/SIGTERM); only PIDs this script started, each checked against its
# start time. Never a second SIGTERM: a node must get one stop request only.
teardown() {
  local pid i waited=0 last=${!:-}
  tearing_down=1
  trap 'hurry=1' INT TERM HUP
  # a signal between a fork and its bookkeeping in start_node
  if [[ -n $last && -z ${names[$last]:-} ]]; then
    names[$last]="child $last"
    ticks[$last]=""
    live[$last]=1
    order+=("$last")
  fi
  reap_ended
  (($(live_count) > 0)) || return 0
  # A node that has not logged "up:" yet may not have its signal handler: a
  # SIGTERM would kill it outright, leaving its shared-memory files behind.
  # Give such nodes up to 2 s to get there.
  for ((i = 0; i < 20 && !hurry; i++)); do
    some_not_up || break
    sleep 0.1
    reap_ended
  done
  for ((i = ${#order[@]} - 1; i >= 0; i--)); do
    pid=${order[i]}
    if [[ -n ${live[$pid]:-} && -z ${signalled[$pid]:-} ]] && proc_alive "$pid" "${ticks[$pid]}"; then
      kill -TERM "$pid" 2>/dev/null || true
      signalled[$pid]=TERM
    fi
  done
  while (($(live_count) > 0 && waited < grace_s * 10 && !hurry)); do
    sleep 0.1
    waited=$((waited + 1))
    reap_ended
  done
  for pid in "${order[@]}"; do
    if [[ -n ${live[$pid]:-} ]] && proc_alive "$pid" "${ticks[$pid]}"; then
      kill -KILL "$pid" 2>/dev/null || true
      signalled[$pid]=KILL
      if ((hurry)); then
        problems+=("${names[$pid]} killed (SIGKILL) on a second signal, see $(log_of "${names[$pid]}")")
      else
        problems+=("${names[$pid]} did not stop within ${grace_s} s of SIGTERM: killed (SIGKILL), see $(log_of "${names[$pid]}")")
      fi
    fi
  done
  for pid in "${order[@]}"; do
    if [[ -n ${live[$pid]:-} ]]; then
      wait "$pid" || true
      unset "live[$pid]"
    fi
  done
}

finish() {  # finish RC MESSAGE [quiet]: the final word (unless quiet), also kept in RUN/result
  local rc=$1 msg=$2
  if [[ ${3:-} != quiet ]]; then
    if ((rc == 0)); then
      say "$msg"
    else
      say_err "$msg"
    fi
  fi
  printf '%d %s\n' "$rc" "$msg" >"$run_dir/result"
  trap - EXIT
  exit "$rc"
}

report_problems() {
  local p
  for p in "${problems[@]}"; do
    say_err "$p"
  done
}

# fail MESSAGE [NAME]: stops everything, shows the end of NAME's log, exits 1.
fail() {
  local msg=$1 name=${2:-}
  say_err "$msg"
  if [[ -n $name && -s $(log_of "$name") ]]; then
    {
      printf -- '--- last lines of %s:\n' "$(log_of "$name")"
      tail -n 8 "$(log_of "$name")" | sed 's/^/  /'
      printf -- '---\n'
    } >&"$errfd"
  fi
  teardown
  report_problems
  finish 1 "$msg" quiet
}

finish_deadline=""
on_ended() {  # on_ended PID NAME RC
  local pid=$1 name=$2 rc=$3
  if ((rc != 0)) && respawn_schedule "$pid" "$name" "$rc"; then
    return 0
  fi
  if ((rc != 0)); then
    fail "$(describe_exit "$name" "$rc"), see $(log_of "$name")" "$name"
  fi
  if [[ -z ${self_end[$pid]} ]]; then
    fail "$name stopped on its own (exit 0) before the run ended, see $(log_of "$name")" "$name"
  fi
  printf 'ended   %-20s exit 0\n' "$name"
  [[ -n $finish_deadline ]] || finish_deadline=$((SECONDS + finish_s))
}

on_signal() {  # on_signal SIGNAME SIGNUM
  say_err "SIG$1: stopping the node set"
  respawn_cancel
  teardown
  report_problems
  if [[ $mode == realtime && -z $duration && ${#problems[@]} -eq 0 ]]; then
    finish 0 "stopped on SIG$1: every node exited 0; logs in $run_dir"
  fi
  finish $((128 + $2)) "interrupted by SIG$1; logs in $run_dir"
}

on_exit() {  # an error of this script itself (set -e): still stop everything
  local rc=$?
  teardown
  report_problems
  say_err "unexpected error (exit $rc), see $run_dir/launcher.log" || true
  printf '%d unexpected error, see launcher.log\n' "$rc" >"$run_dir/result"
  exit "$rc"
}

: >"$run_dir/nodes.pids"
printf '%s %s\n' "$$" "$(proc_start_ticks "$$" || true)" >"$run_dir/launcher.pid"
# This shell's own stderr (job notices, errors) to launcher.log, messages to the caller's stderr.
exec 3>&2 2>>"$run_dir/launcher.log"
errfd=3
trap on_exit EXIT
trap 'on_signal INT 2' INT
trap 'on_signal TERM 15' TERM
trap 'on_signal HUP 1' HUP
# A closed stdout (| head) makes a message fail (set -e: on_exit, teardown)
# instead of killing this script by SIGPIPE with its nodes left running.
trap '' PIPE
say "run directory: $run_dir"
say "mode $mode, sensors $sensors, EKF $ekf, domain $domain${vehicle:+, vehicle $vehicle}${duration:+, $duration s}${secure:+, DDS-Security $secure}"

common=(--mode "$mode" --domain "$domain")
[[ -n $config ]] && common+=(--config "$config")
[[ -n $duration ]] && common+=(--duration "$duration")
[[ -n $secure ]] && common+=(--secure "$secure")
[[ -n $vehicle ]] && common+=(--vehicle "$vehicle")
# A restarted node rejoins over UDP in well under a second; over shared memory it waits 1 s
# for the health check of the dead node's port first (config/dds/profiles.xml fcs_local_udp).
((respawn)) && common+=(--profile fcs_local_udp)
ends=0
[[ $mode == lockstep || -n $duration ]] && ends=1

start_node fcs_reference_node "$ends" "${common[@]}"
start_node fcs_noise_node "$ends" "${common[@]}"
start_node fcs_ekf_node "$ends" "${common[@]}"
start_node fcs_controller_node "$ends" "${common[@]}" --ekf "$ekf"
expect=(fcs_noise_node fcs_ekf_node fcs_controller_node fcs_reference_node)
if ((standby_ekf)); then
  start_node fcs_ekf_node_standby "$ends" "${common[@]}"
  expect+=(fcs_ekf_node_standby)
fi
if ((standby_controller)); then
  start_node fcs_controller_node_standby "$ends" "${common[@]}" --ekf "$ekf"
  expect+=(fcs_controller_node_standby)
fi
if [[ -n $record ]]; then
  # In lockstep the recorder runs until this script stops it after the run;
  # in realtime it ends with --duration like the others.
  record_ends=0
  [[ -n $duration ]] && record_ends=1
  start_node fcs_record "$record_ends" "${common[@]}" --out "$record"
  expect+=(fcs_record)
  say "recording to $record"
fi
# No pause before the source: it waits for every expected node's READY, and a
# lockstep sample written before a subscriber matched still reaches it
# (TRANSIENT_LOCAL, config/dds/profiles.xml).
case $sensors in
  plant) start_node fcs_plant_node "$ends" "${common[@]}" --expect "${expect[@]}" ;;
  replay:*) start_node fcs_replay "$ends" "$replay_file" "${common[@]}" --expect "${expect[@]}" ;;
  external)
    # fcs_reference_node steps on fcs/clock (in both modes), so the publisher provides it too
    if [[ $mode == lockstep ]]; then
      say "sensor source: external (publish fcs/sensors/clean and fcs/clock, step by step, on domain $domain)"
    else
      say "sensor source: external (publish fcs/sensors/clean and fcs/clock on domain $domain)"
    fi
    ;;
esac

if ((ends)); then
  if [[ $mode == lockstep ]]; then until="the last lockstep step"; else until="$duration s"; fi
  say "running until $until; Ctrl-C or launch_scripts/stop_nodeset.sh $run_dir stops it"
else
  say "running until SIGINT/SIGTERM (Ctrl-C, or launch_scripts/stop_nodeset.sh $run_dir)"
fi

# ---------------------------------------------------------------- watch
run_deadline=""
if [[ -n $duration ]]; then
  run_deadline=$((SECONDS + $(awk -v d="$duration" 'BEGIN { printf "%d", d + 0.999 }') + 60))
fi
while :; do
  reap_ended
  respawn_due
  pending_self=0
  pending=()
  for pid in "${order[@]}"; do
    [[ -n ${live[$pid]:-} ]] || continue
    pending+=("${names[$pid]}")
    [[ ${self_end[$pid]} == 1 ]] && pending_self=$((pending_self + 1))
  done
  for name in "${!rs_at[@]}"; do  # (--respawn) a node waiting for its restart is still to come
    pending+=("$name")
    pending_self=$((pending_self + 1))
  done
  if ((ends && pending_self == 0)); then
    # The run ended; what is left (the lockstep recorder) is stopped now, after
    # a moment for the last samples in flight.
    if ((${#pending[@]} > 0)); then
      sleep 0.5
      say "stopping ${pending[*]}"
    fi
    teardown
    if ((${#problems[@]} > 0)); then
      report_problems
      finish 1 "the run ended but stopping failed: ${problems[0]}"
    fi
    respawn_summary
    finish 0 "node set finished: every node exited 0$rs_summary; logs in $run_dir"
  fi
  if [[ -n $finish_deadline ]] && ((SECONDS > finish_deadline)); then
    fail "the run ended but ${pending[*]} did not end within ${finish_s} s, see the logs in $run_dir"
  fi
  if [[ -n $run_deadline ]] && ((SECONDS > run_deadline)); then
    fail "still running 60 s past --duration: ${pending[*]}, see the logs in $run_dir"
  fi
  sleep 0.2
done
