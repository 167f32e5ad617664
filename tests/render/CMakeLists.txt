find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
vireo_test(render_test SOURCES world_test.cpp omni_render_test.cpp pinhole_render_test.cpp
           doc_images_test.cpp camera_effects_test.cpp
           DEPS vireo::render opencv_core opencv_imgproc opencv_imgcodecs LABELS unit)
