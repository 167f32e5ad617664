# Attitude from the omnidirectional camera (issue 4): roll and pitch from the skyline, yaw from a
# visual compass. Pure algorithm code over vireo::camera's omni model.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
vireo_library(attitude
  SOURCES horizon_fit.cpp skyline.cpp panorama.cpp compass.cpp
  DEPS vireo::camera vireo::geometry Eigen3::Eigen opencv_core opencv_imgproc)
