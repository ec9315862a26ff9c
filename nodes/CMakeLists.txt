# Executables and their edge glue: YAML config loading (fcs::config) and the
# in-process simulator fcs_sim. DDS nodes join here later.
add_subdirectory(config)
add_subdirectory(sim)
