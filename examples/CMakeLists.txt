# Examples for integrators: programs that talk to the node set the way your own code would.
#   sensor_publisher/  fcs_example_sensor_publisher: your sensors -> fcs/sensors/clean + fcs/clock (docs/real-sensors.md)
# They need the DDS node set's types: the top-level CMakeLists.txt adds this directory when FCS_BUILD_DDS is ON.
add_subdirectory(sensor_publisher)
