# The flight recorder (issue 17): link messages into MCAP on a thread of its own.
find_package(Threads REQUIRED)
vireo_library(recorder
  SOURCES recorder.cpp
  DEPS vireo::flightlog vireo::protocol vireo::base Threads::Threads
  PRIVATE_DEPS vireo::logjson)
