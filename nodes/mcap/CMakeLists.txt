# fcs::mcap — an MCAP writer, readers and recover (https://mcap.dev/spec), with no DDS in
# it: Debian has no MCAP C++ library. CRCs from zlib, chunk compression from libzstd / liblz4.
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
add_library(fcs_mcap STATIC src/format.cpp src/compression.cpp src/writer.cpp src/split_writer.cpp src/reader.cpp
            src/recover.cpp)
add_library(fcs::mcap ALIAS fcs_mcap)
target_include_directories(fcs_mcap PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fcs_mcap PRIVATE ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)
