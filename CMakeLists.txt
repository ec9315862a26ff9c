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
include(cmake/sanitizers.cmake)  # FCS_SANITIZE, FCS_FUZZ

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Install layout (cmake --install BUILD --prefix P): P/lib (libraries and
# lib/cmake/fcs), P/include, P/bin (fcs_sim, the nodes, the tools), P/share/fcs/config.
include(GNUInstallDirs)
set(FCS_INSTALL_CONFIGDIR ${CMAKE_INSTALL_DATADIR}/fcs/config)
set(FCS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fcs)
if(NOT DEFINED CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")  # for -DBUILD_SHARED_LIBS=ON
endif()

add_subdirectory(core)
add_subdirectory(idl)  # the field tables always; the fastddsgen types with FCS_BUILD_DDS
add_subdirectory(nodes)
if(FCS_BUILD_DDS)
  add_subdirectory(examples)  # examples/sensor_publisher: a real-sensor publisher
endif()

# The CMake package: find_package(fcs CONFIG) gives fcs::core, fcs::config, fcs::fields and,
# with the DDS node set, fcs::idl_types, fcs::idl and fcs::runtime.
include(CMakePackageConfigHelpers)
install(DIRECTORY config/ DESTINATION ${FCS_INSTALL_CONFIGDIR})
install(EXPORT fcsTargets NAMESPACE fcs:: DESTINATION ${FCS_INSTALL_CMAKEDIR})
configure_package_config_file(core/cmake/fcsConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/fcsConfig.cmake
  INSTALL_DESTINATION ${FCS_INSTALL_CMAKEDIR}
  PATH_VARS FCS_INSTALL_CONFIGDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fcsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fcsConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fcsConfigVersion.cmake
  DESTINATION ${FCS_INSTALL_CMAKEDIR})

if(FCS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FCS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
