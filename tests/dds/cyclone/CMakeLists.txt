# fcs_cyclone_subscriber: a Cyclone DDS (C) subscriber of fcs/actuators/command, for
# dds_cyclone_interop (tests/dds/test_cyclone_interop.py). Added by tests/dds/CMakeLists.txt
# only when Cyclone DDS and its idlc are installed (Debian: cyclonedds-dev, cyclonedds-tools).
# Its types are generated at build time by Cyclone's idlc from the fcs IDL files (never
# committed), here in this build folder: fastddsgen's output (idl/) has the same file names.
enable_language(C)

# header.idl: included by actuators.idl (idlc writes code for the named file only).
set(fcs_cyclone_idl ${PROJECT_SOURCE_DIR}/idl/header.idl ${PROJECT_SOURCE_DIR}/idl/actuators.idl)
# case-sensitive: a member `Header header` (as fastddsgen -cs); final: the types' extensibility
# as fastddsgen 2.3 writes them (no annotation in the IDL; idlc warns that its default may change).
idlc_generate(TARGET fcs_cyclone_idl FILES ${fcs_cyclone_idl} INCLUDES ${PROJECT_SOURCE_DIR}/idl
              FEATURES case-sensitive DEFAULT_EXTENSIBILITY final)
# Generated code is not ours to keep warning-free.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/header.c ${CMAKE_CURRENT_BINARY_DIR}/actuators.c
                            PROPERTIES COMPILE_OPTIONS "-w")

add_executable(fcs_cyclone_subscriber subscriber.c)
set_target_properties(fcs_cyclone_subscriber PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_link_libraries(fcs_cyclone_subscriber PRIVATE fcs_cyclone_idl CycloneDDS::ddsc)
