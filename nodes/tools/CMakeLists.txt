# Monitoring and data tools of the DDS node set, each a thin process on fcs::runtime:
#   fcs_record  every fcs topic to CSV          fcs_echo    print the samples of one topic
#   fcs_topics  topics, publishers and rates    fcs_replay  recorded fcs/sensors/clean as the sensor source
#   fcs_fault   switch the noise injector's fault modes while it runs
foreach(tool record echo topics replay fault)
  add_executable(fcs_${tool} ${tool}.cpp)
  target_link_libraries(fcs_${tool} PRIVATE fcs::runtime)
endforeach()
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(fcs_topics PRIVATE nlohmann_json::nlohmann_json)
# fcs_record --format mcap (mcap_record.cpp) and fcs_replay read/write MCAP.
target_sources(fcs_record PRIVATE mcap_record.cpp)
target_link_libraries(fcs_record PRIVATE fcs::mcap fcs::idl_schemas)
target_sources(fcs_replay PRIVATE replay_mcap.cpp)
target_link_libraries(fcs_replay PRIVATE fcs::mcap)
# Next to the node executables: the multi-process tests take one --bin-dir.
set_target_properties(fcs_record fcs_echo fcs_topics fcs_replay fcs_fault
                      PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
install(TARGETS fcs_record fcs_echo fcs_topics fcs_replay fcs_fault)
