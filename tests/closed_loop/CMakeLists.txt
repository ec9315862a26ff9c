# Closed-loop behaviour of the in-process wiring, in simulated time.
add_executable(fcs_closed_loop_tests test_paper_scenario.cpp test_robustness.cpp test_determinism.cpp
                                     test_sensor_fault_flight.cpp test_bias_ekf_flight.cpp test_fast_roll_preset.cpp
                                     test_fdi_flight.cpp
                                     harness.cpp)
# fcs::config: the fast roll preset is flown as the tools load it (config/presets/).
target_link_libraries(fcs_closed_loop_tests PRIVATE fcs::core fcs::config GTest::gtest_main)
target_compile_definitions(fcs_closed_loop_tests PRIVATE FCS_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
                                                         FCS_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
gtest_discover_tests(fcs_closed_loop_tests PROPERTIES LABELS "closed_loop" DISCOVERY_TIMEOUT 30)

# The FDI's reduced fault-free campaign (nodes/sim/fdi_campaign.hpp; the full figure: fcs_fdi_bench).
add_executable(fcs_fdi_campaign_tests test_fdi_campaign.cpp)
target_link_libraries(fcs_fdi_campaign_tests PRIVATE fcs_fdi_campaign fcs::config GTest::gtest_main)
target_compile_definitions(fcs_fdi_campaign_tests PRIVATE FCS_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
gtest_discover_tests(fcs_fdi_campaign_tests PROPERTIES LABELS "closed_loop" DISCOVERY_TIMEOUT 30)
