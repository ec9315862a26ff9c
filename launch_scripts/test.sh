#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test
# (the normal suite), then the sanitizer and fuzz stages, and prints a summary.
#   ./launch_scripts/test.sh                  every stage: normal, asan, tsan, fuzz
#   ./launch_scripts/test.sh -L unit          ctest arguments go to the normal suite
#   ./launch_scripts/test.sh --no-sanitizers  the normal suite only (as before)
#   ./launch_scripts/test.sh --sanitizers-only
#   ./launch_scripts/test.sh --stage tsan     only these stages (repeat it, or a comma list)
# Stages (each builds only what it runs; clang for the last three):
#   normal  launch_scripts/build.sh into ${FCS_BUILD_DIR:-build}, then ctest [args]
#   asan    ASan + UBSan (UB aborts) build of core, config, runtime pieces and their tests: labels unit, closed_loop, runtime
#   tsan    TSan build of the runtime's concurrency tests: label runtime
#   fuzz    the libFuzzer targets (in the asan build dir), ${FCS_FUZZ_SECONDS:-20} s each: label fuzz
# Build dirs: FCS_ASAN_BUILD_DIR (default <build>-asan, shared with fuzz), FCS_TSAN_BUILD_DIR (<build>-tsan).
set -euo pipefail
cd "$(dirname "$0")/.."

all_stages=(normal asan tsan fuzz)
stages=()
ctest_args=()
while (($#)); do
  case "$1" in
    --no-sanitizers) stages+=(normal) ;;
    --sanitizers-only) stages+=(asan tsan fuzz) ;;
    --stage)
      (($# >= 2)) || { echo "test.sh: --stage needs one of: ${all_stages[*]}" >&2; exit 2; }
      IFS=, read -ra more <<<"$2"
      stages+=("${more[@]}")
      shift ;;
    --stage=*) IFS=, read -ra more <<<"${1#--stage=}"; stages+=("${more[@]}") ;;
    *) ctest_args+=("$1") ;;
  esac
  shift
done
((${#stages[@]})) || stages=("${all_stages[@]}")
for s in "${stages[@]}"; do
  [[ " ${all_stages[*]} " == *" $s "* ]] || { echo "test.sh: unknown stage '$s' (${all_stages[*]})" >&2; exit 2; }
done
selected() { [[ " ${stages[*]} " == *" $1 "* ]]; }

build_dir=${FCS_BUILD_DIR:-build}
asan_dir=${FCS_ASAN_BUILD_DIR:-$build_dir-asan}
tsan_dir=${FCS_TSAN_BUILD_DIR:-$build_dir-tsan}
jobs=$(nproc)

./launch_scripts/install_deps.sh

clang_cxx() {
  local c
  for c in clang++-14 clang++; do command -v "$c" >/dev/null && { echo "$c"; return; }; done
  echo "test.sh: clang++ not found (install_deps.sh installs clang)" >&2
  return 1
}

# configure DIR [cmake args]: the sanitizer builds (clang, -O1, line tables, no DDS nodes, no benchmarks).
configure() {
  local dir=$1
  shift
  cmake -S . -B "$dir" -G Ninja -DCMAKE_CXX_COMPILER="$(clang_cxx)" -DCMAKE_BUILD_TYPE=Debug \
    "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -gline-tables-only" -DFCS_BUILD_DDS=OFF -DFCS_BUILD_BENCH=OFF "$@" >/dev/null
}

asan_configure() { configure "$asan_dir" -DFCS_SANITIZE=address,undefined -DFCS_FUZZ=ON "-DFCS_FUZZ_SECONDS=${FCS_FUZZ_SECONDS:-20}"; }

ulimit -c 0  # a sanitizer abort leaves no core file
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# No suppressions: the TSan process runs no Fast DDS or other uninstrumented threads (tests/runtime/CMakeLists.txt).
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}

stage_build() {
  case "$1" in
    normal) ./launch_scripts/build.sh ;;
    asan) asan_configure &&
          cmake --build "$asan_dir" -j "$jobs" --target fcs_core_tests fcs_config_tests fcs_closed_loop_tests \
            fcs_runtime_tests fcs_docker_compose_check fcs_params_doc ;;
    tsan) configure "$tsan_dir" -DFCS_SANITIZE=thread &&
          cmake --build "$tsan_dir" -j "$jobs" --target fcs_runtime_tests ;;
    fuzz) asan_configure &&
          cmake --build "$asan_dir" -j "$jobs" --target fcs_fuzz_config fcs_fuzz_validation ;;
  esac
}

# Closed-loop tests that fly the paper scenario again only to check another of
# its figures: under ASan they repeat code that PaperScenario.EveryValueIsFinite...,
# AugmentedEkfFlight.LearnsThe..., Determinism, GoldenTrace and the FDI's stuck and
# noise flights (each computes every FDI statistic, isolates and recovers) already
# run, at ~7 s a flight.
# FdiCampaign is 50 flights. The normal stage runs them all.
asan_figure_flights='^(PaperScenario\.(RunsTheWhole|EkfInTracks|RollStep|RemovingTheEkf|EkfCuts)|AugmentedEkfFlight\.(AlphaEstimate|MeetsThe|CutsEvery)|BiasEkfObservability\.|FdiCampaign\.|FdiFlight\.(AlphaBias|AlphaDrift|BetaDrift|EightSamples))'

stage_run() {
  case "$1" in
    normal) ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "${ctest_args[@]}" ;;
    asan) ctest --test-dir "$asan_dir" --output-on-failure --no-tests=error -j "$jobs" -L 'unit|closed_loop|runtime' \
            -E "$asan_figure_flights" ;;
    tsan) ctest --test-dir "$tsan_dir" --output-on-failure --no-tests=error -j "$jobs" -L runtime ;;
    fuzz) local rc=0
          ctest --test-dir "$asan_dir" --output-on-failure --no-tests=error -j "$jobs" -L fuzz || rc=$?
          cat "$asan_dir"/tests/fuzz/work_*/stats.txt 2>/dev/null | sed 's/^/  /' || true
          return "$rc" ;;
  esac
}

summary=()
failed=0
for s in "${all_stages[@]}"; do
  selected "$s" || continue
  echo "=== test.sh: stage $s"
  t0=$SECONDS
  result=passed
  if ! stage_build "$s"; then
    result="BUILD FAILED"
  fi
  t1=$SECONDS
  if [[ $result == passed ]] && ! stage_run "$s"; then
    result=FAILED
  fi
  t2=$SECONDS
  [[ $result == passed ]] || failed=1
  summary+=("$(printf '  %-7s build %4d s   run %4d s   %s' "$s" $((t1 - t0)) $((t2 - t1)) "$result")")
done

echo "=== test.sh: summary"
printf '%s\n' "${summary[@]}"
exit "$failed"
