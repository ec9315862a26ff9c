# fcs::runtime — what every node shares: DDS RAII wrappers and XML profiles,
# latest-value boxes, the executor, health, signals, logging, conversions.
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
add_library(fcs_runtime src/dds.cpp src/convert.cpp src/executor.cpp src/node.cpp src/start_gate.cpp src/alloc_count.cpp
            src/event_log.cpp src/security.cpp src/stop_relay.cpp src/teardown_watchdog.cpp)
add_library(fcs::runtime ALIAS fcs_runtime)
target_include_directories(fcs_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fcs_runtime PUBLIC fcs::core fcs::config fcs::idl spdlog::spdlog CLI11::CLI11 Threads::Threads)
# The default --config comes from fcs::config::defaultConfigDir().
set_target_properties(fcs_runtime PROPERTIES EXPORT_NAME runtime)
install(TARGETS fcs_runtime EXPORT fcsTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
