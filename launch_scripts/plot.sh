#!/usr/bin/env bash
# The paper's figures as PNG from an fcs_sim run directory:
#   launch_scripts/plot.sh RUN_DIR [OUT_DIR]     (default OUT_DIR: RUN_DIR/plots)
# RUN_DIR is what `fcs_sim run --ekf both --out RUN_DIR` writes (demo.sh: runs/demo/sim),
# or a Monte Carlo campaign's (`fcs_sim montecarlo --out RUN_DIR`: histograms).
# Needs python3-matplotlib (launch_scripts/install_deps.sh installs it).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if (($# < 1 || $# > 2)); then
  echo "usage: launch_scripts/plot.sh RUN_DIR [OUT_DIR]" >&2
  exit 2
fi
if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "plot.sh: python3-matplotlib is missing: run launch_scripts/install_deps.sh" >&2
  exit 2
fi
exec /usr/bin/python3 "$here/plot_run.py" "$@"
