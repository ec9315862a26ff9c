# fcs_launch: a node set declared in a file (config/nodesets/*.yaml), started, supervised by
# fcs/health and stopped by one program (docs/node-sets.md).
find_package(yaml-cpp REQUIRED)
# The set-file reader alone, for fcs_launch and for bench/exchange_floor.cpp (which takes its
# exchange from the same file).
add_library(fcs_node_set STATIC node_set.cpp set_vars.cpp)
target_include_directories(fcs_node_set PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fcs_node_set PUBLIC fcs::runtime yaml-cpp)
add_executable(fcs_launch main.cpp children.cpp health_watch.cpp run.cpp security.cpp compose.cpp)
target_link_libraries(fcs_launch PRIVATE fcs_node_set)
# Next to the node executables, which it starts from its own directory by default.
set_target_properties(fcs_launch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
install(TARGETS fcs_launch)
