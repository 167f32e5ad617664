# Stereo height + motion per frame pair on simulator frames (issue 5 bar: <= 3 ms on one core).
add_executable(vireo-bench-stereo stereo_bench.cpp)
target_link_libraries(vireo-bench-stereo PRIVATE vireo_options vireo::stereo vireo::sim vireo::io
                                                 vireo_stereo_survey benchmark::benchmark)
target_compile_definitions(vireo-bench-stereo
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")
