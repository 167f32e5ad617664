# Attitude from the omni camera (issue 4): skyline roll/pitch and the visual compass per 640x480
# frame, and the FFT compass match against the brute-force eq. 8 search.
add_executable(vireo-bench-attitude attitude_bench.cpp)
target_link_libraries(vireo-bench-attitude PRIVATE vireo_options vireo::attitude vireo::io vireo::sim
                                                   benchmark::benchmark)
target_compile_definitions(vireo-bench-attitude PRIVATE
  VIREO_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../resources/scenarios")
