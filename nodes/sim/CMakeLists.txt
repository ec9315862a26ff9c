# fcs_sim: the in-process simulator (same core components as the node set).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(fcs_sim main.cpp sim_commands.cpp metrics_report.cpp trace_csv.cpp recording.cpp)
target_link_libraries(fcs_sim PRIVATE fcs::core fcs::config CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(fcs_sim PRIVATE FCS_DEFAULT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
