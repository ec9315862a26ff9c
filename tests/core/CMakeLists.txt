# Unit tests of fcs::core: one executable, one source file per component.
add_executable(fcs_core_tests
  test_airframe_modes.cpp
  test_attitude_model.cpp
  test_actuator.cpp
  test_rk4.cpp
  test_kalman.cpp
  test_ekf.cpp
  test_bias_ekf.cpp
  test_trim.cpp
  test_rigid_body.cpp
  test_noise.cpp
  test_command_filter.cpp
  test_dtibs_controller.cpp
  test_scenario.cpp
  test_validation.cpp
  test_failsafe.cpp
  test_step_order.cpp
  test_sensor_faults.cpp
  test_fdi.cpp
  test_writer_arbiter.cpp
  test_metrics.cpp
)
target_include_directories(fcs_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fcs_core_tests PRIVATE fcs::core GTest::gtest_main)
gtest_discover_tests(fcs_core_tests PROPERTIES LABELS unit)
