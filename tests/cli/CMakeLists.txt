# End-to-end checks of the fcs_sim command line: outputs, JSON schema, exit codes.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME fcs_sim_cli
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_fcs_sim_cli.py
                 --fcs-sim $<TARGET_FILE:fcs_sim> --config ${PROJECT_SOURCE_DIR}/config)
set_tests_properties(fcs_sim_cli PROPERTIES LABELS "cli" TIMEOUT 300)
add_test(NAME plot_script
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py --fcs-sim $<TARGET_FILE:fcs_sim>)
set_tests_properties(plot_script PROPERTIES LABELS "cli" TIMEOUT 300)
add_test(NAME fcs_sim_montecarlo
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_montecarlo.py --fcs-sim $<TARGET_FILE:fcs_sim>)
set_tests_properties(fcs_sim_montecarlo PROPERTIES LABELS "cli" TIMEOUT 300)
# fcs_sim loads no Fast DDS library, directly or through another (its MCAP goes through Fast CDR
# alone, fcs::idl_types): loading and initializing libfastrtps was 12 ms of every command.
if(FCS_BUILD_DDS)
  add_test(NAME fcs_sim_links_no_fastrtps
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fcs_sim> -DFORBIDDEN=libfastrtps
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_not_linked.cmake)
  set_tests_properties(fcs_sim_links_no_fastrtps PROPERTIES LABELS "cli" TIMEOUT 60)
endif()
