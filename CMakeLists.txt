cmake_minimum_required(VERSION 3.25)
project(fcs VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FCS_BUILD_TESTS "Build the test suite" ON)
option(FCS_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(FCS_BUILD_DDS "Build the DDS node set (needs Fast DDS 2.9)" ON)
option(FCS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)

# Determinism: no FMA contraction, so traces do not depend on -march or on
# which expressions the optimiser fuses (fcs_sim and the node set must agree bit for bit).
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -ffp-contract=off)
if(FCS_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(core)
if(FCS_BUILD_DDS)
  add_subdirectory(idl)
endif()
add_subdirectory(nodes)
if(FCS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FCS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
