vireo_library(gsrecording
  SOURCES ground_recording.cpp
  DEPS vireo::gslink vireo::recorder Qt6::Core)
target_compile_definitions(vireo_gsrecording PRIVATE VIREO_VERSION="${PROJECT_VERSION}")
