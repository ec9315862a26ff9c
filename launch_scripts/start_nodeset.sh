#!/usr/bin/env bash
# Starts a node set with fcs_launch (build/nodes/fcs_launch run, docs/node-sets.md): the
# documented entry point with the options it always had, so that scripts keep working.
# It checks its options, picks the set (--sensors, or --set), and execs fcs_launch, which
# starts, supervises (fcs/health, exit codes, --respawn) and stops the nodes.
#
#   launch_scripts/start_nodeset.sh --mode lockstep|realtime
#       --sensors plant|replay:FILE|external | --set NAME|FILE   --ekf in|out
#       [--duration S] [--record DIR [--record-format mcap|csv]] [--domain N] [--config DIR]
#       [--build DIR] [--run-dir DIR] [--secure DIR] [--respawn]
#       [--standby controller,ekf] [--vehicle NAME] [--view]
#
# See usage() below, or run it with --help.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
prog=start_nodeset.sh

usage() {
  cat <<'USAGE'
usage: launch_scripts/start_nodeset.sh --mode lockstep|realtime
           --sensors plant|replay:FILE|external | --set NAME|FILE   --ekf in|out
           [--duration S] [--record DIR [--record-format mcap|csv]] [--domain N] [--config DIR]
           [--build DIR] [--run-dir DIR] [--secure DIR] [--respawn]
           [--standby controller,ekf] [--vehicle NAME] [--view]

Starts a node set through fcs_launch (BUILD/nodes/fcs_launch run; docs/node-sets.md):
the set's nodes, the sensor source last, each with its log (stdout + stderr) and PID
file in the run directory, plus nodes.pids ("PID NAME START_TICKS EXE" a line, read by
stop_nodeset.sh). The sets are declared in config/nodesets/*.yaml.

  --mode lockstep|realtime  lockstep: the plant owns time and the run ends after
                            the scenario's last step; realtime: 200 Hz wall clock
  --sensors SOURCE          plant: the set sim, the simulated plant (fcs_plant_node);
                            replay:FILE: the set replay, fcs_replay FILE replays recorded
                            fcs/sensors/clean samples; external: the set external, no
                            sensor source: your own publisher provides fcs/sensors/clean
                            and fcs/clock (docs/real-sensors.md)
  --set NAME|FILE           instead of --sensors: a shipped set (sim, replay, external,
                            sensor_publisher) or your own node-set file
  --ekf in|out              the controller is fed by the EKF (in) or by the raw
                            measurements (out; the EKF still runs)
  --duration S              realtime: stop after S seconds (0 or none: run until
                            SIGINT/SIGTERM); lockstep: the run's length in sim
                            seconds (0 or none: the scenario's duration_s); a lockstep
                            run ends by itself
  --record DIR              also run the set's recorder, fcs_record --out DIR (the source
                            waits for it)
  --view                    also run the set's live view, fcs_bridge (when: view in the set
                            file): the dashboard at http://127.0.0.1:8765/ and Foxglove's
                            WebSocket ws://127.0.0.1:8765 (docs/live-view.md); the source
                            does not wait for it
  --record-format F         with --record: mcap (default: DIR/run.mcap, Foxglove opens
                            it) or csv (DIR/<topic>.csv, one file a topic)
  --domain N                DDS domain id, 0..232 (default 0)
  --config DIR              config directory (default: the nodes' built-in one,
                            config/ of the source tree)
  --build DIR               build directory holding nodes/fcs_launch and the nodes
                            (default build; a relative DIR is taken from the repository root)
  --run-dir DIR             run directory (default runs/nodeset-<UTC time> in the
                            repository root)
  --secure DIR              DDS-Security: every node gets --secure DIR (the files of
                            launch_scripts/make_security.sh DIR; docs/security.md)
  --respawn                 realtime only: restart a node that dies or hangs instead of
                            stopping the set (see below)
  --standby LIST            also start a hot standby of these nodes (controller,
                            ekf or both, comma separated): NODE_standby, the same
                            binary with --standby;
                            it computes every step, and its samples are used only
                            while the primary is silent (docs/fault-tolerance.md)
  --vehicle NAME            every node gets --vehicle NAME: the set's endpoints are in
                            that DDS partition, so several sets share a domain without
                            matching each other (a fleet, docs/fleets.md); an external
                            sensor source must publish with the same partition

The nodes use the local-only DDS profile of <config>/dds/profiles.xml (shared
memory and UDP on 127.0.0.1; with --respawn UDP on 127.0.0.1 only, fcs_local_udp,
so that a restarted node rejoins fast).

It exits 0 when the run ended and every node exited 0. If a flight node exits
non-zero, dies, or stops on its own too early, it stops the others and exits 1
naming that node and its log; a monitor (the recorder) that dies is logged and the
flight goes on. fcs_launch knows each node READY/RUNNING/DEGRADED from fcs/health.
On SIGINT/SIGTERM/SIGHUP it stops every node it started (SIGTERM, the source
first, then SIGKILL after FCS_STOP_GRACE_S seconds, default 5, or at once on a
second signal) and exits 0 if this was an open-ended realtime run that stopped
cleanly, else 128+signal. If fcs_launch itself is killed (SIGKILL), its nodes end
by themselves. Bad arguments or missing binaries: exit 2, nothing started.

With --respawn (realtime runs; a lockstep run cannot rejoin mid-run, so
--respawn with --mode lockstep is a usage error) a node that dies (killed by a
signal, or exit non-zero) or hangs (silent on fcs/health for 2 s) is started again
with the same options, after a back-off: 0.5 s, doubling at each new death to at
most 8 s; delay and attempt count start over once the node stayed up 10 s. Each
restart is logged (to stderr and RUN/respawn.log) with the node, its old PID, how
it died, the attempt number and the delay; the old log is kept as RUN/NAME.log.N
(N: the restart that replaced it) and nodes.pids/NAME.pid name the new process.
With --duration, a restarted node runs for what is left of it. After
FCS_RESPAWN_MAX_ATTEMPTS restarts in a row (default 5, 1..100) a further death
stops the set as without --respawn: exit 1 naming the node. Not restarted: a
node that exits 0 too early, and a death too close to the end of a --duration
run (less than the back-off + 1 s left). A restarted recorder writes its files
to RECORD/restart-N/ (gap.txt there says where the gap is).
SIGINT/SIGTERM/SIGHUP stop everything; a restart still waiting is dropped.
USAGE
}

usage_error() {
  printf '%s: %s\n' "$prog" "$1" >&2
  printf "(run '%s --help' for the usage)\n" "$prog" >&2
  exit 2
}

declare -A allowed=(
  [--mode]="lockstep or realtime"
  [--sensors]="plant, replay:FILE or external"
  [--set]="a shipped set (sim, replay, external, sensor_publisher) or a node-set file"
  [--ekf]="in or out"
  [--duration]="seconds, a number from 0 to 86400"
  [--record]="a directory for the recording"
  [--record-format]="mcap or csv"
  [--domain]="a DDS domain id from 0 to 232"
  [--config]="a config directory"
  [--build]="a build directory"
  [--run-dir]="a directory for logs and PID files"
  [--standby]="controller, ekf or controller,ekf"
  [--secure]="a directory made by launch_scripts/make_security.sh"
  [--vehicle]="a vehicle name, 1 to 64 letters, digits, '_', '-' or '.'"
)

# ---------------------------------------------------------------- arguments
mode="" sensors="" set="" ekf="" duration="" record="" record_format="" domain=0 config="" build=build run_dir="" respawn=0
secure="" standby="" vehicle="" view=0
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
    --view)
      ((!inline)) || usage_error "--view takes no value (got '--view=$val')"
      view=1
      shift
      continue
      ;;
    --mode | --sensors | --set | --ekf | --duration | --record | --record-format | --domain | --config | --build | --run-dir | --secure | --standby | --vehicle)
      if ((!inline)); then
        if (($# < 2)) || [[ $2 == --* ]]; then
          usage_error "$opt needs a value: ${allowed[$opt]}"
        fi
        val=$2
        shift
      fi
      ;;
    -*)
      usage_error "unknown option '$opt' (allowed: --mode --sensors --set --ekf --duration --record --record-format --domain --config --build --run-dir --secure --standby --vehicle --respawn --view --help)"
      ;;
    *) usage_error "unexpected argument '$opt' (the script takes options only; see --help)" ;;
  esac
  shift
  case $opt in
    --mode) mode=$val ;;
    --sensors) sensors=$val ;;
    --set) set=$val ;;
    --ekf) ekf=$val ;;
    --duration) duration=$val ;;
    --record) record=$val ;;
    --record-format) record_format=$val ;;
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
launch_set=()  # fcs_launch's --set (and --var) for --sensors / --set
if [[ -n $set ]]; then
  [[ -z $sensors ]] || usage_error "give --sensors or --set, not both (--set '$set' names the whole set, its source included)"
  [[ $set != */* || -f $set ]] || usage_error "--set '$set' is not a file: allowed ${allowed[--set]}"
  [[ $set != */* ]] || set=$(realpath -m -- "$set")
  launch_set=(--set "$set")
else
  case $sensors in
    plant) launch_set=(--set sim) ;;
    external) launch_set=(--set external) ;;
    replay:*)
      replay_file=${sensors#replay:}
      [[ -n $replay_file ]] || usage_error "--sensors replay:FILE needs a FILE, the recording to replay (e.g. --sensors replay:runs/rec/run.mcap, or a CSV recording's runs/rec/sensors_clean.csv)"
      [[ -e $replay_file && -r $replay_file ]] || usage_error "replay FILE '$replay_file' does not exist or is not readable (--sensors replay:FILE)"
      launch_set=(--set replay --var "replay=$(realpath -m -- "$replay_file")")
      ;;
    "") usage_error "--sensors is required: plant, replay:FILE or external (or --set NAME|FILE)" ;;
    *) usage_error "bad --sensors '$sensors': allowed plant, replay:FILE or external" ;;
  esac
fi
standby_nodes=""  # fcs_launch's --standby: the node names
if [[ -n $standby ]]; then
  IFS=, read -ra standby_list <<<"$standby"
  for s in "${standby_list[@]}"; do
    case $s in
      controller | ekf) standby_nodes+=${standby_nodes:+,}fcs_${s}_node ;;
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
fi
respawn_max=${FCS_RESPAWN_MAX_ATTEMPTS:-5}
if ((respawn)); then
  [[ $mode == realtime ]] || usage_error "--respawn applies to realtime runs only: a lockstep run cannot rejoin a restarted node mid-run (use --mode realtime, or drop --respawn)"
  if ! [[ $respawn_max =~ ^[0-9]+$ ]] || ((10#$respawn_max < 1 || 10#$respawn_max > 100)); then
    usage_error "bad FCS_RESPAWN_MAX_ATTEMPTS '$respawn_max' (with --respawn): allowed a whole number of restarts from 1 to 100"
  fi
fi
grace_s=${FCS_STOP_GRACE_S:-5}
[[ $grace_s =~ ^[0-9]+$ ]] || usage_error "bad FCS_STOP_GRACE_S '$grace_s': allowed whole seconds from 0 to 600"
if ! [[ $domain =~ ^[0-9]+$ ]] || ((10#$domain > 232)); then
  usage_error "bad --domain '$domain': allowed ${allowed[--domain]}"
fi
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
case $record_format in
  "" | mcap | csv) ;;
  *) usage_error "bad --record-format '$record_format': allowed ${allowed[--record-format]}" ;;
esac
[[ -z $record_format || -n $record ]] || usage_error "--record-format applies with --record DIR only"
if [[ -n $secure ]]; then
  # (fcs_launch and each node check their own files and name a missing one; this catches a wrong DIR early)
  [[ -d $secure && -r $secure/ca_cert.pem && -r $secure/governance.smime ]] ||
    usage_error "--secure '$secure' is not a directory made by launch_scripts/make_security.sh (no readable ca_cert.pem and governance.smime)"
  secure=$(realpath -m -- "$secure")
fi
[[ $build == /* ]] || build=$repo/$build
bin_dir=$(realpath -m -- "$build/nodes")
if [[ ! -x $bin_dir/fcs_launch ]]; then
  printf '%s: missing node binaries in %s: fcs_launch (the launcher)\n' "$prog" "$bin_dir" >&2
  printf 'build them with launch_scripts/build.sh (or point --build at your build directory)\n' >&2
  exit 2
fi

if [[ -z $run_dir ]]; then
  # (fcs_launch makes it, once the set and the options are good)
  base=$repo/runs/nodeset-$(date -u +%Y%m%dT%H%M%SZ)
  run_dir=$base
  n=1
  while [[ -e $run_dir ]] && ((++n < 100)); do
    run_dir=$base-$n
  done
  [[ ! -e $run_dir ]] || usage_error "cannot find a free run directory $base-N"
else
  run_dir=$(realpath -m -- "$run_dir")
  [[ ! -e $run_dir/nodes.pids ]] || usage_error "--run-dir '$run_dir' already holds a run (nodes.pids); pick another one"
fi

args=(run "${launch_set[@]}" --mode "$mode" --ekf "$ekf" --domain "$((10#$domain))" --build "$build"
  --run-dir "$run_dir" --stop-grace "$grace_s")
[[ -n $duration ]] && args+=(--duration "$duration")
[[ -n $record ]] && args+=(--record "$record")
[[ -n $record_format ]] && args+=(--record-format "$record_format")
[[ -n $config ]] && args+=(--config "$config")
[[ -n $secure ]] && args+=(--secure "$secure")
[[ -n $vehicle ]] && args+=(--vehicle "$vehicle")
[[ -n $standby_nodes ]] && args+=(--standby "$standby_nodes")
((view)) && args+=(--view)
((respawn)) && args+=(--respawn --respawn-max-attempts "$((10#$respawn_max))")
exec "$bin_dir/fcs_launch" "${args[@]}"
