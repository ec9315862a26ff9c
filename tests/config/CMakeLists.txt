# Unit tests of fcs::config against the shipped config/ directory. yaml-cpp is
# used directly to write mutated copies of the shipped files.
find_package(yaml-cpp REQUIRED)

add_executable(fcs_config_tests load_test.cpp overrides_test.cpp params_test.cpp preset_test.cpp)
target_link_libraries(fcs_config_tests PRIVATE fcs::config yaml-cpp GTest::gtest_main)
target_compile_definitions(fcs_config_tests PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fcs_config_tests PROPERTIES LABELS unit)

# docs/parameters.md and the shipped config/*.yaml (with scenarios/paper.yaml) are generated
# from the parameter declarations: each must equal fcs_params_doc's output; on a difference
# the test prints the diff and the command.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME parameters_generated
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_parameters_generated.py
                 --repo ${PROJECT_SOURCE_DIR} --generator $<TARGET_FILE:fcs_params_doc>)
set_tests_properties(parameters_generated PROPERTIES LABELS "unit" TIMEOUT 60)
