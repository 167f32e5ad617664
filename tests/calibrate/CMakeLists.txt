# vireo-calibrate: omni, omni-mask and stereo calibration against synthetic truth.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
# Synthetic checkerboard images through Vireo's camera models, shared by both test programs.
add_library(vireo_calibrate_test_support STATIC synthetic.cpp)
target_include_directories(vireo_calibrate_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo_calibrate_test_support
  PUBLIC vireo::calibrate vireo::camera vireo::geometry opencv_core PRIVATE vireo_options)

vireo_test(vireo-test-calibrate
  SOURCES board_test.cpp omni_calibration_test.cpp mask_test.cpp stereo_calibration_test.cpp
  DEPS vireo_calibrate_test_support vireo::io vireo::sim vireo::stereo opencv_imgproc LABELS unit)

# The tool itself: arguments, files, messages.
vireo_test(vireo-test-calibrate-tool SOURCES tool_test.cpp
  DEPS vireo_calibrate_test_support vireo::io vireo_io_test_support opencv_imgproc
  LABELS integration)
target_compile_definitions(vireo-test-calibrate-tool PRIVATE
  VIREO_CALIBRATE_PATH="$<TARGET_FILE:vireo-calibrate>")
add_dependencies(vireo-test-calibrate-tool vireo-calibrate)

# Corner refinement on real photographs (OpenCV's left/right calibration set, opencv-doc).
find_package(OpenCV 4 REQUIRED COMPONENTS calib3d ccalib imgcodecs)
vireo_test(vireo-test-calibrate-real SOURCES real_images_test.cpp
  DEPS vireo::calibrate opencv_calib3d opencv_ccalib opencv_imgcodecs LABELS unit)
target_compile_definitions(vireo-test-calibrate-real PRIVATE
  VIREO_OPENCV_DOC_DATA="/usr/share/doc/opencv-doc/examples/data"
  VIREO_CALIBRATE_PATH="$<TARGET_FILE:vireo-calibrate>")
add_dependencies(vireo-test-calibrate-real vireo-calibrate)
