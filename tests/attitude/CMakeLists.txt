# Attitude estimators (agent/attitude): exact synthetic inputs, an independent painter, bad
# frames, simulated flights against truth, and an evaluation tool for the 30 s bar.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# Test support: simulated flights against truth, named conditions, the independent painter.
add_library(vireo_attitude_test_support STATIC flight.cpp conditions.cpp synthetic.cpp)
target_include_directories(vireo_attitude_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vireo_attitude_test_support
  PUBLIC vireo::attitude vireo::io vireo::sim PRIVATE vireo_options)

vireo_test(vireo-test-attitude
  SOURCES horizon_fit_test.cpp compass_test.cpp skyline_test.cpp flight_test.cpp
  DEPS vireo_attitude_test_support LABELS unit)
target_compile_definitions(vireo-test-attitude
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")

vireo_test(vireo-test-attitude-bar SOURCES flight_bar_test.cpp
  DEPS vireo_attitude_test_support LABELS integration)
target_compile_definitions(vireo-test-attitude-bar
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")

# vireo-attitude-eval [--seconds S] [CONDITION...]: the figures of docs/attitude.md.
add_executable(vireo-attitude-eval eval_tool.cpp)
target_link_libraries(vireo-attitude-eval
  PRIVATE vireo_options vireo_attitude_test_support opencv_imgcodecs)
target_compile_definitions(vireo-attitude-eval
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")
