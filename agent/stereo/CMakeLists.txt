# Height and motion from the down-looking stereo pair (issue 5): a pure algorithm library.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann 1.4 REQUIRED)
vireo_library(stereo
  SOURCES height.cpp icp.cpp match.cpp noise.cpp odometry.cpp plane.cpp rig.cpp zncc.cpp
  DEPS vireo::sensor vireo::camera vireo::geometry Eigen3::Eigen opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_calib3d nanoflann::nanoflann)
