vireo_library(runtime
  SOURCES agent.cpp loop_meter.cpp options.cpp process_stats.cpp source_pump.cpp
  DEPS vireo::link vireo::io CLI11::CLI11)
# Where --scenario NAME is looked up unless --scenarios-dir says otherwise.
target_compile_definitions(vireo_runtime
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")
