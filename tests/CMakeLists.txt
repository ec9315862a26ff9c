# Test suite: GoogleTest executables registered with ctest.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(dir core config alloc closed_loop cli)
  add_subdirectory(${dir})
endforeach()
if(FCS_BUILD_DDS)
  add_subdirectory(dds)
endif()
