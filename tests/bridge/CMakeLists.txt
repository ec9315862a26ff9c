# fcs_bridge (nodes/bridge). Unit tests of its pure parts (label unit); the multi-process
# tests below fly a realtime set with a bridge, each in a network namespace of its own.
add_executable(fcs_bridge_unit_tests test_bridge_units.cpp)
target_link_libraries(fcs_bridge_unit_tests PRIVATE fcs_bridge_lib GTest::gtest_main)
gtest_discover_tests(fcs_bridge_unit_tests PROPERTIES LABELS unit TIMEOUT 60)

# Clients nobody here wrote (live: @foxglove/ws-protocol + ws + omgidl-serialization, npm ci
# from package-lock.json into the build directory) and hand-made misbehaving ones (ws_raw.py).
# live, long_flight (a minute, two clients for 55 s of it) and bad_input are timing-free and run
# in parallel; stalled asserts the set's 200 Hz.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(_case live long_flight stalled bad_input)
  add_test(NAME bridge_${_case}
           COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bridge.py
                   --bin-dir ${CMAKE_BINARY_DIR}/nodes --work-dir ${CMAKE_CURRENT_BINARY_DIR} Bridge.test_${_case})
  set_tests_properties(bridge_${_case} PROPERTIES LABELS "dds;bridge" TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
set_tests_properties(bridge_stalled PROPERTIES RUN_SERIAL TRUE)
# The flights with Node clients take one at a time (with the dashboard's browser, tests/dashboard):
# two of them on 2 cores starve each other's clients.
set_tests_properties(bridge_live bridge_long_flight PROPERTIES RESOURCE_LOCK live_view_clients)
