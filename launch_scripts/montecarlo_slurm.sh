#!/usr/bin/env bash
# Runs an fcs_sim Monte Carlo campaign on a Slurm cluster: a job array of
# shards (fcs_sim montecarlo --shard I/K) and a dependent job that merges them
# (fcs_sim montecarlo merge) into the summary.json and runs.csv one machine
# would write.
#
#   launch_scripts/montecarlo_slurm.sh --runs N --shards K --out DIR [campaign options]
#       [--build DIR] [--partition P] [--time-limit T] [--cpus-per-task C] [--wait]
#   launch_scripts/montecarlo_slurm.sh --resubmit I[,J...] --out DIR [--wait]
#   launch_scripts/montecarlo_slurm.sh --wait --out DIR
#
# See usage() below, or run it with --help.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
prog=montecarlo_slurm.sh

usage() {
  cat <<'EOF'
usage: launch_scripts/montecarlo_slurm.sh --runs N --shards K --out DIR
           [--seed S] [--ekf in|out|both] [--duration S] [--scenario NAME]
           [--campaign FILE] [--build DIR] [--partition P] [--time-limit T]
           [--cpus-per-task C] [--wait] [--poll S]
       launch_scripts/montecarlo_slurm.sh --resubmit I[,J...] --out DIR
           [--partition P] [--time-limit T] [--cpus-per-task C] [--wait] [--poll S]
       launch_scripts/montecarlo_slurm.sh --wait --out DIR [--poll S]

Submits an fcs_sim Monte Carlo campaign to Slurm with sbatch:

  - a job array --array=0-(K-1) whose task I runs
      fcs_sim montecarlo --shard I/K --out DIR/shards/I --runs N [options]
        --jobs $SLURM_CPUS_PER_TASK (1 when unset) --no-progress
    (shard I runs the contiguous block of run indices
    [floor(I*N/K), floor((I+1)*N/K)); run i still draws from (seed, i));
  - a merge job, --dependency=afterok:<array job> --kill-on-invalid-dep=yes, that runs
      fcs_sim montecarlo merge DIR DIR/shards/0 ... DIR/shards/K-1
    and writes DIR/summary.json and DIR/runs.csv, byte for byte those of
    fcs_sim montecarlo with the same options on one machine.

  --runs N            number of runs of the campaign, 1..1000000
  --shards K          number of shards (array tasks), 1..N and at most 1000
  --out DIR           campaign directory; it must be on a file system that the
                      compute nodes share with this host. Holds shard.sbatch and
                      merge.sbatch (the batch scripts), shards/I/ (each shard's
                      runs.csv and shard.json), logs/shard-I.<array job id>.log,
                      logs/merge.<job id>.log, slurm.json (job ids, sbatch and
                      fcs_sim command lines) and, once merged, summary.json + runs.csv
  --seed S            campaign seed (fcs_sim's default when not given)
  --ekf in|out|both   fly each run with the EKF in, out, or both
  --duration S        simulated seconds per run, 0.005..3600
  --scenario NAME     scenario (config/scenarios/NAME.yaml)
  --campaign FILE     campaign ranges (default: fcs_sim's config/montecarlo.yaml)
  --build DIR         build directory holding nodes/sim/fcs_sim (default build; a
                      relative DIR is taken from the repository root). The compute
                      nodes run that binary by its absolute path: shared too.
  --partition P       sbatch --partition P (default: the cluster's default partition)
  --time-limit T      sbatch --time T for every job (minutes, MM:SS, HH:MM:SS,
                      D-HH, D-HH:MM, D-HH:MM:SS or UNLIMITED)
  --cpus-per-task C   sbatch --cpus-per-task C for the shards, 1..256; each shard
                      then runs with --jobs C (default: Slurm's 1 CPU, --jobs 1)
  --wait              after submitting, poll Slurm until the campaign is done
  --poll S            seconds between two polls of --wait, 1..600 (default 5)

  --resubmit I[,J...] submit again, alone, the shards I, J ... of the campaign in
                      DIR (the same shard.sbatch, as a job array of those indices)
                      plus a new merge job depending on them and on any other shard
                      still pending or running. Use it for the shards that --wait
                      named as failed. --partition, --time-limit and
                      --cpus-per-task override the campaign's for these jobs.

Without --wait, it prints the job ids and the squeue/sacct commands that show
the progress, and exits 0 once both submissions were accepted. --wait --out DIR
alone watches a campaign submitted before.

--wait prints a line whenever the count of shards done / failed / running /
pending or the merge's state changes (and once a minute). The states come from
sacct (-P, parsable) where Slurm accounting is on; where it is off (sacct:
"accounting storage is disabled") from squeue --states=all, which shows jobs
while the controller holds them (MinJobAge, 300 s by default); a job that
neither knows any more is judged by its files: a shard is done when
DIR/shards/I/shard.json exists (fcs_sim writes it last), the merge when
DIR/summary.json is not older than the merge's log.
It exits 0 when the merge job completed, 1 when a shard or the merge failed
(each failed shard named by its index, its Slurm state and its log file, with
the --resubmit command to run) and 130 on SIGINT (the jobs go on: scancel them).

Exit 2, nothing submitted: bad arguments, no sbatch/squeue, no fcs_sim with
--shard in the build directory, or an --out DIR that already holds a campaign
(its slurm.json; use --resubmit, --wait or another DIR). Exit 1: sbatch refused a
submission (the array is cancelled if the merge cannot be submitted).
EOF
}

usage_error() {
  printf '%s: %s\n' "$prog" "$1" >&2
  printf "(run '%s --help' for the usage)\n" "$prog" >&2
  exit 2
}

declare -A allowed=(
  [--runs]="a whole number of runs from 1 to 1000000"
  [--shards]="a whole number of shards from 1 to 1000 (and at most --runs)"
  [--out]="a campaign directory"
  [--seed]="a whole number from 0 to 18446744073709551615"
  [--ekf]="in, out or both"
  [--duration]="simulated seconds, a number from 0.005 to 3600"
  [--scenario]="a scenario name (letters, digits, _ . -)"
  [--campaign]="a readable campaign file"
  [--build]="a build directory"
  [--partition]="a Slurm partition name (letters, digits, _ . - and ',' between names)"
  [--time-limit]="a Slurm time: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS or UNLIMITED"
  [--cpus-per-task]="a whole number of CPUs from 1 to 256"
  [--poll]="whole seconds from 1 to 600"
  [--resubmit]="shard indices I or I,J,... (each 0..K-1 of the campaign)"
)

runs="" shards="" out="" seed="" ekf="" duration="" scenario="" campaign="" build=build
partition="" time_limit="" cpus="" wait=0 poll=5 resubmit="" given=()
while (($#)); do
  opt=$1
  case $opt in
    -h | --help)
      usage
      exit 0
      ;;
    --wait)
      wait=1
      shift
      continue
      ;;
    --runs | --shards | --out | --seed | --ekf | --duration | --scenario | --campaign | --build | \
      --partition | --time-limit | --cpus-per-task | --poll | --resubmit) ;;
    *) usage_error "unknown argument '$opt' (allowed: --runs --shards --out --seed --ekf --duration --scenario --campaign --build --partition --time-limit --cpus-per-task --wait --poll --resubmit --help)" ;;
  esac
  (($# >= 2)) || usage_error "$opt needs a value: ${allowed[$opt]}"
  val=$2
  shift 2
  given+=("$opt")
  bad() { usage_error "bad $opt '$val': allowed ${allowed[$opt]}"; }
  uint_in() { [[ $val =~ ^[0-9]{1,7}$ ]] && ((10#$val >= $1 && 10#$val <= $2)); }
  case $opt in
    --runs) uint_in 1 1000000 || bad; runs=$((10#$val)) ;;
    --shards) uint_in 1 1000 || bad; shards=$((10#$val)) ;;
    --out) [[ -n $val ]] || bad; out=$val ;;
    --seed)
      [[ $val =~ ^[0-9]{1,20}$ ]] || bad
      val=$(printf '%s' "$val" | sed 's/^0*//')
      val=${val:-0}
      # 18446744073709551615 = 2^64-1: compared as strings of equal length
      # shellcheck disable=SC2071
      if ((${#val} == 20)) && [[ $val > 18446744073709551615 ]]; then bad; fi
      seed=$val
      ;;
    --ekf) [[ $val == in || $val == out || $val == both ]] || bad; ekf=$val ;;
    --duration)
      [[ $val =~ ^[0-9]{1,4}(\.[0-9]{1,9})?$|^\.[0-9]{1,9}$ ]] || bad
      awk -v d="$val" 'BEGIN { exit !(d + 0 >= 0.005 && d + 0 <= 3600) }' || bad
      duration=$val
      ;;
    --scenario) [[ $val =~ ^[A-Za-z0-9_.-]+$ && $val != .* ]] || bad; scenario=$val ;;
    --campaign)
      [[ -f $val && -r $val ]] || usage_error "bad --campaign '$val': no such readable file (allowed: ${allowed[$opt]})"
      campaign=$(cd "$(dirname "$val")" && pwd)/$(basename "$val")
      ;;
    --build) [[ -n $val ]] || bad; build=$val ;;
    --partition) [[ $val =~ ^[A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*$ ]] || bad; partition=$val ;;
    --time-limit)
      [[ $val =~ ^([0-9]+-)?[0-9]+(:[0-9]+){0,2}$ || $val =~ ^(UNLIMITED|unlimited|INFINITE|infinite)$ ]] || bad
      time_limit=$val
      ;;
    --cpus-per-task) uint_in 1 256 || bad; cpus=$((10#$val)) ;;
    --poll) uint_in 1 600 || bad; poll=$((10#$val)) ;;
    --resubmit) [[ $val =~ ^[0-9]{1,4}(,[0-9]{1,4})*$ ]] || bad; resubmit=$val ;;
  esac
done
unset -f bad uint_in

was_given() {
  local g
  for g in "${given[@]}"; do [[ $g == "$1" ]] && return 0; done
  return 1
}
[[ -n $out ]] || usage_error "--out DIR is required"
campaign_opts=(--runs --shards --seed --ekf --duration --scenario --campaign --build)
if [[ -n $resubmit ]] || { ((wait)) && [[ -z $runs && -z $shards ]]; }; then
  # --resubmit / --wait alone: the campaign is the one in DIR.
  mode=resubmit what=--resubmit
  [[ -n $resubmit ]] || mode=attach what="--wait alone"
  for o in "${campaign_opts[@]}"; do
    was_given "$o" && usage_error "$o cannot be given with $what: the campaign in $out/slurm.json fixes it"
  done
  if [[ $mode == attach ]]; then
    for o in --partition --time-limit --cpus-per-task; do
      was_given "$o" && usage_error "$o is for a submission; --wait --out DIR alone only watches"
    done
  fi
else
  mode=submit
  [[ -n $runs ]] || usage_error "--runs N is required (${allowed[--runs]})"
  [[ -n $shards ]] || usage_error "--shards K is required (${allowed[--shards]})"
  ((shards <= runs)) || usage_error "bad --shards '$shards': at most one shard per run, so at most --runs ($runs)"
fi

for c in sbatch squeue scancel python3; do
  command -v "$c" >/dev/null || usage_error "$c not found: run this on a Slurm submit host (packages slurm-client, python3)"
done

# ------------------------------------------------------------------ slurm.json
# slurm.json is read and written by python3 (json module): the campaign, then
# one record per submission (kind shards|merge, job id, shard indices, the
# dependency, sbatch's command line, the fcs_sim command line, submit time).
sj() {  # sj CMD FILE ARGS...
  python3 - "$@" <<'PY'
import json, os, sys, time
cmd, path, args = sys.argv[1], sys.argv[2], sys.argv[3:]
def load():
    with open(path) as f:
        return json.load(f)
def save(d):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(d, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)
if cmd == "init":  # init FILE KEY=VALUE... (campaign keys; digits become numbers)
    d = {"format": "fcs montecarlo_slurm 1", "campaign": {}, "submissions": []}
    for kv in args:
        k, v = kv.split("=", 1)
        if k in ("runs", "shards"):
            d["campaign"][k] = int(v)
        elif k in ("out", "fcs_sim", "submitted_by"):
            d[k] = v
        elif k in ("partition", "time_limit", "cpus_per_task"):
            d.setdefault("sbatch_options", {})[k] = int(v) if k == "cpus_per_task" else v
        elif v != "":
            d["campaign"][k] = v
    d.setdefault("sbatch_options", {})
    save(d)
elif cmd == "add":  # add FILE KIND JOB SHARDS(csv|-) DEPENDENCY COMMAND -- SBATCH ARGV...
    d = load()
    kind, job, shards, dep, command = args[:5]
    argv = args[6:]
    rec = {"kind": kind, "job_id": job, "submitted_at": int(time.time()),
           "dependency": dep if dep != "-" else None, "sbatch": argv, "command": command}
    if shards != "-":
        rec["shards"] = [int(x) for x in shards.split(",")]
    d["submissions"].append(rec)
    save(d)
elif cmd == "get":  # get FILE: shell assignments of the campaign and options
    d = load()
    c, o = d["campaign"], d.get("sbatch_options", {})
    print(f"K={c['shards']}")
    print(f"FCS_SIM={d['fcs_sim']}")
    print(f"O_PARTITION={o.get('partition', '')}")
    print(f"O_TIME={o.get('time_limit', '')}")
    print(f"O_CPUS={o.get('cpus_per_task', '')}")
elif cmd == "latest":  # latest FILE: "shard I JOBREF LOG" per shard, then "merge JOB LOG"
    d = load()
    out = d["out"]
    cur, merge = {}, None
    for s in d["submissions"]:
        if s["kind"] == "shards":
            for i in s["shards"]:
                cur[i] = (f"{s['job_id']}_{i}", f"{out}/logs/shard-{i}.{s['job_id']}.log")
        else:
            merge = (s["job_id"], f"{out}/logs/merge.{s['job_id']}.log")
    for i in range(d["campaign"]["shards"]):
        ref, log = cur.get(i, ("-", "-"))
        print("shard", i, ref, log)
    if merge:
        print("merge", merge[0], merge[1])
else:
    sys.exit(f"sj: unknown command {cmd}")
PY
}

# ------------------------------------------------------------------ job states
# query_states JOBIDS(csv): fills st[JOBREF]=STATE (JOBREF: A_I for array tasks,
# J for the merge) from sacct (when accounting is on) and squeue --states=all
# (wins: it is the controller's own view). Returns 1 when the controller could
# not be asked (that poll is skipped).
declare -A st=()
sacct_ok=""  # "", yes, or no (found out at the first poll)
expand_ref() {  # expand_ref "A_[0-3,5%2]" -> A_0 A_1 A_2 A_3 A_5; "A_4" and "J" as they are
  local ref=$1 job list part a b
  if [[ $ref =~ ^([0-9]+)_\[([0-9,%-]+)\]$ ]]; then
    job=${BASH_REMATCH[1]}
    list=${BASH_REMATCH[2]%%%*}
    local IFS=,
    for part in $list; do
      if [[ $part == *-* ]]; then
        a=${part%-*} b=${part#*-}
        for ((k = a; k <= b; k++)); do printf '%s_%s\n' "$job" "$k"; done
      else
        printf '%s_%s\n' "$job" "$part"
      fi
    done
  else
    printf '%s\n' "$ref"
  fi
}
query_states() {
  local ids=$1 outp rc line ref state r
  st=()
  if [[ $sacct_ok != no ]] && command -v sacct >/dev/null; then
    rc=0
    outp=$(sacct -n -P -X -j "$ids" -o JobID,State 2>&1) || rc=$?
    if ((rc == 0)); then
      sacct_ok=yes
      while IFS='|' read -r ref state; do
        [[ -n $ref ]] || continue
        state=${state%% *}  # "CANCELLED by 0" -> CANCELLED
        while read -r r; do st[$r]=$state; done < <(expand_ref "$ref")
      done <<<"$outp"
    elif [[ -z $sacct_ok ]]; then
      sacct_ok=no
      printf '%s: sacct gives nothing here (%s): states from squeue --states=all and the shard files\n' \
        "$prog" "$(printf '%s' "$outp" | head -n 1)"
    fi
  fi
  rc=0
  outp=$(squeue -h -r -t all -j "$ids" -o '%i|%T' 2>&1) || rc=$?
  if ((rc != 0)); then
    # every id unknown to the controller (purged after MinJobAge): a valid answer
    [[ $outp == *"Invalid job id"* ]] || {
      printf '%s: squeue failed (%s); trying again\n' "$prog" "$(printf '%s' "$outp" | head -n 1)" >&2
      return 1
    }
    return 0
  fi
  while IFS='|' read -r ref state; do
    [[ -n $ref ]] || continue
    while read -r r; do st[$r]=$state; done < <(expand_ref "$ref")
  done <<<"$outp"
  return 0
}

# state_class STATE -> ok | failed | running | pending
state_class() {
  case $1 in
    COMPLETED) echo ok ;;
    PENDING | REQUEUED* | RESV_DEL_HOLD) echo pending ;;
    RUNNING | COMPLETING | CONFIGURING | SUSPENDED | STAGE_OUT | SIGNALING | RESIZING | STOPPED) echo running ;;
    *) echo failed ;;  # FAILED CANCELLED TIMEOUT NODE_FAIL OUT_OF_MEMORY BOOT_FAIL DEADLINE PREEMPTED ...
  esac
}

# load_latest: sh_ref[I] sh_log[I] (the latest submission of each shard), merge_job, merge_log
declare -a sh_ref=() sh_log=()
merge_job="" merge_log=""
load_latest() {
  local kind a b c
  sh_ref=() sh_log=() merge_job="" merge_log=""
  while read -r kind a b c; do
    if [[ $kind == shard ]]; then
      sh_ref[a]=$b
      sh_log[a]=$c
    else
      merge_job=$a
      merge_log=$b
    fi
  done < <(sj latest "$json")
}

# shard_state I -> its state (Slurm's, or DONE/LOST from the files when Slurm forgot the job)
shard_state() {
  local ref=${sh_ref[$1]}
  if [[ -n ${st[$ref]:-} ]]; then
    printf '%s\n' "${st[$ref]}"
  elif [[ -f $out/shards/$1/shard.json ]]; then
    echo COMPLETED
  else
    echo LOST  # neither sacct nor squeue knows it, and it left no shard.json
  fi
}
merge_state() {
  if [[ -n ${st[$merge_job]:-} ]]; then
    printf '%s\n' "${st[$merge_job]}"
  elif [[ -f $out/summary.json && -f $merge_log && ! $out/summary.json -ot $merge_log ]]; then
    echo COMPLETED
  else
    echo LOST
  fi
}

job_ids_csv() {  # every job id of the campaign's latest submissions
  local -A seen=()
  local ids="" r j
  for r in "${sh_ref[@]}" "$merge_job"; do
    j=${r%%_*}
    [[ -n $j && $j != - && -z ${seen[$j]:-} ]] || continue
    seen[$j]=1
    ids+=${ids:+,}$j
  done
  printf '%s\n' "$ids"
}

print_watch() {
  local ids
  ids=$(job_ids_csv)
  cat <<EOF
$prog: watch the campaign with
  squeue -r -j $ids -o '%.16i %.9P %.10T %.10M %R'      # pending and running (and recently ended) tasks
  sacct -X -j $ids -o JobID,State,ExitCode,Elapsed,NodeList   # where Slurm accounting is on
  $0 --wait --out $out      # progress lines; exit 0 once merged, 1 naming failed shards
  logs: $out/logs/   result: $out/summary.json and $out/runs.csv
EOF
}

wait_campaign() {
  local ids line last="" last_print=0 now i s cls ms
  local -a failed=()
  trap 'printf "\n%s: stopped waiting; the jobs go on (scancel %s to stop them)\n" "$prog" "$ids" >&2; exit 130' INT
  while true; do
    load_latest
    ids=$(job_ids_csv)
    if ! query_states "$ids"; then
      sleep "$poll"
      continue
    fi
    local n_done=0 n_failed=0 n_run=0 n_pend=0
    failed=()
    for ((i = 0; i < K; i++)); do
      s=$(shard_state "$i")
      cls=$(state_class "$s")
      case $cls in
        ok) n_done=$((n_done + 1)) ;;
        failed)
          n_failed=$((n_failed + 1))
          failed+=("$i:$s")
          ;;
        running) n_run=$((n_run + 1)) ;;
        pending) n_pend=$((n_pend + 1)) ;;
      esac
    done
    ms=$(merge_state)
    line="shards: $n_done/$K done, $n_failed failed, $n_run running, $n_pend pending; merge (job $merge_job): $ms"
    now=$SECONDS
    if [[ $line != "$last" ]] || ((now - last_print >= 60)); then
      printf '%s: %(%H:%M:%S)T %s\n' "$prog" -1 "$line"
      last=$line last_print=$now
    fi
    if ((n_failed > 0 && n_run + n_pend == 0)); then
      local idx=""
      for f in "${failed[@]}"; do
        i=${f%%:*}
        printf '%s: shard %s failed (%s, job %s): log %s\n' "$prog" "$i" "${f#*:}" "${sh_ref[$i]}" "${sh_log[$i]}" >&2
        idx+=${idx:+,}$i
      done
      printf '%s: %d of %d shards failed; the merge will not run. After fixing the cause:\n  %s --resubmit %s --out %s --wait\n' \
        "$prog" "$n_failed" "$K" "$0" "$idx" "$out" >&2
      trap - INT
      return 1
    fi
    if ((n_done == K)); then
      case $(state_class "$ms") in
        ok)
          printf '%s: campaign merged: %s/summary.json and %s/runs.csv (log %s)\n' "$prog" "$out" "$out" "$merge_log"
          trap - INT
          return 0
          ;;
        failed)
          printf '%s: the merge failed (%s, job %s): log %s\n' "$prog" "$ms" "$merge_job" "$merge_log" >&2
          trap - INT
          return 1
          ;;
      esac
    fi
    sleep "$poll"
  done
}

