# Concurrency tests (label runtime) of the node runtime's thread hand-offs: LatestBox (listener ->
# executor), Wakeup, the Executor's stop and watchdog, the stop relay (signal -> waiting
# executor), QueuedWriter's publisher thread, the teardown watchdog. No DDS
# participant: the executor and the allocation counter are compiled in directly,
# and QueuedWriter runs over a test sink, so FCS_BUILD_DDS=OFF builds them too
# (the TSan stage of launch_scripts/test.sh does: -DFCS_SANITIZE=thread).
find_package(Threads REQUIRED)
set(_rt ${PROJECT_SOURCE_DIR}/nodes/runtime)
add_executable(fcs_runtime_tests
  test_latest_box.cpp
  test_wakeup.cpp
  test_executor.cpp
  test_teardown_watchdog.cpp
  test_stop_relay.cpp
  ${_rt}/src/executor.cpp
  ${_rt}/src/stop_relay.cpp
  ${_rt}/src/teardown_watchdog.cpp
  ${_rt}/src/alloc_count.cpp)
target_include_directories(fcs_runtime_tests PRIVATE ${_rt}/include ${PROJECT_SOURCE_DIR}/core/include)
target_link_libraries(fcs_runtime_tests PRIVATE GTest::gtest_main Threads::Threads)

# queued_writer.hpp includes the Fast DDS headers (dds.hpp), whose static constants
# need libfastrtps at link time; no participant is created, the test sink replaces
# the DDS Writer, so nothing of Fast DDS runs beyond its static initialisers.
find_package(fastrtps QUIET)
if(fastrtps_FOUND)
  target_sources(fcs_runtime_tests PRIVATE test_queued_writer.cpp)
  target_link_libraries(fcs_runtime_tests PRIVATE fastrtps)
else()
  message(STATUS "fcs_runtime_tests: Fast DDS not found, QueuedWriter not tested")
endif()
gtest_discover_tests(fcs_runtime_tests PROPERTIES LABELS runtime TIMEOUT 120)
