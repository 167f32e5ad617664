# The stereo height and motion estimators (agent/stereo, issue 5).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# The estimators on a simulated flight against truth: for the tests, the bench and the tool.
add_library(vireo_stereo_survey STATIC survey.cpp)
target_include_directories(vireo_stereo_survey PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo_stereo_survey PUBLIC vireo::stereo vireo::sim PRIVATE vireo_options vireo::io)

vireo_test(vireo-test-stereo
  SOURCES zncc_test.cpp plane_test.cpp icp_test.cpp rig_test.cpp height_test.cpp aloe_test.cpp
          survey_test.cpp noise_test.cpp
  DEPS vireo::stereo vireo_stereo_survey vireo::io vireo::render opencv_imgproc opencv_imgcodecs
  LABELS unit)
target_compile_definitions(vireo-test-stereo
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")

vireo_test(vireo-test-stereo-survey
  SOURCES survey_full_test.cpp survey_sparse_test.cpp survey_real_test.cpp
  DEPS vireo_stereo_survey vireo::io LABELS integration)
target_compile_definitions(vireo-test-stereo-survey
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")

# vireo-stereo-survey: the figures of the bars and a per-frame CSV (docs/stereo.md's table).
add_executable(vireo-stereo-survey survey_tool.cpp)
target_link_libraries(vireo-stereo-survey PRIVATE vireo_options vireo_stereo_survey vireo::io)
target_compile_definitions(vireo-stereo-survey
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")
