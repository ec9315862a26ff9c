# A project outside the fcs tree, built against an installed fcs:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<fcs prefix>
cmake_minimum_required(VERSION 3.25)
project(fcs_consumer LANGUAGES CXX)

find_package(fcs 0.1 CONFIG REQUIRED COMPONENTS core idl config runtime)
message(STATUS "fcs_DIR=${fcs_DIR}")
message(STATUS "fcs_VERSION=${fcs_VERSION}")
message(STATUS "fcs_CONFIG_DIR=${fcs_CONFIG_DIR}")

add_executable(fcs_consumer main.cpp)
target_link_libraries(fcs_consumer PRIVATE fcs::core fcs::idl fcs::config fcs::runtime)
target_compile_definitions(fcs_consumer PRIVATE
  FCS_VERSION_STRING="${fcs_VERSION}" FCS_CONFIG_DIR="${fcs_CONFIG_DIR}")
