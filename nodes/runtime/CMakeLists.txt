# fcs::runtime — what every node shares: DDS RAII wrappers and XML profiles,
# latest-value boxes, the executor, health, signals, logging, conversions.
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
add_library(fcs_runtime src/dds.cpp src/convert.cpp src/executor.cpp src/node.cpp src/start_gate.cpp src/alloc_count.cpp)
add_library(fcs::runtime ALIAS fcs_runtime)
target_include_directories(fcs_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fcs_runtime PUBLIC fcs::core fcs::config fcs::idl spdlog::spdlog CLI11::CLI11 Threads::Threads)
target_compile_definitions(fcs_runtime PRIVATE FCS_DEFAULT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
