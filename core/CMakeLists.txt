# fcs::core — the math: Eigen only, no I/O, no clocks, no allocation in step().
add_library(fcs_core
  src/airframe.cpp
  src/rigid_body.cpp
  src/actuator.cpp
  src/plant.cpp
  src/trim.cpp
  src/sensors.cpp
  src/sensor_faults.cpp
  src/fdi.cpp
  src/attitude_model.cpp
  src/kalman.cpp
  src/ekf.cpp
  src/bias_model.cpp
  src/bias_ekf.cpp
  src/command_filter.cpp
  src/dtibs_controller.cpp
  src/scenario.cpp
  src/closed_loop.cpp
  src/failsafe.cpp
  src/step_order.cpp
  src/metrics.cpp
  src/validation.cpp
  src/writer_arbiter.cpp
)
add_library(fcs::core ALIAS fcs_core)
target_include_directories(fcs_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(fcs_core PUBLIC Eigen3::Eigen)
target_compile_features(fcs_core PUBLIC cxx_std_17)
set_target_properties(fcs_core PROPERTIES EXPORT_NAME core)
install(TARGETS fcs_core EXPORT fcsTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
