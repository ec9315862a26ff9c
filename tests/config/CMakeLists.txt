# Unit tests of fcs::config against the shipped config/ directory. yaml-cpp is
# used directly to write mutated copies of the shipped files.
find_package(yaml-cpp REQUIRED)

add_executable(fcs_config_tests load_test.cpp overrides_test.cpp)
target_link_libraries(fcs_config_tests PRIVATE fcs::config yaml-cpp GTest::gtest_main)
target_compile_definitions(fcs_config_tests PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fcs_config_tests PROPERTIES LABELS unit)
