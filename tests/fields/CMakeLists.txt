# The field tables generated from idl/ (idl/gen_fields.py, docs/recording.md), label unit:
#   fields_generator  the table equals an independent reading of the IDL; an added field reaches
#                     the table, the visitor and (DDS builds: fastddsgen + a compiled program on
#                     field_csv.hpp) the tools' CSV; IDL it does not understand fails naming FILE:LINE
#   fcs_fields_tests  (DDS builds) every struct through the visitor and fcs_record's row, bit for bit;
#                     fcs/msg/cdr.hpp's payload byte for byte the PubSubType's (test_cdr.cpp)
# The tools against the IDL on a flying set: tests/dds/test_field_table.py (label dds).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_extra "")
if(FCS_BUILD_DDS)
  set(_extra --fastddsgen ${FASTDDSGEN} --cxx ${CMAKE_CXX_COMPILER})
endif()
add_test(NAME fields_generator
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_gen_fields.py --generator ${FCS_GEN_FIELDS}
                 --idl-dir ${PROJECT_SOURCE_DIR}/idl ${_extra})
set_tests_properties(fields_generator PROPERTIES LABELS "unit" TIMEOUT 600)
if(FCS_BUILD_DDS)
  add_executable(fcs_fields_tests test_fields.cpp test_cdr.cpp)
  target_link_libraries(fcs_fields_tests PRIVATE fcs::runtime GTest::gtest_main)
  gtest_discover_tests(fcs_fields_tests PROPERTIES LABELS unit TIMEOUT 60)
endif()
