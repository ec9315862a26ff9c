# fcs::mcap on its own (label unit): records round-trip through the stream and the indexed
# reader for every compression; cut and corrupted files are reported with file, offset, what;
# recover keeps every message of the complete chunks; the writer allocates nothing per message.
add_executable(fcs_mcap_tests test_mcap.cpp ${PROJECT_SOURCE_DIR}/nodes/runtime/src/alloc_count.cpp)
target_include_directories(fcs_mcap_tests PRIVATE ${PROJECT_SOURCE_DIR}/nodes/runtime/include)
target_link_libraries(fcs_mcap_tests PRIVATE fcs::mcap GTest::gtest_main)
gtest_discover_tests(fcs_mcap_tests PROPERTIES LABELS unit TIMEOUT 120)
