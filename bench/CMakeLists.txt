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

# Floor for the node executors' wake-up lateness (used by bench/perf_harness.py).
add_executable(fcs_bare_sleep_loop bare_sleep_loop.cpp)

# Floor for one node-set hop: a bare two-process Fast DDS ping-pong with the
# node set's sample type and XML profiles (default: this tree's config/dds/profiles.xml).
if(FCS_BUILD_DDS)
  add_executable(fcs_dds_pingpong dds_pingpong.cpp)
  target_link_libraries(fcs_dds_pingpong PRIVATE fcs::runtime)
  target_compile_definitions(fcs_dds_pingpong PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Floor of the node set's whole exchange: one bare Fast DDS process per node of a set file
# (config/nodesets/sim.yaml, read by the launcher's own loader), the set's topics, types and
# profiles, lockstep or paced at 200 Hz, no work (bench/exchange_floor.cpp).
if(FCS_BUILD_DDS)
  find_package(yaml-cpp REQUIRED)
  add_executable(fcs_exchange_floor exchange_floor.cpp)
  target_link_libraries(fcs_exchange_floor PRIVATE fcs_node_set)
endif()

# One hop of the running node set (measurement -> EKF -> estimate), seen by a probe.
if(FCS_BUILD_DDS)
  add_executable(fcs_hop_probe hop_probe.cpp)
  target_link_libraries(fcs_hop_probe PRIVATE fcs::runtime)
endif()

# The whole harness (bench/run_all.sh without the install and build steps):
#   cmake --build build --target bench_all   -> build/perf/, docs/PERFORMANCE.md, docs/perf/*.png
if(FCS_BUILD_DDS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_custom_target(bench_all
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/perf_harness.py --build ${CMAKE_BINARY_DIR}
            --out ${CMAKE_BINARY_DIR}/perf --docs ${PROJECT_SOURCE_DIR}/docs/PERFORMANCE.md
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_histograms.py ${CMAKE_BINARY_DIR}/perf/samples
            ${PROJECT_SOURCE_DIR}/docs/perf
    DEPENDS fcs_core_bench fcs_dds_pingpong fcs_hop_probe fcs_bare_sleep_loop fcs_exchange_floor fcs_plant_node fcs_noise_node
            fcs_ekf_node fcs_controller_node fcs_reference_node
    USES_TERMINAL
    COMMENT "performance harness (about 10 minutes)")
  # Smoke test: the harness runs in --quick mode and every figure comes out (nothing timed is
  # asserted, so it runs beside other tests, with a /dev/shm of its own: launch_scripts/private_shm.sh).
  if(FCS_BUILD_TESTS)
    add_test(NAME bench_harness_quick
             COMMAND ${PROJECT_SOURCE_DIR}/launch_scripts/private_shm.sh
                     ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/bench/test_perf_harness.py
                     --build ${CMAKE_BINARY_DIR})
    set_tests_properties(bench_harness_quick PROPERTIES LABELS "bench;dds" TIMEOUT 600)
  endif()
endif()
