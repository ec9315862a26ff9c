#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test.
#   ./launch_scripts/test.sh            all tests
#   ./launch_scripts/test.sh -L unit    only a label (unit, closed_loop, cli, bench)
set -euo pipefail
cd "$(dirname "$0")/.."
./launch_scripts/install_deps.sh
./launch_scripts/build.sh
ctest --test-dir "${FCS_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" "$@"
