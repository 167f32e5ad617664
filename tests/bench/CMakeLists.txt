# Google Benchmark programs: built with the tests, run by ./vireo bench (pinned to one core),
# never by ctest (speed is measured here, not asserted in unit tests).
find_package(benchmark REQUIRED)

add_executable(vireo-bench-protocol protocol_bench.cpp)
target_link_libraries(vireo-bench-protocol PRIVATE vireo_options vireo::protocol OpenSSL::Crypto
                                                   benchmark::benchmark)

add_executable(vireo-bench-render render_bench.cpp)
target_include_directories(vireo-bench-render PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo-bench-render PRIVATE vireo_options vireo::render benchmark::benchmark_main)

# The fuzzy engine against fuzzylite (Debian libfuzzylite-dev, a reference for the tests and this
# benchmark only, never linked into vireo::fuzzy).
find_library(FUZZYLITE_LIBRARY fuzzylite REQUIRED)
add_executable(vireo-bench-fuzzy fuzzy_bench.cpp)
target_link_libraries(vireo-bench-fuzzy PRIVATE vireo_options vireo::fuzzy vireo::fuzzy_io
                                                ${FUZZYLITE_LIBRARY} benchmark::benchmark)
target_compile_definitions(vireo-bench-fuzzy PRIVATE
  VIREO_CONTROLLERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../resources/controllers")

# The simulator: physics step, a simulated second without rendering, dataset PNG encoding.
add_executable(vireo-bench-sim sim_bench.cpp)
target_link_libraries(vireo-bench-sim PRIVATE vireo_options vireo::sim vireo::io opencv_imgproc
                                              benchmark::benchmark)

# Vision loops: one file each, so they can be changed independently.
include(attitude.cmake)
include(stereo.cmake)
include(tracking.cmake)

# One control tick: the three fuzzy controllers of the servoing loop (bar: <= 5 us).
add_executable(vireo-bench-control control_bench.cpp)
target_link_libraries(vireo-bench-control PRIVATE vireo_options vireo::control benchmark::benchmark)
target_compile_definitions(vireo-bench-control PRIVATE
  VIREO_CONTROLLERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../resources/controllers")

# vireo-log on a one-hour recorder log (bars: info <= 1 s, /vehicle_state export >= 1 M msg/s).
add_executable(vireo-bench-log-read log_read_bench.cpp)
target_link_libraries(vireo-bench-log-read PRIVATE vireo_options vireo::logread vireo::recorder
                                                   opencv_core opencv_imgproc opencv_imgcodecs
                                                   benchmark::benchmark)

# The agent's black box under the issue-17 load (bars: <= 3 % of a core, a loop never waits).
add_executable(vireo-bench-flight-log flight_log_bench.cpp)
target_link_libraries(vireo-bench-flight-log PRIVATE vireo_options vireo::runtime opencv_core
                                                     opencv_imgproc opencv_imgcodecs
                                                     benchmark::benchmark)

# The fuzzy tuner: a controller's surface within 20 ms of an edit (compile included), and the
# surface view's paints; the whole page under a drag with live cursors (tuner_page_bench.cpp). Needs the ground station's Qt libraries.
if(TARGET vireo::gsfuzzyview)
  find_package(Qt6 REQUIRED COMPONENTS Test)
  add_executable(vireo-bench-tuner tuner_bench.cpp tuner_page_bench.cpp)
  target_link_libraries(vireo-bench-tuner PRIVATE vireo_options vireo::gstuning vireo::fuzzy_io
                                                  vireo::logread vireo::logjson Qt6::Test
                                                  benchmark::benchmark)
  target_compile_definitions(vireo-bench-tuner PRIVATE
    VIREO_AGENT_PATH="$<TARGET_FILE:vireo-agent>"
    VIREO_CONTROLLERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../resources/controllers")
  add_dependencies(vireo-bench-tuner vireo-agent)
endif()

# The ground station's GUI under the demo's telemetry, the real MainWindow without a link
# (issue 16's bars: <= 20 % of one core with every panel open, no event-loop stall over 30 ms).
if(TARGET vireo::gsapp)
  add_executable(vireo-bench-groundstation groundstation_bench.cpp)
  target_include_directories(vireo-bench-groundstation PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}/../groundstation")
  target_link_libraries(vireo-bench-groundstation PRIVATE vireo_options vireo::gsapp
                                                          vireo::logread vireo::logjson
                                                          benchmark::benchmark)
  # The recorded-flight case runs the real agent and reads its log.
  target_compile_definitions(vireo-bench-groundstation PRIVATE
    VIREO_AGENT_PATH="$<TARGET_FILE:vireo-agent>"
    VIREO_CONTROLLERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../resources/controllers")
  add_dependencies(vireo-bench-groundstation vireo-agent)
endif()
