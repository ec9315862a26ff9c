# Google Benchmark microbenchmarks of fcs::core (Debian libbenchmark-dev 1.7.1).
# Run: build/bench/fcs_core_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)

add_executable(fcs_core_bench core_bench.cpp)
target_link_libraries(fcs_core_bench PRIVATE fcs::core benchmark::benchmark_main)
