# fcs::mcap on its own (label unit): records round-trip through the stream and the indexed
# reader for every compression; cut and corrupted files are reported with file, offset, what;
# recover keeps every message of the complete chunks; the writer allocates nothing per message.
add_executable(fcs_mcap_tests test_mcap.cpp ${PROJECT_SOURCE_DIR}/nodes/runtime/src/alloc_count.cpp)
target_include_directories(fcs_mcap_tests PRIVATE ${PROJECT_SOURCE_DIR}/nodes/runtime/include)
target_link_libraries(fcs_mcap_tests PRIVATE fcs::mcap GTest::gtest_main)
gtest_discover_tests(fcs_mcap_tests PROPERTIES LABELS unit TIMEOUT 120)

# Readers nobody here wrote (label dds: the node set flies; each case in a network namespace
# of its own on its own domain, so they run in parallel): npm ci installs @mcap/core and
# Foxglove's IDL parser / CDR reader from package-lock.json into the build directory.
if(FCS_BUILD_DDS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  foreach(_case flight killed bad_input)
    add_test(NAME mcap_recording_${_case}
             COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_mcap_recording.py
                     --bin-dir ${CMAKE_BINARY_DIR}/nodes --fcs-sim $<TARGET_FILE:fcs_sim> --work-dir ${CMAKE_CURRENT_BINARY_DIR}
                     McapRecording.test_${_case})
    set_tests_properties(mcap_recording_${_case} PROPERTIES LABELS "dds;mcap" TIMEOUT 900)
  endforeach()
endif()
