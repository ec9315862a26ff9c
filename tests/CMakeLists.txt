# Test suite: GoogleTest executables registered with ctest.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(dir core config alloc closed_loop cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
