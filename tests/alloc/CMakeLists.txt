# Zero-allocation tests. alloc_hooks.cpp replaces the global operator new/delete
# (all variants) with counting versions; being a source of this executable
# only, the replacement affects no other target.
add_executable(fcs_alloc_tests alloc_hooks.cpp alloc_test.cpp)
target_link_libraries(fcs_alloc_tests PRIVATE fcs::core GTest::gtest_main)

# Eigen's heap storage calls std::malloc/realloc/free directly, which operator
# new never sees. fcs_core is a static library, so those calls can also be
# counted by wrapping the malloc family at link time (--wrap only rebinds
# objects linked statically into this executable, which then include core).
get_target_property(_fcs_core_type fcs::core TYPE)
if(_fcs_core_type STREQUAL "STATIC_LIBRARY")
  target_link_options(fcs_alloc_tests PRIVATE
    "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=aligned_alloc,--wrap=posix_memalign")
  target_compile_definitions(fcs_alloc_tests PRIVATE FCS_ALLOC_WRAP_MALLOC=1)
else()
  message(STATUS "fcs_alloc_tests: fcs_core is ${_fcs_core_type}; only operator new is counted")
endif()

gtest_discover_tests(fcs_alloc_tests PROPERTIES LABELS unit)
