find_package(Eigen3 3.4 REQUIRED NO_MODULE)
vireo_library(camera SOURCES pinhole.cpp omni.cpp DEPS Eigen3::Eigen)
