# The installable package: installs this build into a temporary prefix, builds
# the external project consumer/ against find_package(fcs CONFIG) and runs it,
# and runs the installed executables (see run_package_test.cmake).
if(NOT FCS_BUILD_DDS)
  return()  # the consumer needs fcs::idl and fcs::runtime
endif()
add_test(NAME fcs_package
         COMMAND ${CMAKE_COMMAND}
                 -DFCS_BUILD_DIR=${CMAKE_BINARY_DIR}
                 -DFCS_BUILD_CONFIG=$<CONFIG>
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
                 -DFCS_GENERATOR=${CMAKE_GENERATOR}
                 -DFCS_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DFCS_VERSION=${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.cmake)
set_tests_properties(fcs_package PROPERTIES LABELS "package" TIMEOUT 900)
