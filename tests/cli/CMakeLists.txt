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
