find_package(OpenCV 4 REQUIRED COMPONENTS core)
find_package(yaml-cpp REQUIRED)
vireo_library(sim
  SOURCES camera_effects.cpp environment.cpp pilot.cpp random.cpp rig.cpp scenario.cpp sensors.cpp
          simulator.cpp source.cpp targets.cpp vehicle.cpp
  DEPS vireo::sensor vireo::geometry vireo::camera vireo::render vireo::base vireo::text opencv_core)
