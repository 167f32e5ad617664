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
