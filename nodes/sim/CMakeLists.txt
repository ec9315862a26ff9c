# fcs_sim: the in-process simulator (same core components as the node set).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of a Monte Carlo campaign (montecarlo.cpp)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)

add_executable(fcs_sim main.cpp sim_commands.cpp metrics_report.cpp trace_csv.cpp recording.cpp montecarlo.cpp)
target_link_libraries(fcs_sim PRIVATE fcs_fdi_campaign fcs::core fcs::config fcs::fields CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp Threads::Threads
                      OpenSSL::Crypto)
# With the DDS types: run --mcap writes the node set's topics (the fastddsgen serialization,
# convert.cpp's conversions) and metrics reads MCAP recordings. The types alone (fcs::idl_types,
# Fast CDR), not their PubSubTypes: loading libfastrtps was 12 ms of every fcs_sim command.
if(FCS_BUILD_DDS)
  target_sources(fcs_sim PRIVATE mcap_run.cpp recording_mcap.cpp ${PROJECT_SOURCE_DIR}/nodes/runtime/src/convert.cpp)
  target_include_directories(fcs_sim PRIVATE ${PROJECT_SOURCE_DIR}/nodes/runtime/include)
  target_link_libraries(fcs_sim PRIVATE fcs::idl_types fcs::mcap fcs::idl_schemas)
  target_compile_definitions(fcs_sim PRIVATE FCS_SIM_MCAP)
endif()
# shard.json records the version that flew the shard; merge warns when shards disagree.
target_compile_definitions(fcs_sim PRIVATE FCS_VERSION="${PROJECT_VERSION}")
# Default --config: fcs::config::defaultConfigDir() (installed share/fcs/config, else the source tree's).
install(TARGETS fcs_sim)

# The FDI's campaign figures (docs/fault-tolerance.md): fault-free false alarms and margins, isolation per fault kind.
add_library(fcs_fdi_campaign STATIC campaign.cpp fdi_campaign.cpp)
target_include_directories(fcs_fdi_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fcs_fdi_campaign PUBLIC fcs::core PRIVATE fcs::config yaml-cpp)
add_executable(fcs_fdi_bench fdi_bench.cpp)
target_link_libraries(fcs_fdi_bench PRIVATE fcs_fdi_campaign fcs::config CLI11::CLI11 Threads::Threads)
