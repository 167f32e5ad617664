# The visual tracker (agent/tracking): synthetic sequences with exact truth, and frames rendered
# by the simulator's tracking camera.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
vireo_test(vireo-test-tracking
  SOURCES frame_ring_test.cpp tracker_test.cpp
  DEPS vireo::tracking opencv_core opencv_imgproc LABELS unit)

# On frames rendered by the simulator's tracking camera (track-van), truth from the simulator.
vireo_test(vireo-test-tracking-sim
  SOURCES sim_tracking_test.cpp
  DEPS vireo::tracking vireo::io vireo::sim opencv_core opencv_imgproc LABELS integration)
target_compile_definitions(vireo-test-tracking-sim
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")

# On real aerial photographs (Debian opencv-doc's aero1.jpg, installed by ./vireo setup), moved by
# known warps; with the real servoing controllers for the closed-loop case. Fails when the photo
# is missing.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
set(VIREO_AERIAL_DATA_DIR "/usr/share/doc/opencv-doc/examples/data"
    CACHE PATH "Folder holding opencv-doc's aero1.jpg (the aerial imagery tests and benchmark)")
vireo_test(vireo-test-tracking-aerial
  SOURCES aerial_imagery_test.cpp
  DEPS vireo::tracking vireo::control opencv_core opencv_imgproc opencv_imgcodecs
  LABELS integration)
target_compile_definitions(vireo-test-tracking-aerial PRIVATE
  VIREO_AERIAL_DATA_DIR="${VIREO_AERIAL_DATA_DIR}"
  VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers")
