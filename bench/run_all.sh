#!/usr/bin/env bash
# The performance harness in one command:
#   bench/run_all.sh           full run (about 10 minutes on 2 cores): build/perf/perf.json,
#                              build/perf/samples/, docs/perf/*.png, docs/PERFORMANCE.md
#   bench/run_all.sh --quick   short runs into build/perf-quick (docs untouched): checks that
#                              every figure comes out
# Every figure beside its floor from the same run: the exchange floor (bench/fcs_exchange_floor,
# lockstep and paced at 200 Hz), the bare hop (back to back and paced), the bare clock_nanosleep
# loop; then the N-vehicle scaling (bench/scale_bench.py, N = 1 2 4 8 16 24, with the bare loop's
# misses and the exchange floor at each N).
# Installs what it needs (launch_scripts/install_deps.sh, python3-matplotlib included), builds
# in Release, then runs bench/perf_harness.py, whose DDS runs stay in a private network
# namespace when root. Also a CMake target: cmake --build build --target bench_all.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=()
out=build/perf
case ${1:-} in
  --quick) quick=(--quick) out=build/perf-quick ;;
  "") ;;
  *) echo "usage: bench/run_all.sh [--quick] (got: $*)" >&2; exit 2 ;;
esac
launch_scripts/install_deps.sh
FCS_BUILD_TYPE=Release launch_scripts/build.sh
docs=()
((${#quick[@]})) || docs=(--docs docs/PERFORMANCE.md)
python3 bench/perf_harness.py --build build --out "$out" "${quick[@]}" "${docs[@]}"
# Debian's matplotlib is for the system interpreter.
plots=$out/plots
((${#quick[@]})) || plots=docs/perf
/usr/bin/python3 bench/plot_histograms.py "$out/samples" "$plots"
