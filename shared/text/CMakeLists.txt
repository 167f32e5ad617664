# Reading text input with errors that name the file, the line, the field and the value: the one
# strict number parser (number.h), the one CSV reader (csv.h), strict YAML fields (scenarios,
# sensor.yaml). No knowledge of what the values mean; no files opened, no Qt.
find_package(yaml-cpp REQUIRED)
vireo_library(text SOURCES csv.cpp number.cpp yaml_fields.cpp DEPS vireo::base yaml-cpp)
