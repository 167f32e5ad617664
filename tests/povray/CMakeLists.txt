# Datasets rendered by POV-Ray 3.7, a third-party ray tracer, and the issue bars measured on them
# (docs/other-renderer.md). povray itself is only needed at run time; the tests fail with a
# clear message without it (./vireo setup installs it).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(ZLIB REQUIRED)

# Scene text and geometry (pov_scene), and running povray (pov_render): shared by the tool and
# the tests.
add_library(vireo_povray STATIC pov_scene.cpp pov_render.cpp)
target_include_directories(vireo_povray PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo_povray PUBLIC vireo::io vireo::camera vireo::geometry opencv_core
                      PRIVATE vireo_options opencv_imgproc opencv_imgcodecs ZLIB::ZLIB)

vireo_executable(vireo-povray-dataset SOURCES dataset_tool.cpp DEPS vireo_povray CLI11::CLI11)

find_program(VIREO_POVRAY povray)
set(pov_defs VIREO_POVRAY_DATASET_PATH="$<TARGET_FILE:vireo-povray-dataset>"
             VIREO_AGENT_PATH="$<TARGET_FILE:vireo-agent>"
             VIREO_OPENCV_DOC_DATA="/usr/share/doc/opencv-doc/examples/data")

# The sensor.yaml camera models against POV-Ray's pictures of known points (< 1 px).
vireo_test(vireo-test-povray-geometry SOURCES povray_geometry_test.cpp
           DEPS vireo_povray opencv_imgproc LABELS integration)
target_compile_definitions(vireo-test-povray-geometry PRIVATE ${pov_defs})

# Issues 4 and 5's bars on short POV-Ray flights: record (sim), render, replay, score.
vireo_test(vireo-test-povray-bars SOURCES povray_bars_test.cpp
          DEPS vireo_povray vireo::score LABELS integration)
target_compile_definitions(vireo-test-povray-bars PRIVATE ${pov_defs})
add_dependencies(vireo-test-povray-bars vireo-povray-dataset vireo-agent)
