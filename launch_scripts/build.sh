#!/usr/bin/env bash
# Configures and builds fcs (Release, tests and benchmarks on) into ${FCS_BUILD_DIR:-build}.
# Extra arguments go to the CMake configure step (e.g. -DFCS_BUILD_BENCH=OFF).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${FCS_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${FCS_BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
