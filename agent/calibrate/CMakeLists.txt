# Calibration (vireo-calibrate): omni and stereo checkerboard calibration, the omni mask.
# OpenCV's ccalib (cv::omnidir) pulls in highgui and imgcodecs: fine for an offline tool, which is
# why this library is never linked into the agent.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d ccalib)
vireo_library(calibrate
  SOURCES board.cpp omni.cpp stereo.cpp mask.cpp sensor.cpp
  DEPS vireo::camera vireo::geometry vireo::io vireo::base vireo::text opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_calib3d opencv_ccalib)
vireo_executable(vireo-calibrate SOURCES main.cpp DEPS vireo::calibrate vireo::io CLI11::CLI11)
