# Frame sources and datasets (agent/io).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(vireo_io_test_support STATIC test_support.cpp)
target_include_directories(vireo_io_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo_io_test_support PRIVATE vireo_options vireo::io opencv_core)

vireo_test(vireo-test-io
  SOURCES dataset_test.cpp sim_source_test.cpp sequence_import_test.cpp
  DEPS vireo::io vireo::sim vireo_io_test_support opencv_imgproc opencv_imgcodecs opencv_videoio
  LABELS unit)
target_compile_definitions(vireo-test-io
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")

# The bar's independent check of omni images against cv::omnidir, as a library, a tool and a test.
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d ccalib imgcodecs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
add_library(vireo_omni_horizon_check STATIC omni_horizon_check.cpp)
target_include_directories(vireo_omni_horizon_check PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo_omni_horizon_check
  PUBLIC Eigen3::Eigen PRIVATE vireo_options yaml-cpp opencv_core opencv_calib3d opencv_ccalib opencv_imgcodecs)
add_executable(vireo-check-omni-horizon omni_horizon_tool.cpp)
target_link_libraries(vireo-check-omni-horizon PRIVATE vireo_options vireo_omni_horizon_check)
vireo_test(vireo-test-omni-horizon SOURCES omni_horizon_test.cpp
  DEPS vireo::io vireo::sim vireo_io_test_support vireo_omni_horizon_check LABELS integration)
target_compile_definitions(vireo-test-omni-horizon
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")

# The agent process: record, replay, determinism, bad sources (runs the real vireo-agent).
vireo_test(vireo-test-agent-dataset SOURCES agent_record_test.cpp
  DEPS vireo_io_test_support vireo::runtime LABELS integration)
target_compile_definitions(vireo-test-agent-dataset PRIVATE
  VIREO_AGENT_PATH="$<TARGET_FILE:vireo-agent>"
  VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")
add_dependencies(vireo-test-agent-dataset vireo-agent)
