# Executables and their edge glue (config loading, CLI).
