# Multi-process tests of the DDS node set (label "dds"; run alone with ctest -L dds).
# Each run stays in a private network namespace when root, with a /dev/shm of its own
# (FCS_PRIVATE_SHM), and uses its own domain id. Lockstep tests (no timing) run beside
# others; a test that judges timing (realtime rates, latencies, take-over times) runs alone.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME dds_lockstep_matches_sim
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_lockstep_matches_sim.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --fcs-sim $<TARGET_FILE:fcs_sim>)
# Alone: its recorder must keep every step, and a lockstep recorder keeps only what it takes
# within the writers' KEEP_LAST 1000. Beside another lockstep test, on a CI machine, the standby
# case's CSV recorder lost 3255 of 12000 truth samples once the set flew 1.43x faster (issue 16).
set_tests_properties(dds_lockstep_matches_sim PROPERTIES LABELS "dds" TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME dds_realtime
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_realtime.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --fcs-sim $<TARGET_FILE:fcs_sim>)
# Exit 77: the machine never kept time in any flight, so the timing criteria were skipped
# (everything else passed; see test_realtime.py).
set_tests_properties(dds_realtime PROPERTIES LABELS "dds" TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
add_test(NAME dds_launch_scripts
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_launch_scripts.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --repo ${PROJECT_SOURCE_DIR})
set_tests_properties(dds_launch_scripts PROPERTIES LABELS "dds" TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME dds_tools
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_tools.py --bin-dir ${CMAKE_BINARY_DIR}/nodes)
set_tests_properties(dds_tools PROPERTIES LABELS "dds" TIMEOUT 600)
# The field table against the tools (docs/recording.md): fcs_record's files and fcs_echo --csv/--json
# on every topic of a short lockstep set have exactly the IDL's fields, one name each; fcs_replay
# publishes every field it reads.
add_test(NAME dds_field_table
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_field_table.py --bin-dir ${CMAKE_BINARY_DIR}/nodes)
set_tests_properties(dds_field_table PROPERTIES LABELS "dds" TIMEOUT 600)
add_test(NAME dds_lockstep_start
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_lockstep_start.py --bin-dir ${CMAKE_BINARY_DIR}/nodes)
set_tests_properties(dds_lockstep_start PROPERTIES LABELS "dds" TIMEOUT 900)
# Both XML profiles files are well-formed XML (Fast DDS's own parser is lenient about some errors).
add_test(NAME dds_profiles_are_well_formed_xml
         COMMAND ${Python3_EXECUTABLE} -c "import sys, xml.etree.ElementTree as E; [E.parse(f) for f in sys.argv[1:]]"
                 ${PROJECT_SOURCE_DIR}/config/dds/profiles.xml ${PROJECT_SOURCE_DIR}/config/dds/profiles_multihost.xml)
set_tests_properties(dds_profiles_are_well_formed_xml PROPERTIES LABELS "unit")
# The real-sensor publisher example (examples/sensor_publisher) feeding the node set without a plant, realtime.
add_test(NAME dds_sensor_publisher
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_sensor_publisher.py --bin-dir ${CMAKE_BINARY_DIR}/nodes
                 --publisher ${CMAKE_BINARY_DIR}/examples/sensor_publisher/fcs_example_sensor_publisher
                 --csv ${PROJECT_SOURCE_DIR}/examples/sensor_publisher/sample_flight.csv)
set_tests_properties(dds_sensor_publisher PROPERTIES LABELS "dds" TIMEOUT 300 RUN_SERIAL TRUE)
# DDS-Security (docs/security.md): the secure set flies the paper scenario bit-identical to
# fcs_sim while intruders without a certificate, with another CA's, and with a valid identity
# without write permission try to command the actuators and read the truth; and the same
# intruder against a non-secure set does match (the positive control).
add_executable(fcs_test_intruder intruder.cpp)
target_link_libraries(fcs_test_intruder PRIVATE fcs::runtime)
add_test(NAME dds_security
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_security.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --fcs-sim $<TARGET_FILE:fcs_sim>
                 --intruder $<TARGET_FILE:fcs_test_intruder> --repo ${PROJECT_SOURCE_DIR}
                 --publisher ${CMAKE_BINARY_DIR}/examples/sensor_publisher/fcs_example_sensor_publisher
                 --publisher-csv ${PROJECT_SOURCE_DIR}/examples/sensor_publisher/sample_flight.csv)
set_tests_properties(dds_security PROPERTIES LABELS "dds" TIMEOUT 300)
# The grants come from the node-set files (fcs_launch security): the sim set's equal what it declares
# (no DDS); a node writing a topic its set does not declare is refused its writer (a namespace).
add_test(NAME dds_security_grants
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_security_grants.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --repo ${PROJECT_SOURCE_DIR} Grants)
set_tests_properties(dds_security_grants PROPERTIES LABELS "dds" TIMEOUT 120)
add_test(NAME dds_security_undeclared_write
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_security_grants.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --repo ${PROJECT_SOURCE_DIR} UndeclaredWrite)
set_tests_properties(dds_security_undeclared_write PROPERTIES LABELS "dds" TIMEOUT 300)
# The node set over two network namespaces joined by a veth pair (UDP only, unicast discovery): bit-identical to fcs_sim.
add_test(NAME dds_multihost
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_multihost.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --fcs-sim $<TARGET_FILE:fcs_sim>)
set_tests_properties(dds_multihost PROPERTIES LABELS "dds" TIMEOUT 600)
# A fleet over a Fast DDS Discovery Server (issue 17): four vehicles on two hosts and a ground, kept
# apart by --vehicle partitions, bit-identical to fcs_sim through a server stopped mid-run; a late
# vehicle joins through the restarted server; the discovery traffic against unicast initial peers.
foreach(_case FleetFlies OneHostFleet DiscoveryTraffic)
  add_test(NAME dds_fleet_${_case}
           COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_fleet.py
                   --bin-dir ${CMAKE_BINARY_DIR}/nodes --fcs-sim $<TARGET_FILE:fcs_sim> ${_case})
  set_tests_properties(dds_fleet_${_case} PROPERTIES LABELS "dds" TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()
# fcs_launch (issue 12): bad set files refused naming file:line; the sim set in lockstep bit-identical
# to fcs_sim; supervision by fcs/health and exit codes (a flight node's death stops the set, a
# monitor's never; SIGINT; no orphan after a SIGKILL of the launcher; the example sensor publisher
# as the source; --respawn replaces a hung node).
add_test(NAME dds_launch_check
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_launch.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --fcs-sim $<TARGET_FILE:fcs_sim> CheckRefusesBadSets)
set_tests_properties(dds_launch_check PROPERTIES LABELS "dds" TIMEOUT 120)
foreach(_case LockstepMatchesSim Supervision SixthNode)
  add_test(NAME dds_launch_${_case}
           COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_launch.py
                   --bin-dir ${CMAKE_BINARY_DIR}/nodes --fcs-sim $<TARGET_FILE:fcs_sim> ${_case})
  set_tests_properties(dds_launch_${_case} PROPERTIES LABELS "dds" TIMEOUT 600 RUN_SERIAL TRUE)
endforeach()
set_tests_properties(dds_launch_LockstepMatchesSim PROPERTIES RUN_SERIAL FALSE)  # (lockstep: no timing)
# start_nodeset.sh --respawn: a killed node is restarted; one that keeps dying is given up.
add_test(NAME dds_respawn
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_respawn.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --repo ${PROJECT_SOURCE_DIR})
set_tests_properties(dds_respawn PROPERTIES LABELS "dds" TIMEOUT 400 RUN_SERIAL TRUE)
# Bad configuration (YAML, faults, XML profiles): every node exits 2 naming file and key, before any DDS entity.
add_test(NAME dds_bad_config
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_config.py --bin-dir ${CMAKE_BINARY_DIR}/nodes)
# It asserts that /dev/shm gains no Fast DDS file while a bad node runs: private_shm.sh gives it a
# /dev/shm of its own, so a DDS test beside it adds none (seen in CI before: files of a domain-231
# participant taken for the noise node's).
set_tests_properties(dds_bad_config PROPERTIES LABELS "dds" TIMEOUT 300)
# Process faults (kill -9 of EKF, controller, noise under --respawn) and a runtime sensor fault (fcs_fault), realtime.
add_test(NAME dds_process_faults
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_process_faults.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --repo ${PROJECT_SOURCE_DIR})
set_tests_properties(dds_process_faults PROPERTIES LABELS "dds" TIMEOUT 300 RUN_SERIAL TRUE)
# Another vendor's DDS sees the set (docs/discovery.md): a Cyclone DDS subscriber (types from our IDL
# through Cyclone's idlc) discovers the realtime set's participants over loopback multicast and decodes
# fcs/actuators/command as fcs_record recorded it; a second interface in the namespace sends nothing.
# Built only where Cyclone DDS and idlc are installed (cyclonedds-dev, cyclonedds-tools: install_deps.sh).
find_package(CycloneDDS CONFIG QUIET)
find_program(FCS_IDLC idlc)
if(CycloneDDS_FOUND AND FCS_IDLC)
  add_subdirectory(cyclone)
  add_test(NAME dds_cyclone_interop
           COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cyclone_interop.py
                   --bin-dir ${CMAKE_BINARY_DIR}/nodes --subscriber $<TARGET_FILE:fcs_cyclone_subscriber>)
  set_tests_properties(dds_cyclone_interop PROPERTIES LABELS "dds" TIMEOUT 180 RUN_SERIAL TRUE)
else()
  message(STATUS "Cyclone DDS or idlc not found (cyclonedds-dev, cyclonedds-tools): dds_cyclone_interop not built")
endif()
# The realtime watchdog and the end of a run (issue 11): 60 s of flight, then every controller
# input stops (commands go on, hold trim); 10 runs in a row end with their --duration; SIGTERM
# stops a node that receives nothing at once. Exit 77: the machine never kept time for the gap criterion.
foreach(_case CommandsGoOnWhenEveryInputStops EveryNodeEndsWithItsRun SigtermStopsAnIdleNodeAtOnce)
  add_test(NAME dds_watchdog_${_case}
           COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_watchdog.py
                   --bin-dir ${CMAKE_BINARY_DIR}/nodes --repo ${PROJECT_SOURCE_DIR} ${_case})
  set_tests_properties(dds_watchdog_${_case} PROPERTIES LABELS "dds" TIMEOUT 900 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endforeach()
# One command stream per vehicle and hot standbys (issue 18, writer_arbiter.hpp): a second controller
# never takes the surfaces; a standby controller or EKF takes over a killed or stopped primary within
# 3 periods (10 runs each), command goes back after SIGCONT.
foreach(_case SecondControllerJoins StandbyController StandbyEkf LauncherStartsStandbys)
  add_test(NAME dds_standby_${_case}
           COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_standby.py
                   --bin-dir ${CMAKE_BINARY_DIR}/nodes --repo ${PROJECT_SOURCE_DIR} ${_case})
  set_tests_properties(dds_standby_${_case} PROPERTIES LABELS "dds" TIMEOUT 900 RUN_SERIAL TRUE)
endforeach()
# fcs_top (issue 13 part 4) on a realtime set: its screen in tmux (rates, RUNNING, sort keys, the
# EKF killed shown LOST within 1 s and its estimate stale, q quits, no colour on vt100 / NO_COLOR)
# and its plain lines off a terminal (--once, periodic); bad options exit 2.
foreach(_case Screen Plain Usage)
  add_test(NAME dds_top_${_case}
           COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_top.py --bin-dir ${CMAKE_BINARY_DIR}/nodes ${_case})
  set_tests_properties(dds_top_${_case} PROPERTIES LABELS "dds" TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
# Participant::topic refuses a request that does not fit the topic's first type (one
# participant, in a private namespace: it sends discovery like any participant).
add_executable(fcs_participant_topics_tests test_participant_topics.cpp)
target_include_directories(fcs_participant_topics_tests PRIVATE ${PROJECT_SOURCE_DIR}/nodes/tools)
target_compile_definitions(fcs_participant_topics_tests PRIVATE
  FCS_TEST_PROFILES_FILE="${PROJECT_SOURCE_DIR}/config/dds/profiles.xml")
target_link_libraries(fcs_participant_topics_tests PRIVATE fcs::runtime GTest::gtest_main)
add_test(NAME dds_participant_topics
         COMMAND ${PROJECT_SOURCE_DIR}/launch_scripts/private_netns.sh $<TARGET_FILE:fcs_participant_topics_tests>)
set_tests_properties(dds_participant_topics PROPERTIES LABELS "dds" TIMEOUT 60)
