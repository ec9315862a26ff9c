# fcs_sim: the in-process simulator (same core components as the node set).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of a Monte Carlo campaign (montecarlo.cpp)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)

add_executable(fcs_sim main.cpp sim_commands.cpp metrics_report.cpp trace_csv.cpp recording.cpp campaign.cpp
                       montecarlo.cpp)
target_link_libraries(fcs_sim PRIVATE fcs::core fcs::config fcs::fields CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp Threads::Threads
                      OpenSSL::Crypto)
# shard.json records the version that flew the shard; merge warns when shards disagree.
target_compile_definitions(fcs_sim PRIVATE FCS_VERSION="${PROJECT_VERSION}")
# Default --config: fcs::config::defaultConfigDir() (installed share/fcs/config, else the source tree's).
install(TARGETS fcs_sim)
