# The agent: its command line in-process, then the real vireo-agent process over loopback UDP.

vireo_test(vireo-test-agent-options SOURCES options_test.cpp DEPS vireo::runtime LABELS unit)
# Issue 14: exceptions escaping the source thread and the loops' workers.
vireo_test(vireo-test-agent-threads SOURCES thread_failure_test.cpp DEPS vireo::runtime LABELS unit)
vireo_test(vireo-test-agent-tracking-loop SOURCES tracking_loop_test.cpp DEPS vireo::runtime
           LABELS unit)
target_compile_definitions(vireo-test-agent-tracking-loop
  PRIVATE VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers")

# Test support shared by the process-level tests: spawning the agent, a test ground station.
add_library(vireo_agent_test_support STATIC agent_process.cpp ground_station.cpp lossy_proxy.cpp)
target_include_directories(vireo_agent_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo_agent_test_support PUBLIC vireo::link PRIVATE vireo_options)
target_compile_definitions(vireo_agent_test_support
                           PRIVATE VIREO_AGENT_PATH="$<TARGET_FILE:vireo-agent>")
add_dependencies(vireo_agent_test_support vireo-agent)

vireo_test(vireo-test-agent-process SOURCES agent_process_test.cpp
           DEPS vireo_agent_test_support LABELS integration)
# Issue 13's low-altitude stereo bars on the agent's own wiring, scored by the vireo-score library.
vireo_test(vireo-test-agent-sparse-stereo SOURCES sparse_stereo_test.cpp
           DEPS vireo_agent_test_support vireo::score vireo::io LABELS integration TIMEOUT 900)
# Issue 19's bars under real camera conditions on the agent's own wiring (seed 2, held out).
vireo_test(vireo-test-agent-real-cameras SOURCES real_cameras_test.cpp
           DEPS vireo_agent_test_support vireo::score vireo::io LABELS integration TIMEOUT 900)
# Issue 2's fuzz bar: 100,000+ bad datagrams at a running agent.
vireo_test(vireo-test-agent-fuzz-bar SOURCES fuzz_bar_test.cpp
           DEPS vireo_agent_test_support LABELS integration)
# Telemetry (vehicle state, thumbnails) and live controller tuning against the real agent.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
vireo_test(vireo-test-agent-telemetry SOURCES telemetry_test.cpp
           DEPS vireo_agent_test_support vireo::control opencv_core opencv_imgcodecs
           LABELS integration)
target_compile_definitions(vireo-test-agent-telemetry
  PRIVATE VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers")

# --controllers DIR read with the controller readers' size bound (issue 14).
vireo_test(vireo-test-agent-controller-files SOURCES controller_files_test.cpp
           DEPS vireo_agent_test_support vireo::runtime LABELS unit)
target_compile_definitions(vireo-test-agent-controller-files
  PRIVATE VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers")

# Issue 14: about 2.5 minutes over a lossy link (a proxy dropping, duplicating and reordering
# 20 % each way) with thumbnails, tracking and controller changes; ~3 minutes of wall time.
vireo_test(vireo-test-agent-lossy-soak SOURCES lossy_soak_test.cpp
           DEPS vireo_agent_test_support vireo::control opencv_core opencv_imgcodecs
           LABELS integration TIMEOUT 270)
target_compile_definitions(vireo-test-agent-lossy-soak
  PRIVATE VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers")

# Issue 15: the whole agent's tracked centre against the target's true projection (in-process,
# the simulator's truth watched at each frame), with the closed-loop harness's true projection
# (tests/closed_loop, a target defined after this folder).
vireo_test(vireo-test-agent-tracking-accuracy SOURCES tracking_accuracy_test.cpp
           DEPS vireo::runtime vireo::sim vireo::text vireo_closed_loop LABELS integration)

# The black box (issue 17): a flight's log, kill -9 and a full disk, on the real agent.
vireo_test(vireo-test-agent-flight-log SOURCES flight_log_test.cpp
           DEPS vireo_agent_test_support vireo_test_support vireo::control vireo::flightlog
                vireo::logjson vireo::recorder opencv_core opencv_imgcodecs
           LABELS integration)
target_compile_definitions(vireo-test-agent-flight-log
  PRIVATE VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers"
          VIREO_VERSION="${PROJECT_VERSION}")

find_package(nlohmann_json 3 REQUIRED)
# Issue 16: get_controller and probation (kept, rolled back on a sign flip and on a silent
# ground station) on the real agent.
vireo_test(vireo-test-agent-probation SOURCES probation_test.cpp
           DEPS vireo_agent_test_support vireo::control nlohmann_json::nlohmann_json
           LABELS integration)
target_compile_definitions(vireo-test-agent-probation
  PRIVATE VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers")

# Issue 17: the agent's default, dated logs (a sim flight and --source none, $VIREO_LOG_DIR at a
# fresh folder) pass @mcap/core and vireo-log check.
vireo_test(vireo-test-agent-every-log SOURCES every_log_test.cpp
           DEPS vireo_agent_test_support vireo_test_support LABELS integration)
target_compile_definitions(vireo-test-agent-every-log
  PRIVATE VIREO_LOG_PATH="$<TARGET_FILE:vireo-log>")
add_dependencies(vireo-test-agent-every-log vireo-log)
