find_package(Eigen3 3.4 REQUIRED NO_MODULE)
    vireo_library(geometry SOURCES frames.cpp DEPS Eigen3::Eigen)
