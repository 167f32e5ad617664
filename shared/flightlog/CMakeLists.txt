# MCAP container (issue 17): records, streamed and indexed readers, the writer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
vireo_library(flightlog
  SOURCES bytes.cpp chunk.cpp indexed_reader.cpp parse.cpp serialize.cpp stream_reader.cpp writer.cpp
          walk.cpp summary_reader.cpp footer.cpp
  DEPS vireo::base
  PRIVATE_DEPS PkgConfig::ZSTD ZLIB::ZLIB)
