vireo_library(runtime
  SOURCES agent.cpp agent_link.cpp attitude_loop.cpp controller_files.cpp csv_file.cpp
          flight_log.cpp guarded.cpp loop_meter.cpp loop_worker.cpp options.cpp probation_watch.cpp
          process_stats.cpp
          servo_geometry.cpp source_pump.cpp stereo_loop.cpp telemetry.cpp telemetry_publisher.cpp
          tracking_loop.cpp vision_loops.cpp
  DEPS vireo::link vireo::io vireo::control vireo::tracking vireo::attitude vireo::stereo
       vireo::recorder CLI11::CLI11
  PRIVATE_DEPS vireo::fuzzy_io opencv_imgproc)
# The simulator is one source among the others, and optional (VIREO_WITH_SIM).
if(VIREO_WITH_SIM)
  target_sources(vireo_runtime PRIVATE simulator_source.cpp)
  target_link_libraries(vireo_runtime PRIVATE vireo::sim)
else()
  target_sources(vireo_runtime PRIVATE simulator_source_none.cpp)
endif()
# Where --scenario NAME is looked up unless --scenarios-dir says otherwise.
target_compile_definitions(vireo_runtime
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios"
          VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers")
