# Ground station tests: pure parts (state, options, frame mapping, charts buffers) and GUI tests
# that run offscreen (QT_QPA_PLATFORM=offscreen, set by qt_environment.cpp) against an in-process
# agent Link and the real vireo-agent binary on loopback UDP.
find_package(Qt6 REQUIRED COMPONENTS Widgets Charts Test)
set(CMAKE_AUTOMOC ON)

vireo_test(groundstation_tests
  SOURCES qt_environment.cpp wait.cpp test_files.cpp in_process_agent.cpp agent_process.cpp
          link_state_test.cpp options_test.cpp link_panel_test.cpp commands_test.cpp
          main_window_test.cpp frame_mapping_test.cpp charts_test.cpp thumbnail_frame_test.cpp
          live_view_test.cpp real_agent_live_test.cpp error_stats_test.cpp chart_clock_test.cpp
          attitude_panel_test.cpp stereo_panel_test.cpp tracking_panel_test.cpp recording_test.cpp
          tuner_test.cpp panel_visibility_test.cpp
  DEPS vireo::gsapp vireo::flightlog vireo::logjson vireo_test_support Qt6::Test
  LABELS groundstation gui)
target_compile_definitions(groundstation_tests PRIVATE
  VIREO_AGENT_PATH="$<TARGET_FILE:vireo-agent>"
  VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers")
add_dependencies(groundstation_tests vireo-agent)

# The fuzzy controller views, offscreen: the output surface against direct evaluation and its
# heat map; drags at a variable's handles' pixels and what they change.
vireo_test(groundstation_fuzzyview_tests
  SOURCES qt_environment.cpp surface_test.cpp variable_view_test.cpp
  DEPS vireo::gsfuzzyview vireo::fuzzy_io Qt6::Test LABELS groundstation gui)
target_compile_definitions(groundstation_fuzzyview_tests PRIVATE
  VIREO_CONTROLLERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../resources/controllers")

# The tuner's editing widgets, offscreen, on the shipped pan controller: the rule grid (cells,
# delegate edits, heat, problems), the rules text and one variable's fields.
vireo_test(groundstation_tuning_tests
  SOURCES qt_environment.cpp tuning_fields_test.cpp tuning_rules_test.cpp
  DEPS vireo::gstuning vireo::fuzzy_io Qt6::Test LABELS groundstation gui)
target_compile_definitions(groundstation_tuning_tests PRIVATE
  VIREO_CONTROLLERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../resources/controllers")
