# The flight recorder (issue 17): link messages, events and images into MCAP on a thread of its own.
find_package(Threads REQUIRED)
vireo_library(recorder
  SOURCES recorder.cpp log_records.cpp log_paths.cpp
  DEPS vireo::flightlog vireo::logjson vireo::protocol vireo::base Threads::Threads)
