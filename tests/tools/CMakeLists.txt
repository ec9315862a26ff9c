# fcs_top's rows (nodes/tools/top/seen, view), label unit: gaps from header seq, rates from
# seq and stamps, stale and lost verdicts, lateness maxima, the controller's mode, sorting, text.
# No DDS participant: the samples are handed to Seen as its listeners would.
add_executable(fcs_top_rows_tests test_top_rows.cpp)
target_link_libraries(fcs_top_rows_tests PRIVATE fcs_top_rows GTest::gtest_main)
gtest_discover_tests(fcs_top_rows_tests PROPERTIES LABELS unit TIMEOUT 60)
