#!/usr/bin/env bash
# The README's main job: installs what is missing, builds, then
#  1. flies the paper scenario in-process (fcs_sim), EKF in and out, prints the metrics table
#     and draws the paper's figures (launch_scripts/plot.sh);
#  2. flies it through the DDS node set in lockstep, EKF in and out, and prints the
#     same table computed from the recordings;
#  3. runs the node set 10 s (FCS_DEMO_REALTIME_S) in realtime with its live view, printing the
#     dashboard's URL while it flies, then prints its rates and latencies.
# Results go to ${FCS_DEMO_OUT:-runs/demo}.
set -euo pipefail
cd "$(dirname "$0")/.."
./launch_scripts/install_deps.sh
./launch_scripts/build.sh
build=${FCS_BUILD_DIR:-build}
out=${FCS_DEMO_OUT:-runs/demo}
rm -rf "$out"
mkdir -p "$out"

echo
echo "== 1. in-process (fcs_sim)"
"$build/nodes/sim/fcs_sim" run --scenario paper --ekf both --out "$out/sim"
./launch_scripts/plot.sh "$out/sim" "$out/plots" >/dev/null
echo "the paper's figures (attitude tracking, EKF estimates, beta error, surfaces): $out/plots/*.png"

echo
echo "== 2. DDS node set, lockstep (five processes; each run ~5 s)"
for ekf in in out; do
  # (CSV here: the comparison below reads the commands in Python, next to fcs_sim's CSV trace)
  ./launch_scripts/private_netns.sh ./launch_scripts/start_nodeset.sh --mode lockstep --sensors plant --ekf "$ekf" \
    --record-format csv --record "$out/nodeset_$ekf/rec" --run-dir "$out/nodeset_$ekf" --build "$build" >"$out/nodeset_$ekf.log" 2>&1 ||
    { echo "node set run (EKF $ekf) failed:"; tail -n 20 "$out/nodeset_$ekf.log"; exit 1; }
done
"$build/nodes/sim/fcs_sim" metrics --ekf-in "$out/nodeset_in/rec" --ekf-out "$out/nodeset_out/rec" \
  --json "$out/nodeset_metrics.json"
python3 - "$out/nodeset_in/rec/actuators_command.csv" "$out/sim/trace_ekf_in.csv" <<'PY'
import csv, sys
# fcs_record's columns are the IDL field names (docs/recording.md); fcs_sim's trace has its own.
node_set, sim = (list(csv.DictReader(open(f))) for f in sys.argv[1:3])
pairs = [(f"delta_cmd_rad[{i}]", f"cmd_d{s}_rad") for i, s in enumerate("aer")]
if len(node_set) == len(sim) and all(float(n[a]) == float(s[b]) for n, s in zip(node_set, sim) for a, b in pairs):
    print(f"EKF in: the node set's {len(sim)} actuator commands equal fcs_sim's, bit for bit")
PY

echo
realtime_s=${FCS_DEMO_REALTIME_S:-10}
echo "== 3. DDS node set, realtime $realtime_s s at 200 Hz"
# --view: fcs_bridge (the set file's when: view entry); --forward: the host's 127.0.0.1:8765 leads into
# the set's private network namespace (as root; otherwise the set runs on the host's loopback).
echo "live view while it flies: http://127.0.0.1:8765/ in a browser on this machine (Foxglove or Lichtblick:"
echo "  ws://127.0.0.1:8765; docs/live-view.md). Longer: FCS_DEMO_REALTIME_S=120 $0"
./launch_scripts/private_netns.sh --forward 8765 ./launch_scripts/start_nodeset.sh --mode realtime --sensors plant \
  --ekf in --duration "$realtime_s" --record "$out/realtime/rec" --run-dir "$out/realtime" --build "$build" --view \
  >"$out/realtime.log" 2>&1 || { echo "realtime run failed:"; tail -n 20 "$out/realtime.log"; exit 1; }
# The launcher's final table (steps, rate, overruns, rejected: from fcs/health), the plant's latencies.
grep -E '^fcs_launch: +(node|fcs_)' "$out/realtime.log" | sed 's/^fcs_launch: /  /'
grep -hE 'chain latency|wake-up lateness' "$out"/realtime/fcs_plant_node*.log | sed 's/^.*\] /  /'
echo "  recording: $out/realtime/rec/run.mcap (MCAP: open it in Foxglove or Lichtblick; docs/mcap.md)"
echo
echo "results in $out"
