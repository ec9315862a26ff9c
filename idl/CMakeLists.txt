# fcs::fields — the field table of every IDL struct (idl/gen_fields.py); fcs::idl_types — the
# topic types and their CDR serialization (Fast CDR only); fcs::idl — their PubSubTypes (Fast DDS),
# linking fcs::idl_types. All generated at build time (never committed).
set(FCS_IDL_FILES header sensors plant estimate reference actuators health faults)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/fcs/msg)
file(MAKE_DIRECTORY ${gen_dir})
set(idl_paths "")
foreach(name ${FCS_IDL_FILES})
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
endforeach()

# The field tables: names, IDL types, units (from the IDL comments) and array sizes of every
# struct, field_table.hpp (no Fast DDS) and fields.hpp (the visitor over fastddsgen's types).
# gen_fields.py exits 1 naming FILE:LINE on IDL it does not understand, which stops the build.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(fields_headers ${gen_dir}/field_table.hpp ${gen_dir}/fields.hpp)
add_custom_command(
  OUTPUT ${fields_headers}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_fields.py --out-dir ${CMAKE_CURRENT_BINARY_DIR}/generated
          -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_paths}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen_fields.py ${idl_paths}
  COMMENT "gen_fields.py: the field tables of the fcs topic types"
  VERBATIM)
add_library(fcs_fields INTERFACE ${fields_headers})
add_library(fcs::fields ALIAS fcs_fields)
target_include_directories(fcs_fields INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(fcs_fields PROPERTIES EXPORT_NAME fields)
install(TARGETS fcs_fields EXPORT fcsTargets)
install(FILES ${fields_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fcs/msg)
# The generator itself, for the tests (tests/fields) and for tools that read the IDL.
set(FCS_GEN_FIELDS ${CMAKE_CURRENT_SOURCE_DIR}/gen_fields.py PARENT_SCOPE)

if(NOT FCS_BUILD_DDS)
  return()
endif()

# fastddsgen: one call for all files: every call rewrites the included header.idl's
# output, so separate calls would race on it.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(type_sources "")
set(pubsub_sources "")
set(gen_headers "")
foreach(name ${FCS_IDL_FILES})
  list(APPEND type_sources ${gen_dir}/${name}.cxx)
  list(APPEND pubsub_sources ${gen_dir}/${name}PubSubTypes.cxx)
  list(APPEND gen_headers ${gen_dir}/${name}.h ${gen_dir}/${name}PubSubTypes.h)
endforeach()

# -cs: case-sensitive names (a member `Header header` is otherwise "already defined").
# No -typeobject: its discovery payload breaks other vendors' monitoring tools.
add_custom_command(
  OUTPUT ${type_sources} ${pubsub_sources} ${gen_headers}
  COMMAND ${FASTDDSGEN} -cs -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_paths}
  DEPENDS ${idl_paths}
  WORKING_DIRECTORY ${gen_dir}
  COMMENT "fastddsgen: generating the fcs topic types"
  VERBATIM)
# Generated code is not ours to keep warning-free.
set_source_files_properties(${type_sources} ${pubsub_sources} PROPERTIES COMPILE_OPTIONS "-w")

# fcs::idl_types: the structs and their serialize/deserialize(eprosima::fastcdr::Cdr&) (NAME.cxx),
# and fcs/msg/cdr.hpp (a sample's CDR payload, the PubSubType's bytes). No Fast DDS library:
# fcs_sim writes and reads MCAP with it without loading libfastrtps (tests/cli, fcs_sim_links_no_fastrtps).
add_library(fcs_idl_types ${type_sources})
add_library(fcs::idl_types ALIAS fcs_idl_types)
target_include_directories(fcs_idl_types PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<BUILD_INTERFACE:${gen_dir}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fcs/msg>)
# The structs' headers include <fastrtps/utils/fixed_size_string.hpp> (a header-only template):
# Fast DDS's include directories, not its library. Read here (the imported target fastrtps is
# visible in this directory only); an installed consumer's fcsConfig.cmake finds fastrtps.
get_target_property(fastrtps_include_dirs fastrtps INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(fcs_idl_types PUBLIC $<BUILD_INTERFACE:${fastrtps_include_dirs}>
  $<INSTALL_INTERFACE:$<TARGET_PROPERTY:fastrtps,INTERFACE_INCLUDE_DIRECTORIES>>)
target_link_libraries(fcs_idl_types PUBLIC fcs::fields fastcdr)
# fcs/msg/cdr.hpp, mcap_topics.hpp (header-only: decoding an MCAP recording with these types),
# idl_schemas.hpp and pubsub_types.hpp (every PubSubType: for fcs::idl's users).
target_include_directories(fcs_idl_types PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
set_target_properties(fcs_idl_types PROPERTIES EXPORT_NAME idl_types)

# fcs::idl: the PubSubTypes (NAMEPubSubTypes.cxx) the DDS readers and writers register, with the types.
add_library(fcs_idl ${pubsub_sources})
add_library(fcs::idl ALIAS fcs_idl)
target_link_libraries(fcs_idl PUBLIC fcs::idl_types fastrtps)
# Installed as include/fcs/msg/*.h (included as "sensorsPubSubTypes.h" or "fcs/msg/sensorsPubSubTypes.h");
# the IDL sources go to share/fcs/idl.
set_target_properties(fcs_idl PROPERTIES EXPORT_NAME idl)
install(TARGETS fcs_idl_types fcs_idl EXPORT fcsTargets)
install(FILES ${gen_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fcs/msg)
install(FILES ${idl_paths} DESTINATION ${CMAKE_INSTALL_DATADIR}/fcs/idl)

# fcs::idl_schemas — the self-contained IDL text of each topic type (MCAP schemas, encoding
# omgidl): each file preprocessed as `cc -x c -E -P -I idl idl/X.idl` does, embedded as strings.
set(schema_dir ${CMAKE_CURRENT_BINARY_DIR}/schemas)
file(MAKE_DIRECTORY ${schema_dir})
set(schema_texts "")
foreach(name ${FCS_IDL_FILES})
  add_custom_command(
    OUTPUT ${schema_dir}/${name}.idl
    COMMAND ${CMAKE_CXX_COMPILER} -x c -E -P -I ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
            -o ${schema_dir}/${name}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl ${CMAKE_CURRENT_SOURCE_DIR}/header.idl
    VERBATIM)
  list(APPEND schema_texts ${schema_dir}/${name}.idl)
endforeach()
set(schema_types SimTick=plant PlantTruth=plant SensorSample=sensors StateEstimate=estimate
                 AttitudeReference=reference ActuatorCommand=actuators ControllerStatus=actuators NodeHealth=health
                 FaultCommand=faults)
add_custom_command(
  OUTPUT ${schema_dir}/idl_schemas.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${schema_dir}/idl_schemas.cpp -DSCHEMA_DIR=${schema_dir} "-DTYPES=${schema_types}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  DEPENDS ${schema_texts} ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  COMMENT "embedding the self-contained IDL schemas"
  VERBATIM)
add_library(fcs_idl_schemas STATIC ${schema_dir}/idl_schemas.cpp)
add_library(fcs::idl_schemas ALIAS fcs_idl_schemas)
target_include_directories(fcs_idl_schemas PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
