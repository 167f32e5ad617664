find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d ccalib)
vireo_test(camera_test SOURCES pinhole_test.cpp omni_test.cpp mirror_test.cpp
           DEPS vireo::camera opencv_core opencv_calib3d opencv_ccalib LABELS unit)
