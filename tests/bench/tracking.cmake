# The visual tracker: one 640x480 frame with <= 100 features (bar: <= 1 ms on one core).
add_executable(vireo-bench-tracking tracking_bench.cpp)
target_include_directories(vireo-bench-tracking PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo-bench-tracking PRIVATE vireo_options vireo::tracking opencv_imgproc
                                                   benchmark::benchmark_main)
