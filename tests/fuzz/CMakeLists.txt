# libFuzzer targets (configure with -DFCS_FUZZ=ON -DFCS_SANITIZE=address,undefined and clang):
#   fcs_fuzz_config      the config loader on one mutated file of a temp copy of config/
#   fcs_fuzz_validation  the sample validator (core/validation.hpp) and its stream check
# ctest (label fuzz) runs each for a bounded time from its seed corpus; any
# crash, leak, UB, unexpected exception or broken invariant fails the test.
set(FCS_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest")

add_executable(fcs_fuzz_config fuzz_config.cpp)
target_link_libraries(fcs_fuzz_config PRIVATE fcs::config)
target_compile_definitions(fcs_fuzz_config PRIVATE FCS_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

add_executable(fcs_fuzz_validation fuzz_validation.cpp)
target_link_libraries(fcs_fuzz_validation PRIVATE fcs::core)

foreach(t fcs_fuzz_config fcs_fuzz_validation)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()

# The checked-in seeds stay read-only: new corpus entries go to a scratch dir in the build tree.
# Config seeds: the shipped files themselves (run_fuzz.cmake prefixes each with its selector byte).
foreach(name config validation)
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fcs_fuzz_${name}>
                   -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work_${name}
                   -DSECONDS=${FCS_FUZZ_SECONDS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
