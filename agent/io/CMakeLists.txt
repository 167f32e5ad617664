find_package(OpenCV 4 REQUIRED COMPONENTS core videoio)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
vireo_library(io
  SOURCES dataset.cpp dataset_csv.cpp dataset_writer.cpp jpeg.cpp png.cpp sensor_yaml.cpp
          sequence_import.cpp sources.cpp
  DEPS vireo::sensor vireo::camera vireo::geometry vireo::base vireo::text opencv_core
  PRIVATE_DEPS PNG::PNG JPEG::JPEG ${CMAKE_DL_LIBS})

# cv::VideoCapture lives in a plugin loaded on demand (see video_plugin.h): linking OpenCV's videoio
# into the agent would add ~45 MB of resident library pages to every agent, camera or not.
add_library(vireo_io_video MODULE video_plugin.cpp)
set_target_properties(vireo_io_video PROPERTIES PREFIX "lib" OUTPUT_NAME "vireo_io_video")
target_include_directories(vireo_io_video PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo_io_video PRIVATE vireo_options opencv_core opencv_videoio)
add_dependencies(vireo_io vireo_io_video)
target_compile_definitions(vireo_io PRIVATE VIREO_VIDEO_PLUGIN_PATH="$<TARGET_FILE:vireo_io_video>")
