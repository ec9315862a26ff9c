# Google Benchmark microbenchmarks of fcs::core (Debian libbenchmark-dev 1.7.1).
# Run: build/bench/fcs_core_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)

add_executable(fcs_core_bench core_bench.cpp)
target_link_libraries(fcs_core_bench PRIVATE fcs::core benchmark::benchmark_main)

# Smoke test: the benchmark builds and runs (timings are reported, never asserted).
if(FCS_BUILD_TESTS)
  add_test(NAME fcs_core_bench_smoke
           COMMAND fcs_core_bench --benchmark_filter=BM_ClosedLoopStep --benchmark_min_time=0.01)
  set_tests_properties(fcs_core_bench_smoke PROPERTIES LABELS "bench")
endif()

# Floor for the node executors' wake-up lateness (used by bench/nodeset_bench.py).
add_executable(fcs_bare_sleep_loop bare_sleep_loop.cpp)