# sbatch_submit VAR ARGS...: runs sbatch --parsable ARGS, VAR = the job id
sbatch_submit() {
  local var=$1 outp
  shift
  if ! outp=$(sbatch --parsable "$@" 2>&1); then
    printf '%s: sbatch %s failed: %s\n' "$prog" "$*" "$outp" >&2
    return 1
  fi
  outp=${outp##*$'\n'}   # the last line (sbatch may warn first)
  outp=${outp%%;*}       # "jobid;cluster" -> jobid
  [[ $outp =~ ^[0-9]+$ ]] || {
    printf '%s: sbatch gave no job id: %s\n' "$prog" "$outp" >&2
    return 1
  }
  printf -v "$var" '%s' "$outp"
}

common_sbatch_opts() {  # common_sbatch_opts ARRAYVAR: --partition/--time of this submission
  local -n arr=$1
  arr=()
  [[ -n $partition ]] && arr+=("--partition=$partition")
  [[ -n $time_limit ]] && arr+=("--time=$time_limit")
  return 0
}

# submit_merge DEPENDENCY: the merge job; sets merge_id
submit_merge() {
  local dep=$1
  local -a opts argv
  common_sbatch_opts opts
  argv=(--job-name=fcs-mc-merge "--chdir=$out" "--output=$out/logs/merge.%j.log"
    "--dependency=$dep" --kill-on-invalid-dep=yes "${opts[@]}" "$out/merge.sbatch")
  sbatch_submit merge_id "${argv[@]}" || return 1
  local cmd="$FCS_SIM montecarlo merge $out $out/shards/0 ... $out/shards/$((K - 1))"
  sj add "$json" merge "$merge_id" - "$dep" "$cmd" -- sbatch --parsable "${argv[@]}"
}

# submit_shards LIST: the job array of these indices; sets array_id
submit_shards() {
  local list=$1
  local -a opts argv
  common_sbatch_opts opts
  [[ -n $cpus ]] && opts+=("--cpus-per-task=$cpus")
  argv=(--job-name=fcs-mc-shard "--array=$list" "--chdir=$out" "--output=$out/logs/shard-%a.%A.log"
    "${opts[@]}" "$out/shard.sbatch")
  sbatch_submit array_id "${argv[@]}" || return 1
  sj add "$json" shards "$array_id" "$(expand_list "$list")" - "$shard_cmd" -- sbatch --parsable "${argv[@]}"
}
expand_list() {  # "0-3" -> 0,1,2,3; "1,4" as it is
  if [[ $1 =~ ^([0-9]+)-([0-9]+)$ ]]; then
    seq -s, "${BASH_REMATCH[1]}" "${BASH_REMATCH[2]}"
  else
    printf '%s\n' "$1"
  fi
}

# ------------------------------------------------------------------ submit
q() { printf '%q' "$1"; }
if [[ $mode == submit ]]; then
  [[ $build == /* ]] || build=$repo/$build
  FCS_SIM=$build/nodes/sim/fcs_sim
  [[ -x $FCS_SIM ]] || usage_error "no fcs_sim at $FCS_SIM (build it: launch_scripts/build.sh, or give --build DIR)"
  "$FCS_SIM" montecarlo --help 2>/dev/null | grep -q -- '--shard' ||
    usage_error "$FCS_SIM has no 'montecarlo --shard': rebuild it from this source tree"
  if [[ -e $out && ! -d $out ]]; then usage_error "bad --out '$out': exists and is not a directory"; fi
  if [[ -e $out/slurm.json ]]; then
    usage_error "bad --out '$out': it holds a submitted campaign ($out/slurm.json); watch it with --wait --out $out, resubmit shards with --resubmit I --out $out, or give another directory"
  fi
  mkdir -p "$out/logs" "$out/shards"
  out=$(cd "$out" && pwd)
  json=$out/slurm.json
  K=$shards

  fcs_args=(--runs "$runs")
  [[ -n $seed ]] && fcs_args+=(--seed "$seed")
  [[ -n $ekf ]] && fcs_args+=(--ekf "$ekf")
  [[ -n $duration ]] && fcs_args+=(--duration "$duration")
  [[ -n $scenario ]] && fcs_args+=(--scenario "$scenario")
  [[ -n $campaign ]] && fcs_args+=(--campaign "$campaign")
  quoted=""
  for a in "${fcs_args[@]}"; do quoted+=" $(q "$a")"; done

  cat >"$out/shard.sbatch" <<EOF
#!/bin/bash
# One shard of an fcs Monte Carlo campaign (written by launch_scripts/montecarlo_slurm.sh;
# submitted as a job array: task I runs shard I of $K).
set -euo pipefail
i=\${SLURM_ARRAY_TASK_ID:?run this with sbatch --array}
echo "fcs montecarlo shard \$i/$K: job \${SLURM_ARRAY_JOB_ID:-?}_\$i on \$(hostname), --jobs \${SLURM_CPUS_PER_TASK:-1}"
exec $(q "$FCS_SIM") montecarlo --shard "\$i/$K" --out $(q "$out")/shards/"\$i"$quoted --jobs "\${SLURM_CPUS_PER_TASK:-1}" --no-progress
EOF
  cat >"$out/merge.sbatch" <<EOF
#!/bin/bash
# The merge of an fcs Monte Carlo campaign's $K shards (written by launch_scripts/montecarlo_slurm.sh).
set -euo pipefail
dirs=()
for ((i = 0; i < $K; i++)); do dirs+=($(q "$out")/shards/"\$i"); done
exec $(q "$FCS_SIM") montecarlo merge $(q "$out") "\${dirs[@]}"
EOF
  chmod +x "$out/shard.sbatch" "$out/merge.sbatch"
  shard_cmd="$FCS_SIM montecarlo --shard \$SLURM_ARRAY_TASK_ID/$K --out $out/shards/\$SLURM_ARRAY_TASK_ID${quoted} --jobs \${SLURM_CPUS_PER_TASK:-1} --no-progress"

  sj init "$json" "runs=$runs" "shards=$K" "seed=$seed" "ekf=$ekf" "duration=$duration" "scenario=$scenario" \
    "campaign=$campaign" "out=$out" "fcs_sim=$FCS_SIM" "partition=$partition" "time_limit=$time_limit" \
    ${cpus:+"cpus_per_task=$cpus"} "submitted_by=$0"
  array_id="" merge_id=""
  submit_shards "0-$((K - 1))" || { rm -f "$json"; exit 1; }
  if ! submit_merge "afterok:$array_id"; then
    scancel "$array_id" || true
    printf '%s: cancelled the shards (job %s)\n' "$prog" "$array_id" >&2
    exit 1
  fi
  printf '%s: submitted %d shards of a %d-run campaign as job array %s (tasks 0-%d), the merge as job %s (afterok:%s)\n' \
    "$prog" "$K" "$runs" "$array_id" "$((K - 1))" "$merge_id" "$array_id"
  load_latest
  print_watch
  ((wait)) || exit 0
  wait_campaign
  exit $?
fi

# ------------------------------------------------------------------ resubmit / attach
[[ -d $out ]] || usage_error "bad --out '$out': no such directory"
out=$(cd "$out" && pwd)
json=$out/slurm.json
[[ -f $json ]] || usage_error "bad --out '$out': no slurm.json there: not a campaign this script submitted"
eval "$(sj get "$json")"   # K FCS_SIM O_PARTITION O_TIME O_CPUS (written by sj init from checked values)
load_latest

if [[ $mode == attach ]]; then
  wait_campaign
  exit $?
fi

# the campaign's own sbatch options unless overridden
was_given --partition || partition=$O_PARTITION
was_given --time-limit || time_limit=$O_TIME
was_given --cpus-per-task || cpus=$O_CPUS

declare -A want=()
IFS=, read -r -a idx <<<"$resubmit"
for i in "${idx[@]}"; do
  i=$((10#$i))
  ((i < K)) || usage_error "bad --resubmit '$resubmit': shard $i does not exist (the campaign has shards 0..$((K - 1)))"
  [[ -z ${want[$i]:-} ]] || usage_error "bad --resubmit '$resubmit': shard $i given twice"
  want[$i]=1
done
ids=$(job_ids_csv)
query_states "$ids" || usage_error "cannot ask Slurm about the campaign's jobs (squeue failed): nothing resubmitted"
dep="" list=""
for ((i = 0; i < K; i++)); do
  s=$(shard_state "$i")
  cls=$(state_class "$s")
  if [[ -n ${want[$i]:-} ]]; then
    [[ $cls == running || $cls == pending ]] &&
      usage_error "bad --resubmit '$resubmit': shard $i is still $s (job ${sh_ref[$i]}): scancel ${sh_ref[$i]} first, or wait"
    [[ $cls == ok ]] && printf '%s: note: shard %s had completed (job %s); it runs again\n' "$prog" "$i" "${sh_ref[$i]}"
    list+=${list:+,}$i
  elif [[ $cls == running || $cls == pending ]]; then
    dep+=":${sh_ref[$i]}"  # the new merge also waits for shards still on their way
  elif [[ $cls == failed ]]; then
    printf '%s: note: shard %s failed too (%s) and is not resubmitted: the merge will not run without it\n' "$prog" "$i" "$s" >&2
  fi
done
ms=$(merge_state)
if [[ $(state_class "$ms") == pending || $(state_class "$ms") == running ]]; then
  scancel "$merge_job" || true
  printf '%s: cancelled the previous merge job %s (%s): a new one follows the resubmitted shards\n' "$prog" "$merge_job" "$ms"
fi
shard_cmd=$(python3 -c 'import json,sys; print([s for s in json.load(open(sys.argv[1]))["submissions"] if s["kind"]=="shards"][0]["command"])' "$json")
array_id="" merge_id=""
submit_shards "$list" || exit 1
if ! submit_merge "afterok:${array_id}${dep}"; then
  scancel "$array_id" || true
  printf '%s: cancelled the resubmitted shards (job %s)\n' "$prog" "$array_id" >&2
  exit 1
fi
printf '%s: resubmitted shard(s) %s as job array %s, the merge as job %s (afterok:%s%s)\n' \
  "$prog" "$list" "$array_id" "$merge_id" "$array_id" "$dep"
load_latest
print_watch
((wait)) || exit 0
wait_campaign
exit $?
