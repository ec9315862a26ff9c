# fcs_bridge: a running set over the Foxglove WebSocket protocol, and the dashboard's files,
# on one port (Boost.Beast/Asio, nlohmann-json). Everything but main.cpp is fcs_bridge_lib,
# for the unit tests (tests/bridge).
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(fcs_bridge_lib STATIC
  channels.cpp dds_feed.cpp http_session.cpp hub.cpp listener.cpp node_watch.cpp options.cpp protocol.cpp pump.cpp
  request_target.cpp web_files.cpp ws_session.cpp)
target_include_directories(fcs_bridge_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${PROJECT_SOURCE_DIR}/nodes/tools)  # raw_sample.hpp, as fcs_record reads
target_link_libraries(fcs_bridge_lib PUBLIC fcs::runtime fcs::idl_schemas Boost::headers nlohmann_json::nlohmann_json)
# The default --web-dir (options.cpp defaultWebDir): the installed one relative to the
# installed bin/ if it exists, else the source tree's.
cmake_path(ABSOLUTE_PATH CMAKE_INSTALL_DATADIR BASE_DIRECTORY ${CMAKE_INSTALL_PREFIX} OUTPUT_VARIABLE fcs_installed_data_dir)
file(RELATIVE_PATH fcs_installed_web_reldir ${CMAKE_INSTALL_FULL_BINDIR} ${fcs_installed_data_dir}/fcs/web)
set_source_files_properties(options.cpp PROPERTIES COMPILE_DEFINITIONS
  "FCS_BRIDGE_WEB_SOURCE_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/web\";FCS_BRIDGE_WEB_INSTALLED_RELDIR=\"${fcs_installed_web_reldir}\"")

add_executable(fcs_bridge main.cpp)
target_link_libraries(fcs_bridge PRIVATE fcs_bridge_lib)
# Next to the node executables: the multi-process tests take one --bin-dir.
set_target_properties(fcs_bridge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
install(TARGETS fcs_bridge)
install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fcs/web)
