vireo_library(runtime
  SOURCES agent.cpp loop_meter.cpp options.cpp process_stats.cpp
  DEPS vireo::link CLI11::CLI11)
