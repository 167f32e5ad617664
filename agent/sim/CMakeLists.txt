find_package(OpenCV 4 REQUIRED COMPONENTS core)
find_package(yaml-cpp REQUIRED)
vireo_library(sim
  SOURCES camera_effects.cpp environment.cpp pilot.cpp random.cpp rig.cpp scenario.cpp sensors.cpp
          simulator.cpp
          targets.cpp vehicle.cpp yaml_fields.cpp
  DEPS vireo::geometry vireo::camera vireo::render vireo::protocol yaml-cpp opencv_core)
