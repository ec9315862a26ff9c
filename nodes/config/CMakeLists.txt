# fcs::config — loads a YAML config directory (the shipped one is config/) into
# fcs::ClosedLoopConfig. yaml-cpp stays private: the API speaks only fcs types.
find_package(yaml-cpp REQUIRED)

add_library(fcs_config src/load.cpp)
add_library(fcs::config ALIAS fcs_config)
target_include_directories(fcs_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(fcs_config PUBLIC fcs::core PRIVATE yaml-cpp)
target_compile_features(fcs_config PUBLIC cxx_std_17)
