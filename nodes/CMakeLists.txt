# Executables and their edge glue: YAML config loading (fcs::config), the
# in-process simulator fcs_sim, and the DDS node set.
add_subdirectory(config)
add_subdirectory(sim)
if(FCS_BUILD_DDS)
  find_package(Threads REQUIRED)
  add_subdirectory(runtime)
  foreach(node plant noise ekf controller reference)
    add_executable(fcs_${node}_node ${node}/main.cpp)
    target_link_libraries(fcs_${node}_node PRIVATE fcs::runtime)
    install(TARGETS fcs_${node}_node)
  endforeach()
  add_subdirectory(tools)
endif()
