# Runs one libFuzzer target for a bounded time (ctest label fuzz):
#   cmake -DFUZZER=exe -DSEEDS=dir -DWORK=dir -DSECONDS=n -P run_fuzz.cmake
# The corpus grows in WORK/corpus (kept between runs); the checked-in SEEDS and
# the seeds the target writes itself (FCS_FUZZ_WRITE_SEEDS, e.g. the shipped
# config files) are read only. A finding leaves its input in WORK/artifacts and
# fails the test; the run's totals go to WORK/stats.txt.
foreach(v FUZZER SEEDS WORK SECONDS)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_fuzz.cmake: -D${v}=... missing")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK}/artifacts ${WORK}/generated_seeds)
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts ${WORK}/generated_seeds)
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=1:check_initialization_order=1:detect_stack_use_after_return=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
set(ENV{FCS_FUZZ_WRITE_SEEDS} ${WORK}/generated_seeds)
execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          -artifact_prefix=${WORK}/artifacts/ ${WORK}/corpus ${WORK}/generated_seeds ${SEEDS}
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE out)
string(REGEX MATCH "stat::number_of_executed_units: *([0-9]+)" _ "${out}")
set(runs "${CMAKE_MATCH_1}")
string(REGEX MATCH "stat::average_exec_per_sec: *([0-9]+)" _ "${out}")
set(per_s "${CMAKE_MATCH_1}")
string(REGEX MATCH "stat::new_units_added: *([0-9]+)" _ "${out}")
set(added "${CMAKE_MATCH_1}")
get_filename_component(name ${FUZZER} NAME)
file(GLOB corpus ${WORK}/corpus/*)
list(LENGTH corpus corpus_size)
set(summary "${name}: ${runs} executions in ${SECONDS} s, ${per_s} exec/s, ${added} new units, corpus ${corpus_size}")
file(WRITE ${WORK}/stats.txt "${summary}\n")
if(NOT rc EQUAL 0)
  file(GLOB found ${WORK}/artifacts/*)
  message("${out}")
  message(FATAL_ERROR "${name}: FINDING (exit ${rc}); input(s): ${found}")
endif()
message("${summary}")
