# cmake -P driver of the fcs_package test (tests/package/CMakeLists.txt):
#  1. cmake --install FCS_BUILD_DIR --prefix WORK_DIR/prefix, and check the layout;
#  2. configure, build and run consumer/ with -DCMAKE_PREFIX_PATH=WORK_DIR/prefix
#     and check its output;
#  3. run the installed bin/fcs_sim (--help, and trim with its default config, which
#     must be the installed share/fcs/config) and bin/fcs_plant_node --help.
# Every step has a timeout; WORK_DIR is removed at the start and at the end
# (also on failure, unless -DKEEP_WORK_DIR=ON).
cmake_minimum_required(VERSION 3.25)

foreach(var FCS_BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR FCS_GENERATOR FCS_VERSION)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_package_test.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

macro(fail why)
  if(NOT KEEP_WORK_DIR)
    file(REMOVE_RECURSE ${WORK_DIR})
  endif()
  message(FATAL_ERROR "fcs_package: ${why}")
endmacro()

# run(<name> <timeout_s> <expect: 0 | nonzero> <command...>): output in run_out, exit code in run_rc.
function(run name timeout expect)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT ${timeout})
  set(run_out "${out}${err}" PARENT_SCOPE)
  set(run_rc "${rc}" PARENT_SCOPE)
  if(expect STREQUAL "0")
    if(rc STREQUAL "0")
      message(STATUS "ok: ${name}")
      return()
    endif()
  elseif(rc MATCHES "^[0-9]+$" AND NOT rc STREQUAL "0")
    message(STATUS "ok: ${name} (exit ${rc}, as expected)")
    return()
  endif()
  message("---- ${name}: ${ARGN}\n${out}${err}")
  fail("${name}: exit '${rc}' (expected ${expect})")
endfunction()

# 1. Install.
set(config_args "")
if(DEFINED FCS_BUILD_CONFIG AND NOT FCS_BUILD_CONFIG STREQUAL "")
  set(config_args --config ${FCS_BUILD_CONFIG})
endif()
run("cmake --install" 300 0 ${CMAKE_COMMAND} --install ${FCS_BUILD_DIR} --prefix ${prefix} ${config_args})

set(expected
  include/fcs/core/closed_loop.hpp include/fcs/config/load.hpp include/fcs/config/default_dir.hpp
  include/fcs/runtime/node.hpp include/fcs/msg/header.h include/fcs/msg/sensors.h include/fcs/msg/sensorsPubSubTypes.h
  share/fcs/config/plant.yaml share/fcs/config/dds/profiles.xml share/fcs/config/dds/profiles_multihost.xml
  share/fcs/config/scenarios/paper.yaml share/fcs/idl/sensors.idl
  bin/fcs_sim bin/fcs_plant_node bin/fcs_noise_node bin/fcs_ekf_node bin/fcs_controller_node bin/fcs_reference_node
  bin/fcs_record bin/fcs_echo bin/fcs_topics bin/fcs_replay bin/fcs_top bin/fcs_bridge share/fcs/web/index.html)
foreach(f ${expected})
  if(NOT EXISTS ${prefix}/${f})
    fail("not installed: ${f}")
  endif()
endforeach()
foreach(f fcsConfig.cmake fcsConfigVersion.cmake fcsTargets.cmake)
  file(GLOB found ${prefix}/lib*/cmake/fcs/${f} ${prefix}/lib/*/cmake/fcs/${f})
  if(NOT found)
    fail("not installed: lib/cmake/fcs/${f}")
  endif()
endforeach()
foreach(lib fcs_core fcs_idl_types fcs_idl fcs_config fcs_runtime)
  file(GLOB found ${prefix}/lib*/lib${lib}.* ${prefix}/lib/*/lib${lib}.*)
  if(NOT found)
    fail("not installed: lib/lib${lib}")
  endif()
endforeach()
message(STATUS "ok: installed layout")

# 2. The external consumer.
set(consumer_args "")
if(DEFINED FCS_CXX_COMPILER AND NOT FCS_CXX_COMPILER STREQUAL "")
  list(APPEND consumer_args -DCMAKE_CXX_COMPILER=${FCS_CXX_COMPILER})
endif()
run("configure consumer" 300 0 ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${consumer_build} -G ${FCS_GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF ${consumer_args})
file(REAL_PATH ${prefix} real_prefix)
if(NOT run_out MATCHES "fcs_DIR=([^\n]*)")
  fail("consumer configure did not print fcs_DIR")
endif()
file(REAL_PATH "${CMAKE_MATCH_1}" fcs_dir)
string(FIND "${fcs_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  fail("consumer found fcs at ${fcs_dir}, not in the installed prefix ${real_prefix}")
endif()
if(NOT run_out MATCHES "fcs_VERSION=${FCS_VERSION}\n")
  fail("consumer did not find fcs ${FCS_VERSION}:\n${run_out}")
endif()
message(STATUS "ok: find_package(fcs) -> ${fcs_dir}")
run("build consumer" 600 0 ${CMAKE_COMMAND} --build ${consumer_build})
file(GLOB consumer_exe ${consumer_build}/fcs_consumer ${consumer_build}/*/fcs_consumer)
if(NOT consumer_exe)
  fail("no fcs_consumer executable in ${consumer_build}")
endif()
list(GET consumer_exe 0 consumer_exe)
run("run consumer" 60 0 ${consumer_exe})
message("${run_out}")
foreach(re "fcs package consumer: fcs ${FCS_VERSION}\n"
           "closed loop: 21 steps, t=[0-9.]+ s, V=[0-9.]+ m/s\n"
           "installed config: scenarios[a-z_ ]* paper[a-z_ ]*, paper [0-9.]+ s\n"
           "SensorSample fcs::msg::SensorSample: [0-9]+ bytes, round trip OK\n")
  if(NOT run_out MATCHES "${re}")
    fail("consumer output does not match '${re}'")
  endif()
endforeach()
message(STATUS "ok: consumer output")

# 3. The installed executables.
run("fcs_sim --help" 30 0 ${prefix}/bin/fcs_sim --help)
if(NOT run_out MATCHES "fcs_sim")
  fail("fcs_sim --help printed no usage:\n${run_out}")
endif()
run("fcs_plant_node --help" 30 0 ${prefix}/bin/fcs_plant_node --help)
run("fcs_sim trim (installed config)" 60 0 ${prefix}/bin/fcs_sim trim --speed 22)
# Without --config the installed fcs_sim must read share/fcs/config of its prefix:
# break that copy and it has to fail, naming the installed file.
file(REMOVE ${prefix}/share/fcs/config/airframe.yaml)
run("fcs_sim trim (broken installed config)" 60 nonzero ${prefix}/bin/fcs_sim trim --speed 22)
string(FIND "${run_out}" "share/fcs/config/airframe.yaml" at)
if(at EQUAL -1)
  fail("installed fcs_sim did not read the installed config:\n${run_out}")
endif()
message(STATUS "ok: installed fcs_sim defaults to ${prefix}/share/fcs/config")

file(REMOVE_RECURSE ${WORK_DIR})
message(STATUS "fcs_package: all checks passed")
