# Command-line tools over the shared libraries (no library of their own).
vireo_executable(vireo-link SOURCES vireo_link.cpp schema_doc.cpp DEPS vireo::link CLI11::CLI11)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
vireo_executable(vireo-fuzzy SOURCES vireo_fuzzy.cpp
                 DEPS vireo::fuzzy_io vireo::text CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs)
vireo_executable(vireo-log SOURCES vireo_log.cpp DEPS vireo::logread CLI11::CLI11)
