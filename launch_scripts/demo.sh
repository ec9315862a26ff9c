#!/usr/bin/env bash
# The README's main job: installs what is missing, builds, flies the paper
# scenario with the EKF in and out of the loop and prints the metrics table.
# Results (metrics.json, one CSV trace per run) go to ${FCS_DEMO_OUT:-runs/demo}.
set -euo pipefail
cd "$(dirname "$0")/.."
./launch_scripts/install_deps.sh
./launch_scripts/build.sh
out=${FCS_DEMO_OUT:-runs/demo}
echo
"${FCS_BUILD_DIR:-build}/nodes/sim/fcs_sim" run --scenario paper --ekf both --out "$out"
