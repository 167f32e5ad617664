# Reading text input with errors that name the file, the line, the field and the value: strict
# YAML fields (scenarios, sensor.yaml). No knowledge of what the values mean.
find_package(yaml-cpp REQUIRED)
vireo_library(text SOURCES yaml_fields.cpp DEPS yaml-cpp)
