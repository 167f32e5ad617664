# Controller files at the edge of the fuzzy engine: Vireo JSON, fuzzylite FLL, MATLAB FIS.
find_package(nlohmann_json 3 REQUIRED)
vireo_library(fuzzy_io
  SOURCES files.cpp fis.cpp fll.cpp json_format.cpp
  DEPS vireo::fuzzy vireo::text
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
