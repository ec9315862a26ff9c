# fcs_launch: a node set declared in a file (config/nodesets/*.yaml), started, supervised by
# fcs/health and stopped by one program (docs/node-sets.md).
find_package(yaml-cpp REQUIRED)
add_executable(fcs_launch main.cpp node_set.cpp children.cpp health_watch.cpp run.cpp security.cpp compose.cpp
                          set_vars.cpp)
target_link_libraries(fcs_launch PRIVATE fcs::runtime yaml-cpp)
# Next to the node executables, which it starts from its own directory by default.
set_target_properties(fcs_launch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
install(TARGETS fcs_launch)
