# fcs_example_sensor_publisher: a real-sensor source for the node set (docs/real-sensors.md).
# It links the generated topic types only (fcs::idl, which brings Fast DDS), not fcs::runtime:
# the example shows the plain Fast DDS API. The XML profiles file it loads by default is
# config/dds/profiles.xml of this source tree (--profiles-file picks another one).
add_executable(fcs_example_sensor_publisher main.cpp)
target_link_libraries(fcs_example_sensor_publisher PRIVATE fcs::idl)
target_compile_definitions(fcs_example_sensor_publisher
                           PRIVATE FCS_EXAMPLE_PROFILES_FILE="${PROJECT_SOURCE_DIR}/config/dds/profiles.xml")
