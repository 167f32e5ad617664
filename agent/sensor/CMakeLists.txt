# What a source delivers and how it describes its cameras: CameraInfo (sensor.yaml), Frame, the
# state samples and the FrameSource interface. Plain data, no I/O; below the vision cores and
# every source (dataset, camera, simulator).
find_package(OpenCV 4 REQUIRED COMPONENTS core)
vireo_library(sensor
  SOURCES camera_info.cpp frame_source.cpp
  DEPS vireo::camera vireo::geometry opencv_core)
