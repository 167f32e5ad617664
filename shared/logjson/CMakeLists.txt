# The flight log's message encoding (issue 17): link messages as JSON with a JSON Schema each.
find_package(nlohmann_json 3 REQUIRED)
vireo_library(logjson
  SOURCES logjson.cpp
  DEPS vireo::protocol vireo::base nlohmann_json::nlohmann_json)
