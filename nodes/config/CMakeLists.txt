# fcs::config — loads a YAML config directory (the shipped one is config/) into
# fcs::ClosedLoopConfig. yaml-cpp stays private: the API speaks only fcs types.
find_package(yaml-cpp REQUIRED)

add_library(fcs_config src/load.cpp src/preset.cpp src/node_files.cpp src/default_dir.cpp
  src/params/params.cpp src/params/airframe.cpp src/params/actuators.cpp src/params/plant.cpp src/params/noise.cpp
  src/params/ekf.cpp src/params/controller.cpp src/params/failsafe.cpp src/params/scenario.cpp)
add_library(fcs::config ALIAS fcs_config)
target_include_directories(fcs_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(fcs_config PUBLIC fcs::core PRIVATE yaml-cpp)
target_compile_features(fcs_config PUBLIC cxx_std_17)
# Default --config of the executables (fcs::config::defaultConfigDir): the
# installed config relative to the installed bin/ if it exists, else the source tree's.
cmake_path(ABSOLUTE_PATH FCS_INSTALL_CONFIGDIR BASE_DIRECTORY ${CMAKE_INSTALL_PREFIX}
           OUTPUT_VARIABLE fcs_installed_config_dir)
file(RELATIVE_PATH fcs_installed_config_reldir ${CMAKE_INSTALL_FULL_BINDIR} ${fcs_installed_config_dir})
target_compile_definitions(fcs_config PRIVATE
  FCS_DEFAULT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  FCS_INSTALLED_CONFIG_RELDIR="${fcs_installed_config_reldir}")
set_target_properties(fcs_config PROPERTIES EXPORT_NAME config)
install(TARGETS fcs_config EXPORT fcsTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# fcs_params_doc: docs/parameters.md and the shipped config/*.yaml from the parameter
# declarations (test parameters_generated).
find_package(CLI11 REQUIRED)
add_executable(fcs_params_doc params_doc.cpp)
target_link_libraries(fcs_params_doc PRIVATE fcs_config CLI11::CLI11)
